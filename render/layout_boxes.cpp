#include "render/layout_boxes.h"

#include <algorithm>
#include <cmath>

namespace washboard::render {

bool clip_segment(Vec2& a, Vec2& b, const Rect& r) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t0 = 0, t1 = 1;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;  // parallel to this edge and outside it
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Vec2 from = a;
  a = {from.x + t0 * dx, from.y + t0 * dy};
  b = {from.x + t1 * dx, from.y + t1 * dy};
  return true;
}

bool MarkBox::overlaps(const Rect& r) const {
  const Rect in{std::max(r.x0, clip.x0), std::max(r.y0, clip.y0), std::min(r.x1, clip.x1),
                std::min(r.y1, clip.y1)};
  if (!(in.x0 < in.x1 && in.y0 < in.y1)) return false;
  Vec2 p = a, q = b;
  return clip_segment(p, q, in.inset(-half_width));
}

}  // namespace washboard::render
