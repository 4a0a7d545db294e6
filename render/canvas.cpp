#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <unordered_map>

#include "render/error.h"
#include "render/gl_context.h"

namespace washboard::render {

Canvas::Canvas(int width, int height, Color background)
    : width_(width), height_(height), background_(background) {
  if (width <= 0 || height <= 0)
    throw RenderError("figure size must be positive, got " + std::to_string(width) + "x" +
                      std::to_string(height));
  if (width > kMaxSide || height > kMaxSide || long(width) * height > kMaxPixels)
    throw RenderError("figure size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is too large (at most " + std::to_string(kMaxSide) + " a side and " +
                      std::to_string(kMaxPixels) + " pixels)");
  clip_rect_ = {0, 0, double(width), double(height)};
}

void Canvas::set_clip(const Rect& r) {
  const int x0 = std::clamp(int(std::lround(r.x0)), 0, width_);
  const int y0 = std::clamp(int(std::lround(r.y0)), 0, height_);
  const int x1 = std::clamp(int(std::lround(r.x1)), x0, width_);
  const int y1 = std::clamp(int(std::lround(r.y1)), y0, height_);
  clip_[0] = x0, clip_[1] = y0, clip_[2] = x1 - x0, clip_[3] = y1 - y0;
  clip_rect_ = {double(x0), double(y0), double(x1), double(y1)};
}

void Canvas::reset_clip() {
  clip_[0] = clip_[1] = 0, clip_[2] = clip_[3] = -1;
  clip_rect_ = {0, 0, double(width_), double(height_)};
}

Canvas::Item& Canvas::current_item(bool text) {
  if (items_.empty() || items_.back().text != text ||
      !std::equal(clip_, clip_ + 4, items_.back().clip)) {
    Item item{{clip_[0], clip_[1], clip_[2], clip_[3]}, text, 0, 0};
    item.begin = item.end = text ? glyphs_.size() : verts_.size();
    items_.push_back(item);
  }
  return items_.back();
}

void Canvas::tri(Vec2 a, Vec2 b, Vec2 c, Color col) {
  Item& item = current_item(false);
  auto u8 = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255));
  };
  const std::uint8_t r = u8(col.r), g = u8(col.g), bl = u8(col.b), al = u8(col.a);
  for (Vec2 p : {a, b, c}) verts_.push_back({float(p.x), float(p.y), -1.f, -1.f, r, g, bl, al});
  item.end = verts_.size();
}

