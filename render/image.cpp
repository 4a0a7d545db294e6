#include "render/image.h"

#include <png.h>
#include <zlib.h>

#include <stdio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/sha256.h"
#include "core/task_pool.h"
#include "render/error.h"

namespace washboard::render {

Image::Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 255) {}

std::string Image::pixel_sha256() const {
  char header[8];
  const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
  for (int i = 0; i < 4; ++i) {
    header[i] = static_cast<char>(w >> (8 * i));
    header[4 + i] = static_cast<char>(h >> (8 * i));
  }
  core::Sha256 sha;
  sha.update({header, sizeof header});
  // In pieces, so that a stop request is seen within a few milliseconds on any image.
  constexpr std::size_t kPiece = std::size_t(1) << 22;
  for (std::size_t at = 0; at < rgba.size(); at += kPiece) {
    core::throw_if_interrupted();
    sha.update(
        {reinterpret_cast<const char*>(rgba.data()) + at, std::min(kPiece, rgba.size() - at)});
  }
  return sha.hex_digest();
}

namespace {

// The encoder (measured on 1600x1200 figures, see bench/bench_render.cpp): the "up" filter
// on every row (figures repeat rows: white, frames, flat fills), zlib level 3, and the rows
// cut into a fixed number of strips deflated in parallel and joined as pigz joins them
// (each strip but the last ends on a byte-aligned sync flush; the Adler-32 sums are
// combined). The strip count is fixed, not the core count, so equal pixels still give
// equal files on every machine.
constexpr int kStrips = 4;
constexpr int kZlibLevel = 3;

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xff);
}

void put_chunk(std::string& out, const char* type, std::string_view data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const size_t start = out.size();
  out.append(type, 4);
  out.append(data);
  const auto* bytes = reinterpret_cast<const Bytef*>(out.data() + start);
  put_u32(out, static_cast<std::uint32_t>(crc32(0, bytes, static_cast<uInt>(out.size() - start))));
}

// One strip of filtered rows as raw deflate; `last` ends the stream.
std::string deflate_strip(const std::uint8_t* data, size_t size, bool last) {
  z_stream z{};
  if (deflateInit2(&z, kZlibLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw RenderError("zlib: cannot initialise deflate");
  std::string out(deflateBound(&z, size) + 16, '\0');
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  // The input in pieces, each a look at the stop flag; deflate without a flush decides its
  // output by its window alone, so the bytes do not depend on the pieces.
  constexpr size_t kPiece = size_t(1) << 20;
  int rc = Z_OK;
  for (size_t at = 0; rc == Z_OK;) {
    if (core::interrupt_flag().load(std::memory_order_relaxed)) {
      deflateEnd(&z);
      core::throw_if_interrupted();
    }
    const size_t n = std::min(kPiece, size - at);
    z.next_in = const_cast<Bytef*>(data + at);
    z.avail_in = static_cast<uInt>(n);
    at += n;
    const bool end = at == size;
    rc = deflate(&z, end ? (last ? Z_FINISH : Z_SYNC_FLUSH) : Z_NO_FLUSH);
    if (end) break;
    if (rc == Z_OK && z.avail_in != 0) rc = Z_BUF_ERROR;
  }
  const bool ok = last ? rc == Z_STREAM_END : rc == Z_OK && z.avail_in == 0;
  out.resize(z.total_out);
  deflateEnd(&z);
  if (!ok) throw RenderError("zlib: deflate failed");
  return out;
}

// The PNG's image data: filter byte 2 ("up") then the row minus the row above, rows from
// the top, RGB or RGBA.
std::vector<std::uint8_t> filtered_rows(const Image& im, int channels) {
  const size_t row = static_cast<size_t>(im.width) * channels;
  std::vector<std::uint8_t> out((row + 1) * im.height);
  std::vector<std::uint8_t> prev(row, 0), cur(row);
  for (int y = 0; y < im.height; ++y) {
    if (y % 64 == 0) core::throw_if_interrupted();
    const std::uint8_t* src = im.pixel(0, y);
    if (channels == 4) {
      std::copy(src, src + row, cur.begin());
    } else {
      for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c) cur[x * 3 + c] = src[x * 4 + c];
    }
    std::uint8_t* dst = &out[y * (row + 1)];
    dst[0] = 2;
    for (size_t i = 0; i < row; ++i) dst[1 + i] = static_cast<std::uint8_t>(cur[i] - prev[i]);
    std::swap(prev, cur);
  }
  return out;
}

std::string zlib_stream(const std::vector<std::uint8_t>& data, int rows) {
  const size_t row_bytes = data.size() / rows;
  const int strips = std::min(kStrips, rows);
  std::vector<std::string> parts(strips);
  std::vector<uLong> sums(strips);
  std::vector<size_t> begin(strips + 1);
  for (int i = 0; i <= strips; ++i) begin[i] = row_bytes * (size_t(rows) * i / strips);
  // One thread a strip; the pool rethrows the first strip's error after all have finished.
  core::run_tasks(static_cast<size_t>(strips),
                  [&](size_t i) {
                    const size_t n = begin[i + 1] - begin[i];
                    parts[i] = deflate_strip(data.data() + begin[i], n, i == size_t(strips) - 1);
                    sums[i] = adler32(adler32(0, nullptr, 0), data.data() + begin[i],
                                      static_cast<uInt>(n));
                  },
                  {strips, nullptr, false});
  std::string out = "\x78\x5e";  // deflate, 32 KiB window, "default" level class; % 31 == 0
  uLong sum = sums[0];
  for (int i = 0; i < strips; ++i) {
    out += parts[i];
    if (i > 0) sum = adler32_combine(sum, sums[i], static_cast<z_off_t>(begin[i + 1] - begin[i]));
  }
  put_u32(out, static_cast<std::uint32_t>(sum));
  return out;
}

}  // namespace

