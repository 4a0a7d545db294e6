#pragma once

// Drawing primitives in pixel coordinates (origin top left, y down, pixel centres at .5),
// recorded on the CPU as triangles and glyph quads and rasterised in one GL pass.
// Edges are anti-aliased in the geometry, not by multisampling: every edge gets a fringe one
// pixel wide, centred on it, whose alpha falls from the shape's to 0, so a pixel centre
// sampled in it sees the pixel's coverage by the edge. Fringes are translucent, so shapes
// that meet must share their fringe vertices (one strip per polyline, one per band) or
// meet on whole pixels without fringes (cells): overlapping fringes would add up.

#include <cstdint>
#include <string_view>
#include <vector>

#include "render/color.h"
#include "render/image.h"
#include "render/text.h"

namespace washboard::render {

class GlLease;  // render/gl_context.h

struct Vec2 {
  double x = 0, y = 0;
};

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  bool contains(Vec2 p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
  bool intersects(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  Rect inset(double d) const { return {x0 + d, y0 + d, x1 - d, y1 - d}; }
};

enum class Dash { kSolid, kDashed, kDotted, kDashDot };

struct Stroke {
  Color color = colors::black;
  double width = 1.0;  // pixels
  Dash dash = Dash::kSolid;
  bool round_caps = false;
};

enum class MarkerShape { kCircle, kSquare, kTriangle, kDiamond, kPlus, kCross };

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kCenter, kBaseline, kBottom };

struct TextStyle {
  FontFamily family = FontFamily::kSerif;
  double pixel_size = 12;
  Color color = colors::black;
  HAlign h = HAlign::kLeft;
  VAlign v = VAlign::kBaseline;
  int rotation = 0;  // degrees counter-clockwise: 0 or 90
};

class Canvas {
 public:
  static constexpr int kMaxSide = 16384;
  static constexpr long kMaxPixels = 64L * 1024 * 1024;

  // Throws RenderError for a size that is not positive or too large to allocate.
  Canvas(int width, int height, Color background = colors::white);

  int width() const { return width_; }
  int height() const { return height_; }

  // Everything drawn after this is cut to the rectangle (rounded to whole pixels).
  void set_clip(const Rect& r);
  void reset_clip();

  void fill_rect(const Rect& r, Color c);
  // A tile of a mosaic (heatmap cell, colour bar step): edges rounded to whole pixels and
  // no fringe, so neighbours sharing an edge meet without a seam or an overlap.
  void fill_cell(const Rect& r, Color c);
  void fill_convex(const std::vector<Vec2>& polygon, Color c);
  // The area between two polylines, upper[k] paired with lower[k] (same size): one strip,
  // so its intervals meet without seams. The polylines may cross.
  void fill_band(const std::vector<Vec2>& upper, const std::vector<Vec2>& lower, Color c);
  // Non-finite points split the line; segments far outside the canvas are clipped first
  // so that huge coordinates cannot lose float precision.
  void stroke(const std::vector<Vec2>& points, const Stroke& s, bool closed = false);
  void line(Vec2 a, Vec2 b, const Stroke& s) { stroke({a, b}, s); }
  void marker(Vec2 centre, MarkerShape shape, double size, Color c, bool filled, double edge_width);

  // Draws text anchored at pos (snapped to a whole pixel so glyphs stay sharp) and returns
  // the box it occupies.
  Rect text(Vec2 pos, std::string_view markup, const TextStyle& style);
  // The box text would occupy, without drawing.
  static Rect text_box(Vec2 pos, const TextLayout& layout, const TextStyle& style);

  // Draws in a context leased for the call, or in the one given (current in this thread).
  Image rasterize() const;
  Image rasterize(const GlLease& lease) const;
  size_t vertex_count() const { return verts_.size(); }

  struct Vertex {
    float x, y, u, v;
    std::uint8_t r, g, b, a;
  };
  struct Glyph {
    GlyphKey key;
    int x, y, rotation;
    Color color;
  };
  struct Item {
    int clip[4];  // x, y, w, h in pixels; w < 0 for none
    bool text;
    bool opaque;  // drawn without blending
    size_t begin, end;
  };

 private:
  // A colour with its alpha kept unquantised, to be scaled by coverage per vertex.
  struct Paint {
    std::uint8_t r, g, b;
    float a;
  };
  // Cross-section of a strip: outer, inner, inner, outer; alpha 0 outside, cover inside.
  struct Section {
    Vec2 p[4];
    float cover;
  };
  static Paint paint(Color c);
  void tri(Vec2 a, float ca, Vec2 b, float cb, Vec2 c, float cc, const Paint& k);
  void quad(Vec2 a, float ca, Vec2 b, float cb, Vec2 c, float cc, Vec2 d, float cd, const Paint& k);
  void ribbon(const std::vector<Section>& sections, const Paint& k);
  // A pie slice around c from direction (cos a0, sin a0) through sweep radians: full cover
  // inside radius hi, falling to 0 at radius ho.
  void fan(Vec2 c, double a0, double sweep, double hi, double ho, float cover, const Paint& k);
  void disc(Vec2 c, double r, Color col);
  void stroke_piece(const std::vector<Vec2>& pts, const Stroke& s, bool closed);
  Item& current_item(bool text, bool opaque);

  int width_, height_;
  Color background_;
  int clip_[4] = {0, 0, -1, -1};
  bool opaque_ = false;
  Rect clip_rect_;
  std::vector<Vertex> verts_;
  std::vector<Glyph> glyphs_;
  std::vector<Item> items_;
};

// Makes `contexts` GL contexts ready to draw, each holding its program and glyph atlas and
// having drawn one small canvas, so that llvmpipe has built its shaders for them: a fresh
// context's first figure costs 40-70 ms more than its next ones. A caller with a core to
// spare (the report, while it fits) pays that in advance. Throws RenderError as GlLease does.
void prepare_drawing(std::size_t contexts);

}  // namespace washboard::render
