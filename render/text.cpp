#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cctype>
#include <cmath>
#include <memory>
#include <unordered_map>

#include "render/error.h"

#ifndef WASHBOARD_FONT_DIR
#define WASHBOARD_FONT_DIR "/usr/share/fonts/truetype/dejavu"
#endif

namespace washboard::render {
namespace {

struct KeyHash {
  size_t operator()(const GlyphKey& k) const {
    return (size_t(k.glyph) * 1000003u) ^ (size_t(k.pixel_size) * 131u) ^ size_t(k.face);
  }
};

struct GlyphInfo {
  long advance_26_6 = 0;
  GlyphImage image;
};

// FreeType state, one per thread: an FT_Face may not be used from two threads at once, and
// figures are laid out in parallel. Loading the two faces costs about a millisecond.
class Fonts {
 public:
  static Fonts& get() {
    thread_local Fonts fonts;
    return fonts;
  }

  FT_Face face(int index, int pixel_size) {
    FT_Face f = faces_[index];
    if (current_size_[index] != pixel_size) {
      if (FT_Set_Pixel_Sizes(f, 0, static_cast<FT_UInt>(pixel_size)) != 0)
        throw RenderError("FreeType cannot set size " + std::to_string(pixel_size));
      current_size_[index] = pixel_size;
    }
    return f;
  }

  std::uint32_t char_index(int index, std::uint32_t codepoint) {
    return FT_Get_Char_Index(faces_[index], codepoint);
  }

  const GlyphInfo& info(const GlyphKey& key) {
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    FT_Face f = face(key.face, key.pixel_size);
    // Light hinting snaps only vertically: glyph shapes stay true, baselines stay crisp.
    if (FT_Load_Glyph(f, key.glyph, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0)
      throw RenderError("FreeType cannot render glyph " + std::to_string(key.glyph));
    GlyphInfo g;
    const FT_GlyphSlot slot = f->glyph;
    g.advance_26_6 = slot->advance.x;
    g.image.left = slot->bitmap_left;
    g.image.top = slot->bitmap_top;
    g.image.width = static_cast<int>(slot->bitmap.width);
    g.image.height = static_cast<int>(slot->bitmap.rows);
    g.image.coverage.resize(static_cast<size_t>(g.image.width) * g.image.height);
    for (int y = 0; y < g.image.height; ++y)
      for (int x = 0; x < g.image.width; ++x)
        g.image.coverage[static_cast<size_t>(y) * g.image.width + x] =
            slot->bitmap.buffer[y * slot->bitmap.pitch + x];
    return cache_.emplace(key, std::move(g)).first->second;
  }

  long kerning(int index, int pixel_size, std::uint32_t left, std::uint32_t right) {
    FT_Face f = face(index, pixel_size);
    if (!FT_HAS_KERNING(f)) return 0;
    FT_Vector delta{};
    FT_Get_Kerning(f, left, right, FT_KERNING_DEFAULT, &delta);
    return delta.x;
  }

  FT_Library library() const { return lib_; }

 private:
  Fonts() {
    if (FT_Init_FreeType(&lib_) != 0) throw RenderError("FreeType initialisation failed");
    const char* files[2] = {WASHBOARD_FONT_DIR "/DejaVuSans.ttf",
                            WASHBOARD_FONT_DIR "/DejaVuSerif.ttf"};
    for (int i = 0; i < 2; ++i)
      if (FT_New_Face(lib_, files[i], 0, &faces_[i]) != 0)
        throw RenderError(std::string("cannot load font ") + files[i] +
                          " (Debian package fonts-dejavu-core)");
  }
  ~Fonts() {
    for (FT_Face f : faces_)
      if (f) FT_Done_Face(f);
    FT_Done_FreeType(lib_);
  }

  FT_Library lib_ = nullptr;
  FT_Face faces_[2] = {nullptr, nullptr};
  int current_size_[2] = {0, 0};
  std::unordered_map<GlyphKey, GlyphInfo, KeyHash> cache_;
};

std::uint32_t named_symbol(std::string_view name) {
  struct Entry {
    const char* name;
    std::uint32_t code;
  };
  static const Entry table[] = {
      {"alpha", 0x3B1},   {"beta", 0x3B2},   {"gamma", 0x3B3},   {"delta", 0x3B4},
      {"epsilon", 0x3B5}, {"zeta", 0x3B6},   {"eta", 0x3B7},     {"theta", 0x3B8},
      {"iota", 0x3B9},    {"kappa", 0x3BA},  {"lambda", 0x3BB},  {"mu", 0x3BC},
      {"nu", 0x3BD},      {"xi", 0x3BE},     {"pi", 0x3C0},      {"rho", 0x3C1},
      {"sigma", 0x3C3},   {"tau", 0x3C4},    {"upsilon", 0x3C5}, {"phi", 0x3C6},
      {"chi", 0x3C7},     {"psi", 0x3C8},    {"omega", 0x3C9},   {"Gamma", 0x393},
      {"Delta", 0x394},   {"Theta", 0x398},  {"Lambda", 0x39B},  {"Xi", 0x39E},
      {"Pi", 0x3A0},      {"Sigma", 0x3A3},  {"Phi", 0x3A6},     {"Psi", 0x3A8},
      {"Omega", 0x3A9},   {"times", 0xD7},   {"cdot", 0xB7},     {"pm", 0xB1},
      {"minus", 0x2212},  {"infty", 0x221E}, {"approx", 0x2248}, {"leq", 0x2264},
      {"geq", 0x2265},    {"sim", 0x223C},   {"propto", 0x221D}, {"partial", 0x2202},
      {"deg", 0xB0},      {"ell", 0x2113},   {"simeq", 0x2243},  {"prime", 0x2032}};
  for (const Entry& e : table)
    if (name == e.name) return e.code;
  return 0;
}

// A codepoint with its size and baseline shift, before glyph lookup.
struct Styled {
  std::uint32_t code;
  int level;     // script depth: size factor 0.7^level
  double shift;  // baseline shift in units of the base size, positive = up
};

std::uint32_t decode_utf8(std::string_view s, size_t& i) {
  const auto c = static_cast<unsigned char>(s[i++]);
  if (c < 0x80) return c;
  int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
  std::uint32_t code = c & (0x3F >> extra);
  for (; extra > 0 && i < s.size(); --extra) code = (code << 6) | (s[i++] & 0x3F);
  return code;
}

class MarkupParser {
 public:
  explicit MarkupParser(std::string_view s) : s_(s) {}
  std::vector<Styled> parse() {
    std::vector<Styled> out;
    sequence(out, 0, 0.0, false);
    return out;
  }