std::string Image::png_bytes(const std::string& description) const {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    throw RenderError("png_bytes: image is empty or inconsistent: " + description);
  bool opaque = true;
  for (size_t i = 3; i < rgba.size(); i += 4) opaque = opaque && rgba[i] == 255;
  const int channels = opaque ? 3 : 4;
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(width));
  put_u32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string{8, static_cast<char>(opaque ? 2 : 6), 0, 0, 0};  // 8 bit, RGB(A)
  put_chunk(png, "IHDR", ihdr);
  // No tIME: equal pixels give equal files.
  put_chunk(png, "tEXt", std::string("Software") + '\0' + "washboard render");
  put_chunk(png, "tEXt", std::string("Description") + '\0' + description);
  put_chunk(png, "IDAT", zlib_stream(filtered_rows(*this, channels), height));
  put_chunk(png, "IEND", "");
  return png;
}

void Image::write_png(const std::string& path, const std::string& description) const {
  core::write_file_atomic(path, png_bytes(description));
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

// The PNG's bytes as a stdio stream for libpng, read a buffer (8 KiB) at a time: a stop
// request fails the next read, so that a decode of 25 Mpx ends within milliseconds.
struct MemorySource {
  std::string_view bytes;
  std::size_t at = 0;
};

ssize_t read_memory(void* cookie, char* buffer, std::size_t size) {
  auto* m = static_cast<MemorySource*>(cookie);
  if (core::interrupt_flag().load(std::memory_order_relaxed)) return -1;
  const std::size_t n = std::min(size, m->bytes.size() - m->at);
  std::memcpy(buffer, m->bytes.data() + m->at, n);
  m->at += n;
  return static_cast<ssize_t>(n);
}

std::uint32_t big_endian32(std::string_view b, std::size_t at) {
  return (std::uint32_t(std::uint8_t(b[at])) << 24) |
         (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint32_t(std::uint8_t(b[at + 3]));
}

// The chunks of a PNG that make its pixels (IHDR, PLTE, tRNS, the colour-space chunks, IDAT,
// IEND), checked before libpng sees them: every chunk must fit in the file, and IHDR's
// pixels must be within `max_pixels`. Text, ICC profiles and private chunks are left out:
// they do not change the pixels, and libpng takes a chunk's declared length on trust (a
// 182-byte file whose tEXt claimed 1.6 GB had it allocate and clear that much; found by
// fuzzing).
std::string pixel_chunks(std::string_view b, const std::string& name, long long max_pixels) {
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  if (b.substr(0, 8) != kSignature)
    throw RenderError("cannot read PNG " + name + ": not a PNG file");
  static const std::string_view kKept[] = {"IHDR", "PLTE", "tRNS", "gAMA", "cHRM",
                                           "sRGB", "sBIT", "IDAT", "IEND"};
  std::string out(kSignature);
  for (std::size_t at = 8; at < b.size();) {
    if (b.size() - at < 12) throw RenderError("cannot read PNG " + name + ": truncated chunk");
    const std::uint32_t length = big_endian32(b, at);
    const std::string_view type = b.substr(at + 4, 4);
    if (length > b.size() - at - 12)
      throw RenderError("cannot read PNG " + name + ": chunk " + std::string(type) + " declares " +
                        std::to_string(length) + " bytes, more than the file holds");
    if (at == 8) {
      if (type != "IHDR" || length != 13)
        throw RenderError("cannot read PNG " + name + ": the first chunk is not IHDR");
      const long long w = big_endian32(b, at + 8), h = big_endian32(b, at + 12);
      // Each side first: the product of two 32-bit sides can overflow 64 bits.
      if (w > max_pixels || h > max_pixels || w * h > max_pixels)
        throw RenderError("PNG " + name + " is " + std::to_string(w) + " x " + std::to_string(h) +
                          " pixels, more than the limit of " + std::to_string(max_pixels) +
                          " pixels");
    }
    if (std::find(std::begin(kKept), std::end(kKept), type) != std::end(kKept))
      out.append(b.substr(at, 12 + length));
    at += 12 + length;
    if (type == "IEND") break;
  }
  return out;
}

}  // namespace

Image decode_png(std::string_view bytes, const std::string& name, long long max_pixels) {
  const std::string checked = pixel_chunks(bytes, name, max_pixels);
  bytes = checked;
  MemorySource source{bytes};
  cookie_io_functions_t io{};
  io.read = read_memory;
  std::unique_ptr<FILE, int (*)(FILE*)> stream(::fopencookie(&source, "r", io), &std::fclose);
  if (!stream) throw RenderError("cannot read PNG " + name + ": no stream for it");
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_stdio(&img, stream.get())) {
    core::throw_if_interrupted();
    throw RenderError("cannot read PNG " + name + ": " + img.message);
  }
  // libpng's simplified API frees its state in finish_read, or here when we give up.
  struct Release {
    png_image* img;
    bool done = false;
    ~Release() {
      if (!done) png_image_free(img);
    }
  } release{&img};
  const long long pixels = static_cast<long long>(img.width) * img.height;
  if (pixels > max_pixels)
    throw RenderError("PNG " + name + " is " + std::to_string(img.width) + " x " +
                      std::to_string(img.height) + " pixels, more than the limit of " +
                      std::to_string(max_pixels) + " pixels");
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  release.done = true;  // finish_read frees the state, whether it succeeds or not
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    core::throw_if_interrupted();  // the read that failed was the stop request's
    throw RenderError("cannot decode PNG " + name + ": " + img.message);
  }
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
    if (px % (size_t(1) << 20) == 0) core::throw_if_interrupted();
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

