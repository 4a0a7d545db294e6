#pragma once

// Text: FreeType glyphs from the DejaVu fonts of fonts-dejavu-core, laid out from a small
// TeX-like markup that the paper's labels need:
//   _x  _{..}  subscript        ^x  ^{..}  superscript      {..}  grouping
//   \alpha .. \omega, \Gamma .. \Omega   Greek letters by name
//   \times \cdot \pm \minus \infty \approx \leq \geq \sim \propto \partial \deg
//   \,  thin space     \{ \} \_ \^ \\   literal characters
// UTF-8 passes through. An unknown \command is drawn as written, so a typo shows.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace washboard::render {

enum class FontFamily { kSans, kSerif };

struct GlyphKey {
  int face = 0;  // 0 sans, 1 serif
  int pixel_size = 0;
  std::uint32_t glyph = 0;
  bool operator==(const GlyphKey&) const = default;
};

// One glyph at a pen position (integer pixels) relative to the layout origin: the left end
// of the baseline; y grows downwards.
struct PlacedGlyph {
  GlyphKey key;
  int x = 0, y = 0;
};

struct TextLayout {
  std::vector<PlacedGlyph> glyphs;
  int width = 0;    // pen advance in pixels
  int ascent = 0;   // nominal height above the baseline (cap height, raised for superscripts)
  int descent = 0;  // nominal depth below the baseline (lowered for subscripts)
  int height() const { return ascent + descent; }
};

TextLayout layout_text(std::string_view markup, FontFamily family, double pixel_size);

// A rendered glyph: coverage bitmap and its offset from the pen position.
struct GlyphImage {
  int left = 0, top = 0, width = 0, height = 0;
  std::vector<std::uint8_t> coverage;
};
const GlyphImage& glyph_image(const GlyphKey& key);

// "FreeType 2.12.1": part of the golden-checksum key, as hinting changes between versions.
std::string freetype_version();

}  // namespace washboard::render
