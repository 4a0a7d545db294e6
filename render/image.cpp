#include "render/image.h"

#include <openssl/evp.h>
#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "render/error.h"

namespace washboard::render {

Image::Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 255) {}

std::string Image::pixel_sha256() const {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw RenderError("SHA-256 unavailable");
  unsigned char header[8];
  const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
  for (int i = 0; i < 4; ++i) {
    header[i] = static_cast<unsigned char>(w >> (8 * i));
    header[4 + i] = static_cast<unsigned char>(h >> (8 * i));
  }
  EVP_DigestUpdate(ctx.get(), header, sizeof header);
  EVP_DigestUpdate(ctx.get(), rgba.data(), rgba.size());
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &len);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

// libpng's own handlers print to stderr and say only "Write Error": these keep quiet and
// keep the system's reason (e.g. "No space left on device") for the one error line.
struct PngSink {
  FILE* file = nullptr;
  int error = 0;  // errno of the first failed write
  std::string message;
};

void png_fail(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  if (sink->message.empty()) sink->message = message;
  png_longjmp(png, 1);
}

void png_quiet(png_structp, png_const_charp) {}

void png_sink_write(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, length, sink->file) != length) {
    sink->error = errno;
    png_error(png, "write error");
  }
}

void png_sink_flush(png_structp png) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  if (std::fflush(sink->file) != 0) {
    sink->error = errno;
    png_error(png, "write error");
  }
}

std::string write_failure(const std::string& path, int error) {
  return "cannot write " + path + ": " + std::strerror(error);
}

}  // namespace

void Image::write_png(const std::string& path, const std::string& description) const {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    throw RenderError("write_png: image is empty or inconsistent: " + path);
  bool opaque = true;
  for (size_t i = 3; i < rgba.size(); i += 4) opaque = opaque && rgba[i] == 255;
  const std::string tmp = path + ".tmp";
  {
    std::unique_ptr<FILE, FileCloser> file(std::fopen(tmp.c_str(), "wb"));
    if (!file) throw RenderError(write_failure(tmp, errno));
    PngSink sink;
    sink.file = file.get();
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_fail, png_quiet);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
      png_destroy_write_struct(&png, nullptr);
      throw RenderError("libpng: out of memory");
    }
    std::vector<std::uint8_t> row(static_cast<size_t>(width) * 4);
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      file.reset();
      std::remove(tmp.c_str());
      if (sink.error != 0) throw RenderError(write_failure(path, sink.error));
      throw RenderError("libpng failed writing " + path + ": " + sink.message);
    }
    png_set_write_fn(png, &sink, png_sink_write, png_sink_flush);
    png_set_IHDR(png, info, width, height, 8, opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Speed over size: level 6 with the adaptive filter choice takes most of the time at
    // 1600x1200. The "up" filter alone suits figures (rows repeat: white, frames, flat fills)
    // and measured 18 ms against 41 ms for the adaptive choice, with a smaller file.
    png_set_compression_level(png, 3);
    png_set_filter(png, 0, PNG_FILTER_UP);
    std::string software = "washboard render", desc = description;
    png_text text[2] = {};
    text[0].compression = PNG_TEXT_COMPRESSION_NONE;
    text[0].key = const_cast<char*>("Software");
    text[0].text = software.data();
    text[1].compression = PNG_TEXT_COMPRESSION_NONE;
    text[1].key = const_cast<char*>("Description");
    text[1].text = desc.data();
    png_set_text(png, info, text, 2);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) {
      const std::uint8_t* src = pixel(0, y);
      if (opaque) {
        for (int x = 0; x < width; ++x)
          for (int c = 0; c < 3; ++c) row[x * 3 + c] = src[x * 4 + c];
      } else {
        std::copy(src, src + static_cast<size_t>(width) * 4, row.begin());
      }
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    const bool flushed = std::fflush(file.get()) == 0;
    const int error = errno;
    if (std::fclose(file.release()) != 0 || !flushed) {
      const int why = flushed ? errno : error;
      std::remove(tmp.c_str());
      throw RenderError(write_failure(path, why));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RenderError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

Image read_png(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw RenderError("cannot read PNG " + path + ": " + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr))
    throw RenderError("cannot decode PNG " + path + ": " + img.message);
  return out;
}

double rms_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
    return std::numeric_limits<double>::infinity();
  if (a.rgba.empty()) return 0.0;
  double sum = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    const double d = double(a.rgba[i]) - double(b.rgba[i]);
    sum += d * d;
  }
  return std::sqrt(sum / double(a.rgba.size()));
}

Image difference_image(const Image& a, const Image& b) {
  const int w = std::max(a.width, b.width), h = std::max(a.height, b.height);
  Image out(std::max(w, 1), std::max(h, 1));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* o = out.pixel(x, y);
      const bool in_a = x < a.width && y < a.height, in_b = x < b.width && y < b.height;
      if (!in_a || !in_b) {
        o[0] = 255, o[1] = 0, o[2] = 255;
        continue;
      }
      const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
      int diff = 0;
      for (int c = 0; c < 4; ++c) diff = std::max(diff, std::abs(int(p[c]) - int(q[c])));
      const auto grey = static_cast<std::uint8_t>(191 + (p[0] + p[1] + p[2]) / 12);
      if (diff == 0) {
        o[0] = o[1] = o[2] = grey;
      } else {
        o[0] = 255;
        o[1] = o[2] = static_cast<std::uint8_t>(std::max(0, 160 - diff));
      }
    }
  return out;
}

}  // namespace washboard::render