namespace {

// Whether each pixel lies within `radius` pixels (a square) of a set one: a box dilation,
// one running count along the rows and one down the columns, so that its cost does not
// grow with how many pixels are set (a halo painted per changed pixel took 13 s on a
// 4900 x 4900 figure whose every pixel changed).
std::vector<std::uint8_t> dilated(const std::vector<std::uint8_t>& mask, int w, int h, int radius) {
  std::vector<std::uint8_t> rows(mask.size()), out(mask.size());
  for (int y = 0; y < h; ++y) {
    if (y % 64 == 0) core::throw_if_interrupted();
    const std::uint8_t* m = &mask[static_cast<std::size_t>(y) * w];
    std::uint8_t* r = &rows[static_cast<std::size_t>(y) * w];
    int count = 0;
    for (int x = 0; x < std::min(radius, w); ++x) count += m[x];
    for (int x = 0; x < w; ++x) {
      if (x + radius < w) count += m[x + radius];
      if (x - radius - 1 >= 0) count -= m[x - radius - 1];
      r[x] = count > 0;
    }
  }
  std::vector<int> counts(static_cast<std::size_t>(w), 0);
  auto row = [&](int y) { return &rows[static_cast<std::size_t>(y) * w]; };
  for (int y = 0; y < std::min(radius, h); ++y)
    for (int x = 0; x < w; ++x) counts[x] += row(y)[x];
  for (int y = 0; y < h; ++y) {
    if (y % 64 == 0) core::throw_if_interrupted();
    if (y + radius < h)
      for (int x = 0; x < w; ++x) counts[x] += row(y + radius)[x];
    if (y - radius - 1 >= 0)
      for (int x = 0; x < w; ++x) counts[x] -= row(y - radius - 1)[x];
    std::uint8_t* o = &out[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) o[x] = counts[x] > 0;
  }
  return out;
}

}  // namespace

Image difference_image(const Image& a, const Image& b) {
  const int w = std::max(a.width, b.width), h = std::max(a.height, b.height);
  Image out(std::max(w, 1), std::max(h, 1));
  std::vector<std::uint8_t> changed(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y) {
    if (y % 64 == 0) core::throw_if_interrupted();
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
      o[0] = o[1] = o[2] = static_cast<std::uint8_t>(191 + (p[0] + p[1] + p[2]) / 12);
      changed[static_cast<std::size_t>(y) * w + x] = diff > 0;
    }
  }
  // Amplified: a pale halo of kHalo pixels around the changed ones (not over the magenta
  // outside either image), so that one changed pixel shows on a page that shows the figure
  // at a third of its size; the changed pixels themselves in red.
  constexpr int kHalo = 4;
  const std::vector<std::uint8_t> halo = dilated(changed, w, h, kHalo);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      std::uint8_t* o = out.pixel(x, y);
      if (changed[i]) {
        o[0] = 220, o[1] = o[2] = 0;
      } else if (halo[i] && o[0] == o[1] && o[1] == o[2]) {
        o[0] = 255, o[1] = o[2] = 190;
      }
    }
  return out;
}

}  // namespace washboard::render
