#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <unordered_map>

#include "render/error.h"
#include "render/gl_context.h"
#include "render/layout_boxes.h"  // clip_segment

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

Canvas::Item& Canvas::current_item(bool text, bool opaque) {
  if (items_.empty() || items_.back().text != text || items_.back().opaque != opaque ||
      !std::equal(clip_, clip_ + 4, items_.back().clip)) {
    Item item{{clip_[0], clip_[1], clip_[2], clip_[3]}, text, opaque, 0, 0};
    item.begin = item.end = text ? glyphs_.size() : verts_.size();
    items_.push_back(item);
  }
  return items_.back();
}

namespace {

std::uint8_t u8(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255));
}

Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
Vec2 operator*(Vec2 a, double k) {
  return {a.x * k, a.y * k};
}
double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
double length(Vec2 a) {
  return std::hypot(a.x, a.y);
}
// Left normal of a unit direction.
Vec2 normal(Vec2 d) {
  return {-d.y, d.x};
}

// The offset that moves both lines with unit normals n0 and n1 by one pixel: their miter.
// Longer than `limit` (a sharp corner) it is shortened to `limit` along the bisector.
Vec2 miter(Vec2 n0, Vec2 n1, double limit) {
  const double k = 1 + dot(n0, n1);
  const Vec2 m = n0 + n1;
  if (k * limit * limit < 2) {
    const double len = length(m);
    return len < 1e-9 ? n0 : m * (limit / len);
  }
  return m * (1 / k);
}

// Beyond this miter length (in line widths, a turn sharper than about 125 degrees) a
// polyline is broken into strips joined by a round wedge, since the miter would spike.
constexpr double kMiterLimit = 2.2;

}  // namespace

Canvas::Paint Canvas::paint(Color c) {
  return {u8(c.r), u8(c.g), u8(c.b), std::clamp(c.a, 0.f, 1.f)};
}

void Canvas::tri(Vec2 a, float ca, Vec2 b, float cb, Vec2 c, float cc, const Paint& k) {
  Item& item = current_item(false, opaque_);
  verts_.push_back({float(a.x), float(a.y), -1.f, -1.f, k.r, k.g, k.b, u8(k.a * ca)});
  verts_.push_back({float(b.x), float(b.y), -1.f, -1.f, k.r, k.g, k.b, u8(k.a * cb)});
  verts_.push_back({float(c.x), float(c.y), -1.f, -1.f, k.r, k.g, k.b, u8(k.a * cc)});
  item.end = verts_.size();
}

void Canvas::quad(Vec2 a, float ca, Vec2 b, float cb, Vec2 c, float cc, Vec2 d, float cd,
                  const Paint& k) {
  tri(a, ca, b, cb, c, cc, k);
  tri(a, ca, c, cc, d, cd, k);
}

void Canvas::ribbon(const std::vector<Section>& s, const Paint& k) {
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const Section &a = s[i], &b = s[i + 1];
    quad(a.p[0], 0, b.p[0], 0, b.p[1], b.cover, a.p[1], a.cover, k);
    quad(a.p[1], a.cover, b.p[1], b.cover, b.p[2], b.cover, a.p[2], a.cover, k);
    quad(a.p[2], a.cover, b.p[2], b.cover, b.p[3], 0, a.p[3], 0, k);
  }
}

void Canvas::fan(Vec2 c, double a0, double sweep, double hi, double ho, float cover,
                 const Paint& k) {
  const int n = std::clamp(int(std::ceil(std::abs(sweep) * std::sqrt(ho) * 2)), 2, 96);
  Vec2 prev{std::cos(a0), std::sin(a0)};
  for (int i = 1; i <= n; ++i) {
    const double a = a0 + sweep * i / n;
    const Vec2 cur{std::cos(a), std::sin(a)};
    if (hi > 0) tri(c, cover, c + prev * hi, cover, c + cur * hi, cover, k);
    quad(c + prev * hi, cover, c + prev * ho, 0, c + cur * ho, 0, c + cur * hi, cover, k);
    prev = cur;
  }
}

void Canvas::fill_rect(const Rect& r, Color c) {
  if (!(r.x1 > r.x0 && r.y1 > r.y0)) return;
  fill_convex({{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}}, c);
}

void Canvas::fill_cell(const Rect& r, Color c) {
  const double x0 = std::round(r.x0), x1 = std::round(r.x1);
  const double y0 = std::round(r.y0), y1 = std::round(r.y1);
  if (!(x1 > x0 && y1 > y0)) return;
  const Paint k = paint(c);
  // An opaque cell is drawn without blending: a heatmap covers most of a panel, and
  // llvmpipe's blending of it was a third of such a figure's time.
  opaque_ = k.a >= 1;
  quad({x0, y0}, 1, {x1, y0}, 1, {x1, y1}, 1, {x0, y1}, 1, k);
  opaque_ = false;
}

