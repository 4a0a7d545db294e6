#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace washboard::render {

// An 8-bit RGBA picture, rows from the top, no padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  Image(int w, int h);

  std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<size_t>(y) * width + x) * 4];
  }

  // The checksum of docs/architecture.md §7: SHA-256 over width and height (little-endian uint32)
  // then the RGBA bytes row by row from the top. Lower-case hex.
  std::string pixel_sha256() const;

  // An 8-bit PNG (RGB when every pixel is opaque, else RGBA) with tEXt "Software" and
  // "Description" and no tIME, so equal pixels give equal files. Throws RenderError.
  std::string png_bytes(const std::string& description) const;
  // png_bytes written with core::write_file_atomic (so a reader never sees half a file;
  // core::OutputError when it cannot be written).
  void write_png(const std::string& path, const std::string& description) const;
};

// Reads an 8-bit PNG written by write_png (or any 8-bit RGB/RGBA PNG). Throws RenderError.
Image read_png(const std::string& path);

// Decodes a PNG held in memory (`name` for messages). One of more than `max_pixels` pixels
// is refused from its header, before any pixel memory is taken: a PNG of a few megabytes
// can declare 40000 x 40000 pixels (6.4 GB decoded). Throws RenderError.
Image decode_png(std::string_view bytes, const std::string& name, long long max_pixels);

// Root-mean-square difference on the 0..255 scale as matplotlib's calculate_rms (and so
// pytest-mpl) computes it: over R, G and B when both images are opaque (matplotlib drops
// an alpha channel that is 255 everywhere), over R, G, B and A otherwise. Images of
// different size give +infinity.
double rms_difference(const Image& a, const Image& b);

// How two images of the same size differ; all zero when their pixels are equal.
struct PixelDifference {
  double rms = 0;                  // as rms_difference()
  int max_channel_difference = 0;  // largest |a - b| of any channel, 0..255
  long long differing_pixels = 0;  // pixels with any channel different
};
// Throws RenderError when the sizes differ.
PixelDifference pixel_difference(const Image& a, const Image& b);

// A picture of where a and b differ: a pale grey copy of a, changed pixels in red inside a
// pink halo (visible when the picture is shown small), pixels outside one of them magenta.
Image difference_image(const Image& a, const Image& b);

}  // namespace washboard::render