void Canvas::fill_rect(const Rect& r, Color c) {
  tri({r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, c);
  tri({r.x0, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}, c);
}

void Canvas::fill_convex(const std::vector<Vec2>& p, Color c) {
  for (size_t i = 1; i + 1 < p.size(); ++i) tri(p[0], p[i], p[i + 1], c);
}

void Canvas::disc(Vec2 c, double r, Color col) {
  const int n = std::clamp(int(std::ceil(r * 2.5)), 8, 64);
  Vec2 prev{c.x + r, c.y};
  for (int i = 1; i <= n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const Vec2 cur{c.x + r * std::cos(a), c.y + r * std::sin(a)};
    tri(c, prev, cur, col);
    prev = cur;
  }
}

namespace {

// Liang-Barsky: clips segment a-b to r; false when nothing is left.
bool clip_segment(Vec2& a, Vec2& b, const Rect& r) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Vec2 a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

}  // namespace

void Canvas::stroke(const std::vector<Vec2>& points, const Stroke& s, bool closed) {
  if (points.size() < 2 || !(s.width > 0)) return;
  std::vector<Vec2> pts = points;
  // Closing through the second point again gives the first corner its join too.
  if (closed) pts.push_back(points.front()), pts.push_back(points[1]);
  const double margin = s.width + 8;
  const Rect bound{clip_rect_.x0 - margin, clip_rect_.y0 - margin, clip_rect_.x1 + margin,
                   clip_rect_.y1 + margin};
  // Split into visible pieces first, then dash each piece.
  std::vector<std::vector<Vec2>> pieces;
  std::vector<Vec2> piece;
  auto flush = [&] {
    if (piece.size() >= 2) pieces.push_back(piece);
    piece.clear();
  };
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    Vec2 a = pts[i], b = pts[i + 1];
    if (!finite(a) || !finite(b) || !clip_segment(a, b, bound)) {
      flush();
      continue;
    }
    if (piece.empty() || std::hypot(piece.back().x - a.x, piece.back().y - a.y) > 1e-9) {
      flush();
      piece.push_back(a);
    }
    piece.push_back(b);
  }
  flush();

  const double w = s.width;
  for (const auto& pc : pieces) {
    if (s.dash == Dash::kSolid) {
      stroke_piece(pc, s);
      continue;
    }
    if (s.dash == Dash::kDotted) {
      // Round dots read as dotted at any width; a butt-capped pattern turns into dashes.
      const double period = 2.2 * w, radius = 0.6 * w;
      double next = 0, walked = 0;
      for (size_t i = 0; i + 1 < pc.size(); ++i) {
        const double len = std::hypot(pc[i + 1].x - pc[i].x, pc[i + 1].y - pc[i].y);
        while (next <= walked + len) {
          const double t = len > 0 ? (next - walked) / len : 0;
          disc({pc[i].x + t * (pc[i + 1].x - pc[i].x), pc[i].y + t * (pc[i + 1].y - pc[i].y)},
               radius, s.color);
          next += period;
        }
        walked += len;
      }
      continue;
    }
    std::vector<double> pattern = s.dash == Dash::kDashed
                                      ? std::vector<double>{4.0 * w, 2.4 * w}
                                      : std::vector<double>{4.0 * w, 1.8 * w, 1.0 * w, 1.8 * w};
    size_t k = 0;
    double left = pattern[0];
    bool on = true;
    std::vector<Vec2> dash{pc[0]};
    for (size_t i = 0; i + 1 < pc.size(); ++i) {
      Vec2 a = pc[i];
      const Vec2 b = pc[i + 1];
      double len = std::hypot(b.x - a.x, b.y - a.y);
      while (len > left) {
        const double t = left / len;
        const Vec2 m{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        if (on) {
          dash.push_back(m);
          Stroke solid = s;
          solid.dash = Dash::kSolid;
          stroke_piece(dash, solid);
        }
        dash.assign(1, m);
        len -= left;
        a = m;
        on = !on;
        k = (k + 1) % pattern.size();
        left = pattern[k];
      }
      left -= len;
      dash.push_back(b);
    }
    if (on && dash.size() >= 2) {
      Stroke solid = s;
      solid.dash = Dash::kSolid;
      stroke_piece(dash, solid);
    }
  }
}

void Canvas::stroke_piece(const std::vector<Vec2>& pts, const Stroke& s) {
  const double hw = s.width / 2;
  std::vector<Vec2> p;
  for (const Vec2& q : pts)
    if (p.empty() || std::hypot(q.x - p.back().x, q.y - p.back().y) > 1e-6) p.push_back(q);
  if (p.size() < 2) return;
  // Quads per segment with round joins: robust for every turn angle, and overlaps are
  // invisible for opaque strokes.
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double dx = p[i + 1].x - p[i].x, dy = p[i + 1].y - p[i].y;
    const double len = std::hypot(dx, dy);
    const double nx = -dy / len * hw, ny = dx / len * hw;
    const Vec2 a{p[i].x + nx, p[i].y + ny}, b{p[i + 1].x + nx, p[i + 1].y + ny};
    const Vec2 c{p[i + 1].x - nx, p[i + 1].y - ny}, d{p[i].x - nx, p[i].y - ny};
    tri(a, b, c, s.color);
    tri(a, c, d, s.color);
    if (i > 0) {
      const double px = p[i].x - p[i - 1].x, py = p[i].y - p[i - 1].y;
      const double cross = (px * dy - py * dx) / (std::hypot(px, py) * len);
      const double dot = px * dx + py * dy;
      if (std::abs(cross) > 0.035 || dot < 0) disc(p[i], hw, s.color);
    }
  }
  if (s.round_caps) {
    disc(p.front(), hw, s.color);
    disc(p.back(), hw, s.color);
  }
}