void Canvas::fill_convex(const std::vector<Vec2>& poly, Color c) {
  std::vector<Vec2> p;
  for (const Vec2& q : poly)
    if (std::isfinite(q.x) && std::isfinite(q.y) && (p.empty() || length(q - p.back()) > 1e-9))
      p.push_back(q);
  while (p.size() > 1 && length(p.back() - p.front()) <= 1e-9) p.pop_back();
  const size_t n = p.size();
  if (n < 3) return;
  double area = 0, perimeter = 0;
  for (size_t i = 0; i < n; ++i) {
    area += cross(p[i], p[(i + 1) % n]);
    perimeter += length(p[(i + 1) % n] - p[i]);
  }
  area /= 2;
  if (std::abs(area) < 1e-12) return;
  // Outward unit normals of the edges, whichever way the polygon winds.
  const double side = area > 0 ? -1 : 1;
  std::vector<Vec2> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 d = p[(i + 1) % n] - p[i];
    out[i] = normal(d * (1 / length(d))) * side;
  }
  // Half a pixel in, unless the polygon is thinner than a pixel: its inradius bounds how far
  // the core may shrink before it turns inside out.
  const double in = std::min(0.5, 2 * std::abs(area) / perimeter);
  std::vector<Vec2> inner(n), outer(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 v = miter(out[(i + n - 1) % n], out[i], 4);
    inner[i] = p[i] - v * in;
    outer[i] = p[i] + v * 0.5;
  }
  const Paint k = paint(c);
  for (size_t i = 1; i + 1 < n; ++i) tri(inner[0], 1, inner[i], 1, inner[i + 1], 1, k);
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    quad(inner[i], 1, outer[i], 0, outer[j], 0, inner[j], 1, k);
  }
}

void Canvas::fill_band(const std::vector<Vec2>& upper, const std::vector<Vec2>& lower, Color c) {
  const size_t n = std::min(upper.size(), lower.size());
  if (n < 2) return;
  // Per polyline and vertex: the miter pointing away from the other polyline.
  auto offsets = [&](const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    std::vector<Vec2> seg(n - 1), v(n);
    for (size_t i = 0; i + 1 < n; ++i) {
      const Vec2 d = a[i + 1] - a[i];
      const double len = length(d);
      seg[i] = len > 1e-9 ? normal(d * (1 / len)) : Vec2{0, 0};
    }
    for (size_t i = 0; i < n; ++i) {
      const Vec2 n0 = seg[i > 0 ? i - 1 : 0], n1 = seg[i + 1 < n ? i : n - 2];
      Vec2 m = length(n0) == 0 ? n1 : length(n1) == 0 ? n0 : miter(n0, n1, 3);
      if (length(m) == 0) m = {0, 1};
      v[i] = dot(m, a[i] - b[i]) < 0 ? m * -1 : m;
    }
    return v;
  };
  const std::vector<Vec2> vu = offsets(upper, lower), vl = offsets(lower, upper);
  std::vector<Section> s;
  s.reserve(n + 2);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 u = upper[i], l = lower[i];
    const double t = length(u - l);
    Section q{{u + vu[i] * 0.5, u - vu[i] * 0.5, l - vl[i] * 0.5, l + vl[i] * 0.5}, 1};
    // Thinner than a pixel: no core, and the cover of the pixel it crosses.
    if (t < 1) q.p[1] = q.p[2] = (u + l) * 0.5, q.cover = float(t);
    s.push_back(q);
  }
  // The open ends fade over half a pixel beyond the first and last pair.
  auto end = [&](const Section& q, Vec2 towards) {
    const Vec2 d = (q.p[1] + q.p[2]) * 0.5 - towards;
    const double len = length(d);
    Section e = q;
    e.cover = 0;
    if (len > 1e-9)
      for (Vec2& p : e.p) p = p + d * (0.5 / len);
    return e;
  };
  s.insert(s.begin(), end(s.front(), (s[1].p[1] + s[1].p[2]) * 0.5));
  s.push_back(end(s.back(), (s[s.size() - 2].p[1] + s[s.size() - 2].p[2]) * 0.5));
  ribbon(s, paint(c));
}