 private:
  // Parses up to the closing brace (in a group) or the end.
  void sequence(std::vector<Styled>& out, int level, double shift, bool in_group) {
    while (i_ < s_.size()) {
      if (s_[i_] == '}') {
        ++i_;
        if (in_group) return;
        continue;  // a stray brace is dropped
      }
      atom(out, level, shift);
    }
  }

  static double scale(int level) { return std::pow(0.7, level); }

  void atom(std::vector<Styled>& out, int level, double shift) {
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      sequence(out, level, shift, true);
    } else if (c == '_' || c == '^') {
      ++i_;
      if (i_ >= s_.size()) {
        out.push_back({static_cast<std::uint32_t>(c), level, shift});
        return;
      }
      const int sub_level = std::min(level + 1, 3);
      const double delta = (c == '^' ? 0.38 : -0.2) * scale(level);
      atom(out, sub_level, shift + delta);
    } else if (c == '\\') {
      ++i_;
      if (i_ >= s_.size()) {
        out.push_back({'\\', level, shift});
        return;
      }
      size_t start = i_;
      while (i_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[i_]))) ++i_;
      if (i_ == start) {  // escaped punctuation or spacing
        const char e = s_[i_++];
        if (e == ',')
          out.push_back({0x2009, level, shift});
        else if (e == ' ')
          out.push_back({' ', level, shift});
        else
          out.push_back({static_cast<std::uint32_t>(e), level, shift});
        return;
      }
      const std::string_view name = s_.substr(start, i_ - start);
      if (std::uint32_t code = named_symbol(name)) {
        out.push_back({code, level, shift});
      } else {
        out.push_back({'\\', level, shift});
        for (char n : name) out.push_back({static_cast<std::uint32_t>(n), level, shift});
      }
      // As TeX, one space after a command word is swallowed ("\delta H" reads dH), but
      // only before a letter: "\alpha [mm]" keeps its space before the unit.
      if (i_ + 1 < s_.size() && s_[i_] == ' ' &&
          std::isalpha(static_cast<unsigned char>(s_[i_ + 1])))
        ++i_;
    } else {
      std::uint32_t code = decode_utf8(s_, i_);
      // In scripts a hyphen is always a minus sign (10^{-9}); in running text it stays.
      if (code == '-' && level > 0) code = 0x2212;
      out.push_back({code, level, shift});
    }
  }

  std::string_view s_;
  size_t i_ = 0;
};

}  // namespace

TextLayout layout_text(std::string_view markup, FontFamily family, double pixel_size) {
  TextLayout layout;
  if (!(pixel_size >= 1.0) || pixel_size > 2000.0)
    throw RenderError("text size out of range: " + std::to_string(pixel_size));
  Fonts& fonts = Fonts::get();
  const int preferred = family == FontFamily::kSans ? 0 : 1;
  const std::vector<Styled> chars = MarkupParser(markup).parse();
  long pen = 0;  // 26.6 fixed point: integer arithmetic keeps layouts identical everywhere
  GlyphKey prev{};
  bool have_prev = false;
  // Nominal box: DejaVu's cap height is 0.73 em; digits and capitals fill it.
  double top = 0.73 * pixel_size, bottom = 0.24 * pixel_size;
  for (const Styled& ch : chars) {
    const int size =
        std::max(1, static_cast<int>(std::lround(pixel_size * std::pow(0.7, ch.level))));
    int face = preferred;
    std::uint32_t index = fonts.char_index(face, ch.code);
    if (index == 0) {
      const std::uint32_t other = fonts.char_index(1 - face, ch.code);
      if (other != 0) face = 1 - face, index = other;
    }
    const GlyphKey key{face, size, index};
    if (have_prev && prev.face == key.face && prev.pixel_size == key.pixel_size)
      pen += fonts.kerning(face, size, prev.glyph, key.glyph);
    const int y = -static_cast<int>(std::lround(ch.shift * pixel_size));
    layout.glyphs.push_back({key, static_cast<int>((pen + 32) >> 6), y});
    pen += fonts.info(key).advance_26_6;
    prev = key;
    have_prev = true;
    top = std::max(top, 0.73 * size - y);
    bottom = std::max(bottom, 0.24 * size + y);
  }
  layout.width = static_cast<int>((pen + 32) >> 6);
  layout.ascent = static_cast<int>(std::lround(top));
  layout.descent = static_cast<int>(std::lround(bottom));
  return layout;
}

const GlyphImage& glyph_image(const GlyphKey& key) {
  return Fonts::get().info(key).image;
}

std::string freetype_version() {
  FT_Int major = 0, minor = 0, patch = 0;
  FT_Library_Version(Fonts::get().library(), &major, &minor, &patch);
  return "FreeType " + std::to_string(major) + "." + std::to_string(minor) + "." +
         std::to_string(patch);
}

}  // namespace washboard::render