void Canvas::marker(Vec2 c, MarkerShape shape, double size, Color col, bool filled,
                    double edge_width) {
  if (!finite(c)) return;
  const double r = size / 2;
  std::vector<Vec2> poly;
  auto regular = [&](int n, double radius, double phase) {
    for (int i = 0; i < n; ++i) {
      const double a = phase + 2 * std::numbers::pi * i / n;
      poly.push_back({c.x + radius * std::cos(a), c.y + radius * std::sin(a)});
    }
  };
  Stroke edge{col, edge_width, Dash::kSolid, false};
  switch (shape) {
    case MarkerShape::kCircle:
      regular(std::clamp(int(std::ceil(r * 2.5)), 12, 64), r, 0);
      break;
    case MarkerShape::kSquare:
      regular(4, r * 1.25, std::numbers::pi / 4);
      break;
    case MarkerShape::kTriangle:
      regular(3, r * 1.3, -std::numbers::pi / 2);
      for (Vec2& q : poly) q.y += r * 0.25;  // centre the visual weight
      break;
    case MarkerShape::kDiamond:
      regular(4, r * 1.3, 0);
      break;
    case MarkerShape::kPlus:
    case MarkerShape::kCross: {
      const double k = shape == MarkerShape::kCross ? r * 0.85 : r * 1.2;
      edge.width = std::max(edge_width, size * 0.18);
      if (shape == MarkerShape::kPlus) {
        line({c.x - k, c.y}, {c.x + k, c.y}, edge);
        line({c.x, c.y - k}, {c.x, c.y + k}, edge);
      } else {
        line({c.x - k, c.y - k}, {c.x + k, c.y + k}, edge);
        line({c.x - k, c.y + k}, {c.x + k, c.y - k}, edge);
      }
      return;
    }
  }
  if (filled) fill_convex(poly, col);
  // The edge is drawn inside the outline so open and filled markers have the same size.
  std::vector<Vec2> inner = poly;
  for (Vec2& q : inner) {
    const double dx = q.x - c.x, dy = q.y - c.y, d = std::hypot(dx, dy);
    if (d > 0) q = {c.x + dx * (d - edge_width / 2) / d, c.y + dy * (d - edge_width / 2) / d};
  }
  if (!filled || edge_width > 0) {
    Stroke ring = edge;
    ring.width = std::max(edge_width, 0.5);
    stroke(inner, ring, true);
  }
}

namespace {

// Offset of the layout origin (left end of the baseline) from the anchor, in text space,
// in whole pixels.
std::pair<int, int> anchor_offset(const TextLayout& layout, const TextStyle& style) {
  int dx = 0, dy = 0;
  if (style.h == HAlign::kCenter) dx = -layout.width / 2;
  if (style.h == HAlign::kRight) dx = -layout.width;
  if (style.v == VAlign::kTop) dy = layout.ascent;
  if (style.v == VAlign::kCenter) dy = (layout.ascent - layout.descent) / 2;
  if (style.v == VAlign::kBottom) dy = -layout.descent;
  return {dx, dy};
}

}  // namespace

Rect Canvas::text_box(Vec2 pos, const TextLayout& layout, const TextStyle& style) {
  const auto [dx, dy] = anchor_offset(layout, style);
  const double px = std::round(pos.x), py = std::round(pos.y);
  const double tx0 = dx, tx1 = dx + layout.width, ty0 = dy - layout.ascent,
               ty1 = dy + layout.descent;
  // Text space (tx, ty) maps to the screen as (px + ty, py - tx) when rotated.
  if (style.rotation == 90) return {px + ty0, py - tx1, px + ty1, py - tx0};
  return {px + tx0, py + ty0, px + tx1, py + ty1};
}