void Canvas::disc(Vec2 c, double r, Color col) {
  if (!(r > 0)) return;
  // Below a pixel across, a cone whose volume follows the disc's area.
  const double ho = r + 0.5, hi = std::max(0.0, r - 0.5);
  const float cover = r >= 0.5 ? 1.f : float(std::min(1.0, 4 * r * r / (ho * ho)));
  fan(c, 0, 2 * std::numbers::pi, hi, ho, cover, paint(col));
}

namespace {

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

}  // namespace

void Canvas::stroke(const std::vector<Vec2>& points, const Stroke& s, bool closed) {
  if (points.size() < 2 || !(s.width > 0)) return;
  std::vector<Vec2> pts = points;
  if (closed) pts.push_back(points.front());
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
  bool cut = false;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    Vec2 a = pts[i], b = pts[i + 1];
    // Inside, the points are kept exactly: clipping would round them, and a loop is
    // recognised by its first point coming back.
    if (!(bound.contains(a) && bound.contains(b))) {
      cut = true;
      if (!finite(a) || !finite(b) || !clip_segment(a, b, bound)) {
        flush();
        continue;
      }
    }
    if (piece.empty() || std::hypot(piece.back().x - a.x, piece.back().y - a.y) > 1e-9) {
      flush();
      piece.push_back(a);
    }
    piece.push_back(b);
  }
  flush();
  // A whole loop is one closed strip; a cut one still joins where it closes.
  const bool loop = closed && !cut && pieces.size() == 1;
  if (closed && cut && pieces.size() >= 2 && s.dash == Dash::kSolid) {
    const Vec2 p0 = points.front(), e = pieces.back().back(), b = pieces.front().front();
    if (e.x == p0.x && e.y == p0.y && b.x == p0.x && b.y == p0.y) {
      pieces.back().insert(pieces.back().end(), pieces.front().begin() + 1, pieces.front().end());
      pieces.erase(pieces.begin());
    }
  }

  const double w = s.width;
  for (const auto& pc : pieces) {
    if (s.dash == Dash::kSolid) {
      stroke_piece(pc, s, loop);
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
          stroke_piece(dash, solid, false);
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
      stroke_piece(dash, solid, false);
    }
  }
}

