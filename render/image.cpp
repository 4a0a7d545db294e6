#include "render/image.h"

#include <openssl/evp.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

}  // namespace

void Image::write_png(const std::string& path, const std::string& description) const {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    throw RenderError("write_png: image is empty or inconsistent: " + path);
  bool opaque = true;
  for (size_t i = 3; i < rgba.size(); i += 4) opaque = opaque && rgba[i] == 255;
  const std::string tmp = path + ".tmp";
  {
    std::unique_ptr<FILE, FileCloser> file(std::fopen(tmp.c_str(), "wb"));
    if (!file) throw RenderError("cannot open for writing: " + tmp);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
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
      throw RenderError("libpng failed writing " + path);
    }
    png_init_io(png, file.get());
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
    if (std::fflush(file.get()) != 0) throw RenderError("cannot write " + tmp);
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

namespace {

bool opaque(const Image& im) {
  for (size_t i = 3; i < im.rgba.size(); i += 4)
    if (im.rgba[i] != 255) return false;
  return true;
}

}  // namespace

PixelDifference pixel_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
    throw RenderError("images differ in size: " + std::to_string(a.width) + "x" +
                      std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                      std::to_string(b.height));
  PixelDifference out;
  if (a.rgba.empty()) return out;
  const int channels = opaque(a) && opaque(b) ? 3 : 4;
  // Integer sums: exact, and a 1600x1200 figure cannot overflow 64 bits (< 2^35).
  std::uint64_t sum = 0;
  const std::uint8_t *p = a.rgba.data(), *q = b.rgba.data();
  for (size_t px = 0, n = a.rgba.size() / 4; px < n; ++px, p += 4, q += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int(p[c]) - int(q[c]));
      worst = std::max(worst, d);
      if (c < channels) sum += std::uint64_t(d * d);
    }
    out.max_channel_difference = std::max(out.max_channel_difference, worst);
    out.differing_pixels += worst != 0;
  }
  out.rms = std::sqrt(double(sum) / (double(a.rgba.size() / 4) * channels));
  return out;
}

double rms_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
    return std::numeric_limits<double>::infinity();
  return pixel_difference(a, b).rms;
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