Rect Canvas::text(Vec2 pos, std::string_view markup, const TextStyle& style) {
  if (style.rotation != 0 && style.rotation != 90)
    throw RenderError("text rotation must be 0 or 90 degrees");
  const TextLayout layout = layout_text(markup, style.family, style.pixel_size);
  const auto [dx, dy] = anchor_offset(layout, style);
  const int px = int(std::lround(pos.x)), py = int(std::lround(pos.y));
  Item& item = current_item(true);
  for (const PlacedGlyph& g : layout.glyphs) {
    const int tx = dx + g.x, ty = dy + g.y;
    if (style.rotation == 90)
      glyphs_.push_back({g.key, px + ty, py - tx, 90, style.color});
    else
      glyphs_.push_back({g.key, px + tx, py + ty, 0, style.color});
  }
  item.end = glyphs_.size();
  return text_box(pos, layout, style);
}

// ---------------------------------------------------------------------------------------
// GL rasterisation.

namespace {

constexpr int kAtlasSize = 2048;

struct GlState {
  const GlFunctions* gl = nullptr;
  GLuint program = 0, vao = 0, vbo = 0, atlas = 0;
  GLint u_size = -1, u_atlas = -1;
  std::unique_ptr<OffscreenTarget> target;
  // Shelf-packed glyph atlas, kept between figures.
  std::vector<std::uint8_t> pixels;
  std::unordered_map<std::uint64_t, std::pair<int, int>> where;
  int shelf_x = 0, shelf_y = 0, shelf_h = 0;
  int dirty_y0 = kAtlasSize, dirty_y1 = 0;

  void clear_atlas() {
    where.clear();
    std::fill(pixels.begin(), pixels.end(), 0);
    shelf_x = shelf_y = shelf_h = 0;
    dirty_y0 = 0, dirty_y1 = kAtlasSize;
  }

  // False when the atlas is full.
  bool place(const GlyphKey& key, std::pair<int, int>& out) {
    const std::uint64_t id =
        (std::uint64_t(key.face) << 60) | (std::uint64_t(key.pixel_size) << 40) | key.glyph;
    if (auto it = where.find(id); it != where.end()) {
      out = it->second;
      return true;
    }
    const GlyphImage& img = glyph_image(key);
    const int w = img.width + 1, h = img.height + 1;  // one texel gap against bleeding
    if (shelf_x + w > kAtlasSize) shelf_x = 0, shelf_y += shelf_h, shelf_h = 0;
    if (shelf_y + h > kAtlasSize || w > kAtlasSize) return false;
    out = {shelf_x, shelf_y};
    for (int y = 0; y < img.height; ++y)
      std::copy_n(&img.coverage[size_t(y) * img.width], img.width,
                  &pixels[size_t(shelf_y + y) * kAtlasSize + shelf_x]);
    dirty_y0 = std::min(dirty_y0, shelf_y);
    dirty_y1 = std::max(dirty_y1, shelf_y + h);
    shelf_x += w;
    shelf_h = std::max(shelf_h, h);
    where.emplace(id, out);
    return true;
  }
};

GLuint compile(const GlFunctions& gl, GLenum type, const char* src) {
  GLuint s = gl.glCreateShader(type);
  gl.glShaderSource(s, 1, &src, nullptr);
  gl.glCompileShader(s);
  GLint ok = 0;
  gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("shader compilation failed: ") + log);
  }
  return s;
}