void Canvas::stroke_piece(const std::vector<Vec2>& pts, const Stroke& s, bool closed) {
  std::vector<Vec2> p;
  for (const Vec2& q : pts)
    if (p.empty() || length(q - p.back()) > 1e-6) p.push_back(q);
  if (closed)
    while (p.size() > 1 && length(p.back() - p.front()) <= 1e-6) p.pop_back();
  if (closed && p.size() < 3) {
    closed = false;
    if (p.size() == 2) p.push_back(p.front());
  }
  if (p.size() < 2) return;
  // Across the line, alpha is the box-filtered coverage of a line of width w: full over
  // |w - 1| / 2 around the centre (only min(w, 1) for a thin line), falling to 0 at
  // (w + 1) / 2.
  const double w = s.width, hi = std::abs(w - 1) / 2, ho = (w + 1) / 2;
  const float cover = float(std::min(w, 1.0));
  const Paint k = paint(s.color);
  const size_t n = p.size(), segs = closed ? n : n - 1;
  std::vector<Vec2> dir(segs), nrm(segs);
  for (size_t i = 0; i < segs; ++i) {
    const Vec2 d = p[(i + 1) % n] - p[i];
    dir[i] = d * (1 / length(d));
    nrm[i] = normal(dir[i]);
  }
  auto sharp = [&](size_t in, size_t out) {
    return (1 + dot(nrm[in], nrm[out])) * kMiterLimit * kMiterLimit < 2;
  };
  auto section = [&](Vec2 c, Vec2 v, float cv) {
    return Section{{c + v * ho, c + v * hi, c - v * hi, c - v * ho}, cv};
  };
  auto angle = [](Vec2 v) { return std::atan2(v.y, v.x); };
  // Round wedge on the outer side of a sharp turn.
  auto wedge = [&](Vec2 c, size_t in, size_t out) {
    const Vec2 bis = dir[in] - dir[out];
    const Vec2 u0 = dot(nrm[in], bis) < 0 ? nrm[in] * -1 : nrm[in];
    const Vec2 u1 = dot(nrm[out], bis) < 0 ? nrm[out] * -1 : nrm[out];
    double sweep = std::atan2(cross(u0, u1), dot(u0, u1));
    // Turning straight back, the wedge is the cap around the tip.
    if (dot(u0, u1) < -0.999) sweep = cross(u0, dir[in]) > 0 ? std::numbers::pi : -std::numbers::pi;
    fan(c, angle(u0), sweep, hi, ho, cover, k);
  };

  // The vertices in drawing order: a loop starts at a sharp corner if it has one, so that
  // its strips end there.
  std::vector<size_t> order;
  size_t start = 0;
  bool wraps = false;
  if (closed) {
    start = n;
    for (size_t i = 0; i < n && start == n; ++i)
      if (sharp((i + n - 1) % n, i)) start = i;
    wraps = start == n;
    if (wraps) start = 0;
    for (size_t j = 0; j <= n; ++j) order.push_back((start + j) % n);
  } else {
    for (size_t i = 0; i < n; ++i) order.push_back(i);
  }

  std::vector<Section> run;
  const size_t m = order.size();
  for (size_t j = 0; j < m; ++j) {
    const size_t i = order[j];
    const Vec2 c = p[i];
    // Segment indices: seg j-1 of the order runs from order[j-1] to order[j].
    const bool has_in = j > 0, has_out = j + 1 < m;
    const size_t in = has_in ? order[j - 1] : 0, out = i;
    if (closed && wraps) {
      const size_t a = (i + n - 1) % n;
      run.push_back(section(c, miter(nrm[a], nrm[i], kMiterLimit), cover));
      continue;
    }
    if (has_in && has_out) {
      if (!sharp(in, out)) {
        run.push_back(section(c, miter(nrm[in], nrm[out], kMiterLimit), cover));
        continue;
      }
      run.push_back(section(c, nrm[in], cover));
      ribbon(run, k);
      run.clear();
      wedge(c, in, out);
      run.push_back(section(c, nrm[out], cover));
      continue;
    }
    if (closed) {
      // A loop's ends meet at its first sharp corner.
      if (has_out) {
        run.push_back(section(c, nrm[out], cover));
      } else {
        run.push_back(section(c, nrm[in], cover));
        wedge(c, in, i);
      }
      continue;
    }
    const Vec2 d = has_out ? dir[out] : dir[in] * -1;  // into the line
    const Vec2 v = has_out ? nrm[out] : nrm[in];
    const double len = length(p[has_out ? order[j + 1] : in] - c);
    if (s.round_caps) {
      if (has_out) {
        fan(c, angle(v), std::numbers::pi, hi, ho, cover, k);
        run.push_back(section(c, v, cover));
      } else {
        run.push_back(section(c, v, cover));
        fan(c, angle(v * -1), std::numbers::pi, hi, ho, cover, k);
      }
      continue;
    }
    // A butt end fades over the pixel centred on it.
    const Section outside = section(c - d * 0.5, v, 0);
    const Section inside = section(c + d * std::min(0.5, len / 2), v, cover);
    if (has_out) {
      run.push_back(outside);
      run.push_back(inside);
    } else {
      run.push_back(inside);
      run.push_back(outside);
    }
  }
  ribbon(run, k);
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
  // The edge is drawn inside the outline so open and filled markers have the same size.
  std::vector<Vec2> inner = poly;
  for (Vec2& q : inner) {
    const double dx = q.x - c.x, dy = q.y - c.y, d = std::hypot(dx, dy);
    if (d > 0) q = {c.x + dx * (d - edge_width / 2) / d, c.y + dy * (d - edge_width / 2) / d};
  }
  // Under an edge the fill stops at the edge's centre line: its fringe on the outline
  // would add to the edge's and thicken it.
  if (filled) fill_convex(edge_width > 0 ? inner : poly, col);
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
  Item& item = current_item(true, false);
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
  return rasterize(lease);
}

void prepare_drawing(std::size_t contexts) {
  // Opaque and blended triangles, a scissor and a glyph: each state a figure draws with.
  Canvas canvas(16, 16);
  canvas.fill_cell({0, 0, 8, 8}, colors::black);
  canvas.set_clip({1, 1, 15, 15});
  canvas.line({0, 0}, {16, 16}, {});
  canvas.text({2, 12}, "0", {});
  // Leased all at once, so that each is a context of its own.
  std::vector<std::unique_ptr<GlLease>> leases;
  for (std::size_t i = 0; i < contexts; ++i) {
    leases.push_back(std::make_unique<GlLease>());
    (void)canvas.rasterize(*leases.back());
  }
}

Image Canvas::rasterize(const GlLease& lease) const {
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
    bool opaque;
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
        draws.back().opaque == item.opaque &&
        size_t(draws.back().first + draws.back().count) == first) {
      draws.back().count += GLsizei(count);
    } else {
      draws.push_back({{item.clip[0], item.clip[1], item.clip[2], item.clip[3]},
                       item.opaque,
                       GLint(first),
                       GLsizei(count)});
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
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (const Draw& d : draws) {
    if (d.opaque)
      gl.glDisable(GL_BLEND);
    else
      gl.glEnable(GL_BLEND);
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