// The state of the leased context, made in it at its first figure. One per context: GL
// objects belong to the context that made them.
GlState& gl_state(const GlLease& lease) {
  static std::mutex mutex;
  static std::vector<std::unique_ptr<GlState>> states;
  GlState* found;
  {
    std::lock_guard lock(mutex);
    if (states.size() <= lease.slot()) states.resize(lease.slot() + 1);
    if (!states[lease.slot()]) states[lease.slot()] = std::make_unique<GlState>();
    found = states[lease.slot()].get();
  }
  GlState& state = *found;
  if (state.gl) return state;
  const GlFunctions& gl = lease.context().gl();
  // Pixel coordinates map to window y directly (top row = window row 0), so glReadPixels
  // returns rows top first: the flip of OSMesa's bottom-up buffer is done by the projection.
  const char* vs = R"(#version 330 core
layout(location = 0) in vec2 pos;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 colour;
uniform vec2 size;
out vec2 v_uv;
out vec4 v_colour;
void main() {
  gl_Position = vec4(pos.x / size.x * 2.0 - 1.0, pos.y / size.y * 2.0 - 1.0, 0.0, 1.0);
  v_uv = uv;
  v_colour = colour;
})";
  // Glyph quads sit on whole pixels, so texelFetch copies coverage exactly: no filtering.
  const char* fs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D atlas;
out vec4 frag;
void main() {
  float cover = v_uv.x < 0.0 ? 1.0 : texelFetch(atlas, ivec2(floor(v_uv)), 0).r;
  frag = vec4(v_colour.rgb, v_colour.a * cover);
})";
  state.program = gl.glCreateProgram();
  gl.glAttachShader(state.program, compile(gl, GL_VERTEX_SHADER, vs));
  gl.glAttachShader(state.program, compile(gl, GL_FRAGMENT_SHADER, fs));
  gl.glLinkProgram(state.program);
  GLint ok = 0;
  gl.glGetProgramiv(state.program, GL_LINK_STATUS, &ok);
  if (!ok) throw RenderError("shader link failed");
  state.u_size = gl.glGetUniformLocation(state.program, "size");
  state.u_atlas = gl.glGetUniformLocation(state.program, "atlas");
  gl.glGenVertexArrays(1, &state.vao);
  gl.glGenBuffers(1, &state.vbo);
  gl.glBindVertexArray(state.vao);
  gl.glBindBuffer(GL_ARRAY_BUFFER, state.vbo);
  const auto stride = GLsizei(sizeof(Canvas::Vertex));
  gl.glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  gl.glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(8));
  gl.glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(16));
  for (GLuint i = 0; i < 3; ++i) gl.glEnableVertexAttribArray(i);
  gl.glGenTextures(1, &state.atlas);
  gl.glActiveTexture(GL_TEXTURE0);
  gl.glBindTexture(GL_TEXTURE_2D, state.atlas);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  state.pixels.assign(size_t(kAtlasSize) * kAtlasSize, 0);
  gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kAtlasSize, kAtlasSize, 0, GL_RED, GL_UNSIGNED_BYTE,
                  state.pixels.data());
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  state.dirty_y0 = kAtlasSize, state.dirty_y1 = 0;
  state.target = std::make_unique<OffscreenTarget>(gl);
  state.gl = &gl;
  return state;
}

}  // namespace

Image Canvas::rasterize() const {
  const GlLease lease;
  GlState& st = gl_state(lease);
  const GlFunctions& gl = *st.gl;

  // Place every glyph; if the atlas fills up, start it afresh with this canvas's glyphs.
  std::vector<std::pair<int, int>> uv(glyphs_.size());
  for (int attempt = 0;; ++attempt) {
    bool ok = true;
    for (size_t i = 0; i < glyphs_.size() && ok; ++i) ok = st.place(glyphs_[i].key, uv[i]);
    if (ok) break;
    if (attempt > 0) throw RenderError("glyph atlas too small for this figure's text");
    st.clear_atlas();
  }

  std::vector<Vertex> all;
  all.reserve(verts_.size() + glyphs_.size() * 6);
  struct Draw {
    int clip[4];
    GLint first;
    GLsizei count;
  };
  std::vector<Draw> draws;
  for (const Item& item : items_) {
    const size_t first = all.size();
    if (!item.text) {
      all.insert(all.end(), verts_.begin() + long(item.begin), verts_.begin() + long(item.end));
    } else {
      for (size_t i = item.begin; i < item.end; ++i) {
        const Glyph& g = glyphs_[i];
        const GlyphImage& img = glyph_image(g.key);
        if (img.width == 0 || img.height == 0) continue;
        auto u8 = [](float v) {
          return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255));
        };
        const std::uint8_t r = u8(g.color.r), gg = u8(g.color.g), b = u8(g.color.b),
                           a = u8(g.color.a);
        const float u0 = float(uv[i].first), v0 = float(uv[i].second);
        const float u1 = u0 + img.width, v1 = v0 + img.height;
        // Corners in text space relative to the pen, then rotated to the screen.
        const float tx0 = float(img.left), ty0 = float(-img.top);
        const float tx1 = tx0 + img.width, ty1 = ty0 + img.height;
        auto put = [&](float tx, float ty, float u, float v) {
          float sx, sy;
          if (g.rotation == 90)
            sx = float(g.x) + ty, sy = float(g.y) - tx;
          else
            sx = float(g.x) + tx, sy = float(g.y) + ty;
          all.push_back({sx, sy, u, v, r, gg, b, a});
        };
        put(tx0, ty0, u0, v0);
        put(tx1, ty0, u1, v0);
        put(tx1, ty1, u1, v1);
        put(tx0, ty0, u0, v0);
        put(tx1, ty1, u1, v1);
        put(tx0, ty1, u0, v1);
      }
    }
    const size_t count = all.size() - first;
    if (count == 0) continue;
    if (!draws.empty() && std::equal(item.clip, item.clip + 4, draws.back().clip) &&
        size_t(draws.back().first + draws.back().count) == first) {
      draws.back().count += GLsizei(count);
    } else {
      draws.push_back(
          {{item.clip[0], item.clip[1], item.clip[2], item.clip[3]}, GLint(first), GLsizei(count)});
    }
  }

  st.target->bind(width_, height_);
  gl.glUseProgram(st.program);
  gl.glUniform2f(st.u_size, float(width_), float(height_));
  gl.glUniform1i(st.u_atlas, 0);
  gl.glActiveTexture(GL_TEXTURE0);
  gl.glBindTexture(GL_TEXTURE_2D, st.atlas);
  if (st.dirty_y1 > st.dirty_y0) {
    gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.glTexSubImage2D(GL_TEXTURE_2D, 0, 0, st.dirty_y0, kAtlasSize, st.dirty_y1 - st.dirty_y0,
                       GL_RED, GL_UNSIGNED_BYTE, &st.pixels[size_t(st.dirty_y0) * kAtlasSize]);
    st.dirty_y0 = kAtlasSize, st.dirty_y1 = 0;
  }
  gl.glBindVertexArray(st.vao);
  gl.glBindBuffer(GL_ARRAY_BUFFER, st.vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(all.size() * sizeof(Vertex)), all.data(),
                  GL_STREAM_DRAW);
  gl.glDisable(GL_SCISSOR_TEST);
  gl.glClearColor(background_.r, background_.g, background_.b, background_.a);
  gl.glClear(GL_COLOR_BUFFER_BIT);
  gl.glEnable(GL_BLEND);
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.glEnable(GL_MULTISAMPLE);
  for (const Draw& d : draws) {
    if (d.clip[2] >= 0) {
      gl.glEnable(GL_SCISSOR_TEST);
      gl.glScissor(d.clip[0], d.clip[1], d.clip[2], d.clip[3]);
    } else {
      gl.glDisable(GL_SCISSOR_TEST);
    }
    gl.glDrawArrays(GL_TRIANGLES, d.first, d.count);
  }
  Image image;
  image.width = width_;
  image.height = height_;
  st.target->read(image.rgba);
  return image;
}

}  // namespace washboard::render
