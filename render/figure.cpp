#include "render/figure.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "render/error.h"

namespace washboard::render {

// ---------------------------------------------------------------------------------------
// Panel: recording.

void Panel::line(std::vector<double> x, std::vector<double> y, Style s, std::string label) {
  series_.push_back({Kind::kLine, std::move(x), std::move(y), {}, {}, s, {}, std::move(label)});
}
void Panel::scatter(std::vector<double> x, std::vector<double> y, Style s, std::string label) {
  if (s.marker == Marker::kNone) s.marker = Marker::kCircle;
  series_.push_back({Kind::kScatter, std::move(x), std::move(y), {}, {}, s, {}, std::move(label)});
}
void Panel::error_bars(std::vector<double> x, std::vector<double> y, std::vector<double> minus,
                       std::vector<double> plus, Style s, std::string label) {
  series_.push_back({Kind::kErrorBars,
                     std::move(x),
                     std::move(y),
                     std::move(minus),
                     std::move(plus),
                     s,
                     {},
                     std::move(label)});
}
void Panel::band(std::vector<double> x, std::vector<double> lo, std::vector<double> hi, Color fill,
                 std::string label) {
  Style s;
  s.line = LineStyle::kNone;
  series_.push_back(
      {Kind::kBand, std::move(x), {}, std::move(lo), std::move(hi), s, fill, std::move(label)});
}
void Panel::hline(double y, Style s, std::string label) {
  series_.push_back({Kind::kHLine, {}, {y}, {}, {}, s, {}, std::move(label)});
}
void Panel::vline(double x, Style s, std::string label) {
  series_.push_back({Kind::kVLine, {x}, {}, {}, {}, s, {}, std::move(label)});
}
void Panel::cells(std::vector<double> x_edges, std::vector<double> y_edges,
                  std::vector<Color> colors) {
  Series s{Kind::kCells, std::move(x_edges), std::move(y_edges), {}, {}, {}, {}, {}};
  s.colors = std::move(colors);
  series_.push_back(std::move(s));
}
void Panel::text(double x, double y, std::string markup, HAlign h, VAlign v, Color c,
                 Vec2 offset_pt) {
  Series s{Kind::kText, {x}, {y}, {}, {}, {}, c, std::move(markup)};
  s.h = h;
  s.v = v;
  s.offset_pt = offset_pt;
  series_.push_back(std::move(s));
}
void Panel::text_at_best(std::vector<TextPlace> places, std::string markup, Color c) {
  if (places.empty()) return;
  Series s{Kind::kText, {places[0].x}, {places[0].y}, {}, {}, {}, c, std::move(markup)};
  s.h = places[0].h;
  s.v = places[0].v;
  s.offset_pt = places[0].offset_pt;
  s.places = std::move(places);
  series_.push_back(std::move(s));
}
void Panel::legend_entry(std::string label, Style s) {
  series_.push_back({Kind::kLegendOnly, {}, {}, {}, {}, s, {}, std::move(label)});
}
void Panel::legend_patch(std::string label, Color fill) {
  series_.push_back({Kind::kPatch, {}, {}, {}, {}, {}, fill, std::move(label)});
}
void Panel::colorbar(Colormap map, double min, double max, std::string label) {
  bar_ = {true, map, min, max, std::move(label)};
}

namespace {

double transform(double v, AxisScale s) {
  return s == AxisScale::kLog10 ? std::log10(v) : v;
}
double untransform(double t, AxisScale s) {
  return s == AxisScale::kLog10 ? std::pow(10.0, t) : t;
}

}  // namespace

double Panel::x_to_px(double x) const {
  const double t0 = transform(xr_[0], x_.scale), t1 = transform(xr_[1], x_.scale);
  return area_.x0 + (transform(x, x_.scale) - t0) / (t1 - t0) * area_.width();
}
double Panel::y_to_px(double y) const {
  const double t0 = transform(yr_[0], y_.scale), t1 = transform(yr_[1], y_.scale);
  return area_.y1 - (transform(y, y_.scale) - t0) / (t1 - t0) * area_.height();
}

// ---------------------------------------------------------------------------------------
// Figure.

Figure::Figure(int width, int height, int rows, int cols, double scale)
    : width_(width), height_(height), rows_(rows), cols_(cols) {
  if (width <= 0 || height <= 0)
    throw RenderError("figure size must be positive, got " + std::to_string(width) + "x" +
                      std::to_string(height));
  if (width > Canvas::kMaxSide || height > Canvas::kMaxSide ||
      long(width) * height > Canvas::kMaxPixels)
    throw RenderError("figure size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is too large");
  if (rows <= 0 || cols <= 0 || rows > 16 || cols > 16)
    throw RenderError("panel grid must be 1..16 x 1..16, got " + std::to_string(rows) + "x" +
                      std::to_string(cols));
  // Matplotlib's look: a 6.4 x 4.8 inch figure at 100 dpi has 10 pt text; panels in a grid
  // get somewhat smaller text, as a journal would set them.
  scale_ = scale > 0 ? scale
                     : std::min(width / 640.0, height / 480.0) * (100.0 / 72.0) /
                           (1.0 + 0.25 * (std::max(rows, cols) - 1));
  panels_.resize(size_t(rows) * cols);
}

Panel& Figure::panel(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_)
    throw RenderError("no panel (" + std::to_string(row) + ", " + std::to_string(col) + ")");
  return panels_[size_t(row) * cols_ + col];
}

void Figure::validate(Panel& p) {
  const bool xlog = p.x_.scale == AxisScale::kLog10, ylog = p.y_.scale == AxisScale::kLog10;
  for (Panel::Series& s : p.series_) {
    using K = Panel::Kind;
    if (s.kind == K::kCells || s.kind == K::kLegendOnly || s.kind == K::kPatch) continue;
    size_t n = 0;
    if (s.kind == K::kHLine)
      n = s.y.size();
    else if (s.kind == K::kVLine)
      n = s.x.size();
    else if (s.kind == K::kBand)
      n = std::min({s.x.size(), s.a.size(), s.b.size()});
    else if (s.kind == K::kErrorBars)
      n = std::min({s.x.size(), s.y.size(), s.a.size(), s.b.size()});
    else
      n = std::min(s.x.size(), s.y.size());
    s.ok.assign(n, true);
    long bad = 0, nonpos = 0;
    for (size_t i = 0; i < n; ++i) {
      std::array<double, 3> xs{}, ys{};
      int nx = 0, ny = 0;
      if (s.kind != K::kHLine) xs[nx++] = s.x[i];
      if (s.kind == K::kBand)
        ys[ny++] = s.a[i], ys[ny++] = s.b[i];
      else if (s.kind != K::kVLine)
        ys[ny++] = s.y[i];
      if (s.kind == K::kErrorBars) {
        // Error sizes must be finite; a missing error is 0, not a reason to drop the point.
        if (!std::isfinite(s.a[i]) || s.a[i] < 0) s.a[i] = 0;
        if (!std::isfinite(s.b[i]) || s.b[i] < 0) s.b[i] = 0;
      }
      bool finite = true, positive = true;
      for (int k = 0; k < nx; ++k) finite &= std::isfinite(xs[k]), positive &= !xlog || xs[k] > 0;
      for (int k = 0; k < ny; ++k) finite &= std::isfinite(ys[k]), positive &= !ylog || ys[k] > 0;
      if (!finite)
        ++bad, s.ok[i] = false;
      else if (!positive)
        ++nonpos, s.ok[i] = false;
    }
    if (bad) {
      stats_.nonfinite_skipped += bad;
      stats_.warnings.push_back(std::to_string(bad) + " non-finite point(s) skipped in '" +
                                (s.label.empty() ? "unlabelled series" : s.label) + "'");
    }
    if (nonpos) {
      stats_.nonpositive_dropped += nonpos;
      stats_.warnings.push_back(std::to_string(nonpos) +
                                " non-positive point(s) dropped on a log axis in '" +
                                (s.label.empty() ? "unlabelled series" : s.label) + "'");
    }
  }
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Final axis range in data units, from the data range and the axis's fixed limits.
void finish_range(const Axis& a, Range r, bool pad, double out[2]) {
  const bool log = a.scale == AxisScale::kLog10;
  if (log) {
    if (!(r.lo > 0)) r = Range{};
  }
  if (std::isfinite(a.min) && (!log || a.min > 0)) r.lo = a.min, pad = pad && !std::isfinite(a.max);
  if (std::isfinite(a.max) && (!log || a.max > 0)) r.hi = a.max;
  if (r.empty() || !std::isfinite(r.lo) || !std::isfinite(r.hi)) {
    r.lo = log ? 1 : 0;
    r.hi = log ? 10 : 1;
    pad = false;
  }
  double t0 = transform(r.lo, a.scale), t1 = transform(r.hi, a.scale);
  if (t1 < t0) std::swap(t0, t1);
  if (t1 - t0 <= 1e-12 * std::max(1.0, std::abs(t0))) {
    const double d = log ? 0.5 : std::max(std::abs(t0) * 0.1, 0.5);
    t0 -= d, t1 += d;
  } else if (pad) {
    const double m = 0.04 * (t1 - t0);
    if (!std::isfinite(a.min)) t0 -= m;
    if (!std::isfinite(a.max)) t1 += m;
  }
  out[0] = untransform(t0, a.scale);
  out[1] = untransform(t1, a.scale);
}

}  // namespace

Rect Figure::legend_size(const Panel& p) const {
  const double fs = px(style_.legend_pt);
  double w = 0;
  int rows = 0;
  for (const auto& s : p.series_) {
    if (s.label.empty() || s.kind == Panel::Kind::kText || s.kind == Panel::Kind::kCells) continue;
    w = std::max(w, double(layout_text(s.label, style_.font, fs).width));
    ++rows;
  }
  if (rows == 0) return {};
  const double sample = 2.4 * fs, pad = 0.5 * fs;
  return {0, 0, pad + sample + 0.6 * fs + w + pad, pad * 2 + rows * 1.4 * fs};
}

void Figure::layout() {
  for (Panel& p : panels_) p.legend_outside_ = p.legend_ == LegendPlace::kOutside;
  // A legend moved outside narrows its column, which moves the data of the panels in it:
  // place them again (a legend once outside stays there, so this ends).
  for (size_t pass = 0; pass <= panels_.size(); ++pass) {
    place_areas();
    place_texts();
    if (!place_legends()) break;
  }
}

void Figure::place_areas() {
  stats_ = {};
  const double tick_fs = px(style_.tick_pt), label_fs = px(style_.label_pt);
  const double pad = px(4), tick_pad = px(3.5);
  const double title_h = title_.empty() ? 0 : label_fs * 1.1 * 1.5;
  const double cell_w = double(width_) / cols_, cell_h = (height_ - title_h) / rows_;

  struct Margins {
    double l, r, t, b;
  };
  std::vector<Margins> m(panels_.size());
  // A legend outside stands right of its axes. When the cell to the right is a grid's spare
  // one (hidden) with room for it, it takes that space and its column keeps its width, so
  // that the panels above and below keep theirs.
  const auto spare_right = [&](size_t i, double w) {
    const size_t c = i % size_t(cols_);
    return c + 1 < size_t(cols_) && panels_[i + 1].hidden_ && w + px(12) <= cell_w;
  };
  for (size_t i = 0; i < panels_.size(); ++i) {
    Panel& p = panels_[i];
    validate(p);
    Range xr, yr;
    bool has_cells = false;
    for (const auto& s : p.series_) {
      using K = Panel::Kind;
      if (s.kind == K::kCells) {
        has_cells = true;
        for (double v : s.x)
          if (p.x_.scale == AxisScale::kLinear || v > 0) xr.add(v);
        for (double v : s.y)
          if (p.y_.scale == AxisScale::kLinear || v > 0) yr.add(v);
        continue;
      }
      for (size_t k = 0; k < s.ok.size(); ++k) {
        if (!s.ok[k]) continue;
        if (s.kind == K::kText) continue;
        if (s.kind != K::kHLine) xr.add(s.x[k]);
        if (s.kind == K::kBand)
          yr.add(s.a[k]), yr.add(s.b[k]);
        else if (s.kind == K::kErrorBars) {
          yr.add(s.y[k] + s.b[k]);
          const double lo = s.y[k] - s.a[k];
          if (p.y_.scale == AxisScale::kLinear || lo > 0) yr.add(lo);
          yr.add(s.y[k]);
        } else if (s.kind != K::kVLine)
          yr.add(s.y[k]);
      }
    }
    finish_range(p.x_, xr, !has_cells, p.xr_);
    finish_range(p.y_, yr, !has_cells, p.yr_);
    const int xt = std::clamp(int(cell_w / (tick_fs * 5.5)), 4, 7);
    const int yt = std::clamp(int(cell_h / (tick_fs * 3.5)), 4, 7);
    p.xticks_ = compute_ticks(p.xr_[0], p.xr_[1], p.x_.scale, xt);
    p.yticks_ = compute_ticks(p.yr_[0], p.yr_[1], p.y_.scale, yt);

    double ytick_w = 0, xtick_h = 0, last_x_w = 0;
    for (const Tick& t : p.yticks_)
      if (t.major && p.y_.tick_labels)
        ytick_w = std::max(ytick_w, double(layout_text(t.label, style_.font, tick_fs).width));
    for (const Tick& t : p.xticks_)
      if (t.major && p.x_.tick_labels) {
        const TextLayout l = layout_text(t.label, style_.font, tick_fs);
        xtick_h = std::max(xtick_h, double(l.height()));
        last_x_w = l.width;
      }
    Margins& mm = m[i];
    mm.l = pad + (p.y_.label.empty() ? 0 : label_fs * 1.25 + pad) + ytick_w + tick_pad;
    mm.b = pad + (p.x_.label.empty() ? 0 : label_fs * 1.3 + pad) + xtick_h + tick_pad;
    mm.t = pad + ((p.title_.empty() && p.tag_.empty()) ? tick_fs * 0.5 : label_fs * 1.5);
    mm.r = pad + last_x_w / 2;
    if (p.bar_.on) {
      p.bar_ticks_ = compute_ticks(p.bar_.min, p.bar_.max, AxisScale::kLinear, 5);
      double w = 0;
      for (const Tick& t : p.bar_ticks_)
        if (t.major) w = std::max(w, double(layout_text(t.label, style_.font, tick_fs).width));
      mm.r =
          pad + px(10) + px(10) + tick_pad + w + (p.bar_.label.empty() ? 0 : pad + label_fs * 1.25);
    }
    if (p.legend_outside_ && (p.bar_.on || !spare_right(i, legend_size(p).width() + px(8))))
      mm.r += legend_size(p).width() + px(8);
  }
  // Frames line up along rows and columns.
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      Margins use = m[size_t(r) * cols_ + c];
      for (int k = 0; k < rows_; ++k) {
        use.l = std::max(use.l, m[size_t(k) * cols_ + c].l);
        use.r = std::max(use.r, m[size_t(k) * cols_ + c].r);
      }
      for (int k = 0; k < cols_; ++k) {
        use.t = std::max(use.t, m[size_t(r) * cols_ + k].t);
        use.b = std::max(use.b, m[size_t(r) * cols_ + k].b);
      }
      Panel& p = panels_[size_t(r) * cols_ + c];
      const double x0 = c * cell_w, y0 = title_h + r * cell_h;
      // Frame edges on pixel centres keep thin frames crisp.
      p.area_ = {std::round(x0 + use.l) + 0.5, std::round(y0 + use.t) + 0.5,
                 std::round(x0 + cell_w - use.r) + 0.5, std::round(y0 + cell_h - use.b) + 0.5};
      if (p.area_.width() < 4 || p.area_.height() < 4)
        throw RenderError("figure " + std::to_string(width_) + "x" + std::to_string(height_) +
                          " is too small for its panels and labels");
    }
}

void Figure::draw(Canvas& canvas) {
  layout();
  boxes_ = {};
  if (!title_.empty())
    text(canvas, {width_ / 2.0, px(4)}, title_,
         {style_.font, px(style_.label_pt * 1.1), colors::black, HAlign::kCenter, VAlign::kTop});
  for (Panel& p : panels_)
    if (!p.hidden_) draw_panel(canvas, p);
}

Image Figure::render() {
  Canvas canvas(width_, height_);
  draw(canvas);
  return canvas.rasterize();
}

namespace {

Dash dash_of(LineStyle l) {
  switch (l) {
    case LineStyle::kDashed:
      return Dash::kDashed;
    case LineStyle::kDotted:
      return Dash::kDotted;
    case LineStyle::kDashDot:
      return Dash::kDashDot;
    default:
      return Dash::kSolid;
  }
}

MarkerShape shape_of(Marker m) {
  switch (m) {
    case Marker::kSquare:
      return MarkerShape::kSquare;
    case Marker::kTriangle:
      return MarkerShape::kTriangle;
    case Marker::kDiamond:
      return MarkerShape::kDiamond;
    case Marker::kPlus:
      return MarkerShape::kPlus;
    case Marker::kCross:
      return MarkerShape::kCross;
    default:
      return MarkerShape::kCircle;
  }
}

}  // namespace

void Figure::draw_panel(Canvas& c, Panel& p) {
  using K = Panel::Kind;
  const Rect a = p.area_;
  const double tick_fs = px(style_.tick_pt), label_fs = px(style_.label_pt);
  const double pad = px(4), tick_pad = px(3.5);
  auto X = [&](double v) { return p.x_to_px(v); };
  auto Y = [&](double v) { return p.y_to_px(v); };
  auto draw_marker = [&](Vec2 q, const Style& s) {
    if (s.marker == Marker::kNone) return;
    c.marker(q, shape_of(s.marker), px(s.marker_size), s.color, s.filled,
             px(std::max(0.8, s.line_width * 0.7)));
  };
  auto stroke_of = [&](const Style& s) {
    return Stroke{s.color, px(s.line_width), dash_of(s.line), false};
  };

  c.set_clip(a.inset(-0.5));
  // Fills first, then lines, then markers, so points stay visible on top.
  for (const auto& s : p.series_) {
    if (s.kind == K::kCells) {
      const size_t nx = s.x.size() > 0 ? s.x.size() - 1 : 0,
                   ny = s.y.size() > 0 ? s.y.size() - 1 : 0;
      for (size_t iy = 0; iy < ny; ++iy)
        for (size_t ix = 0; ix < nx; ++ix) {
          const size_t k = iy * nx + ix;
          if (k >= s.colors.size()) break;
          const double x0 = X(s.x[ix]), x1 = X(s.x[ix + 1]), y0 = Y(s.y[iy + 1]), y1 = Y(s.y[iy]);
          if (!std::isfinite(x0 + x1 + y0 + y1)) continue;
          c.fill_cell({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)},
                      s.colors[k]);
        }
    } else if (s.kind == K::kBand) {
      // One strip per run of valid points: concave bands need no triangulation, and the
      // intervals share their fringes (separate quads would show a seam at each point).
      std::vector<Vec2> upper, lower;
      for (size_t k = 0; k <= s.ok.size(); ++k) {
        if (k < s.ok.size() && s.ok[k]) {
          upper.push_back({X(s.x[k]), Y(s.a[k])});
          lower.push_back({X(s.x[k]), Y(s.b[k])});
          continue;
        }
        c.fill_band(upper, lower, s.fill);
        upper.clear(), lower.clear();
      }
    }
  }
  for (const auto& s : p.series_) {
    if (s.kind == K::kLine && s.style.line != LineStyle::kNone) {
      std::vector<Vec2> pts;
      pts.reserve(s.ok.size());
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (size_t k = 0; k < s.ok.size(); ++k)
        pts.push_back(s.ok[k] ? Vec2{X(s.x[k]), Y(s.y[k])} : Vec2{nan, nan});
      c.stroke(pts, stroke_of(s.style));
    } else if (s.kind == K::kHLine && !s.ok.empty() && s.ok[0]) {
      c.line({a.x0, Y(s.y[0])}, {a.x1, Y(s.y[0])}, stroke_of(s.style));
    } else if (s.kind == K::kVLine && !s.ok.empty() && s.ok[0]) {
      c.line({X(s.x[0]), a.y0}, {X(s.x[0]), a.y1}, stroke_of(s.style));
    } else if (s.kind == K::kErrorBars) {
      Stroke st = stroke_of(s.style);
      st.dash = Dash::kSolid;
      st.width = px(std::max(0.8, s.style.line_width * 0.7));
      const double cap = px(s.style.marker_size) * 0.55;
      for (size_t k = 0; k < s.ok.size(); ++k) {
        if (!s.ok[k]) continue;
        const double x = X(s.x[k]);
        double lo = s.y[k] - s.a[k], hi = s.y[k] + s.b[k];
        const double ylo = (p.y_.scale == AxisScale::kLog10 && lo <= 0) ? a.y1 + px(20) : Y(lo);
        const double yhi = Y(hi);
        if (std::abs(ylo - yhi) < 0.5) continue;
        c.line({x, ylo}, {x, yhi}, st);
        c.line({x - cap, yhi}, {x + cap, yhi}, st);
        if (p.y_.scale == AxisScale::kLinear || lo > 0) c.line({x - cap, ylo}, {x + cap, ylo}, st);
      }
    }
  }
  for (const auto& s : p.series_) {
    if (s.kind != K::kLine && s.kind != K::kScatter && s.kind != K::kErrorBars) continue;
    for (size_t k = 0; k < s.ok.size(); ++k)
      if (s.ok[k]) draw_marker({X(s.x[k]), Y(s.y[k])}, s.style);
  }
  for (const auto& s : p.series_) {
    if (s.kind != K::kText || s.ok.empty() || !s.ok[0]) continue;
    const Vec2 at{X(s.x[0]) + px(s.offset_pt.x), Y(s.y[0]) + px(s.offset_pt.y)};
    const TextStyle st{style_.font, px(style_.legend_pt), s.fill, s.h, s.v};
    // A placed label stays readable over dark cells: on a pale box of its own.
    if (!s.places.empty())
      c.fill_rect(
          Canvas::text_box(at, layout_text(s.label, st.family, st.pixel_size), st).inset(-px(1)),
          Color{1, 1, 1, 0.8f});
    text(c, at, s.label, st);
  }
  c.reset_clip();
  for (const MarkBox& m : panel_marks(p)) boxes_.marks.push_back(m);

  // Frame and inward ticks on all four sides.
  const Stroke frame{colors::black, px(style_.frame_pt), Dash::kSolid, false};
  const Stroke tick_major{colors::black, px(style_.frame_pt * 0.9), Dash::kSolid, false};
  const Stroke tick_minor{colors::black, px(style_.frame_pt * 0.7), Dash::kSolid, false};
  const double major_len = px(4.5), minor_len = px(2.5);
  TextStyle tick_text{style_.font, tick_fs, colors::black, HAlign::kCenter, VAlign::kTop};
  for (const Tick& t : p.xticks_) {
    const double x = std::round(X(t.value) - 0.5) + 0.5;
    if (x < a.x0 - 1 || x > a.x1 + 1) continue;
    const double len = t.major ? major_len : minor_len;
    const Stroke& st = t.major ? tick_major : tick_minor;
    c.line({x, a.y1}, {x, a.y1 - len}, st);
    c.line({x, a.y0}, {x, a.y0 + len}, st);
    if (t.major && p.x_.tick_labels) text(c, {x, a.y1 + tick_pad}, t.label, tick_text);
  }
  tick_text.h = HAlign::kRight;
  tick_text.v = VAlign::kCenter;
  double ylabel_left = a.x0;
  for (const Tick& t : p.yticks_) {
    const double y = std::round(Y(t.value) - 0.5) + 0.5;
    if (y < a.y0 - 1 || y > a.y1 + 1) continue;
    const double len = t.major ? major_len : minor_len;
    const Stroke& st = t.major ? tick_major : tick_minor;
    c.line({a.x0, y}, {a.x0 + len, y}, st);
    c.line({a.x1, y}, {a.x1 - len, y}, st);
    if (t.major && p.y_.tick_labels) {
      const Rect box = text(c, {a.x0 - tick_pad, y}, t.label, tick_text);
      ylabel_left = std::min(ylabel_left, box.x0);
    }
  }
  c.stroke({{a.x0, a.y0}, {a.x1, a.y0}, {a.x1, a.y1}, {a.x0, a.y1}}, frame, true);

  if (!p.x_.label.empty()) {
    double below = a.y1 + tick_pad;
    for (const Tick& t : p.xticks_)
      if (t.major && p.x_.tick_labels)
        below =
            std::max(below, a.y1 + tick_pad + layout_text(t.label, style_.font, tick_fs).height());
    text(c, {(a.x0 + a.x1) / 2, below + pad}, p.x_.label,
         {style_.font, label_fs, colors::black, HAlign::kCenter, VAlign::kTop});
  }
  if (!p.y_.label.empty())
    text(c, {ylabel_left - pad, (a.y0 + a.y1) / 2}, p.y_.label,
         {style_.font, label_fs, colors::black, HAlign::kCenter, VAlign::kBottom, 90});
  if (!p.tag_.empty())
    text(c, {a.x0, a.y0 - pad}, p.tag_,
         {style_.font, label_fs, colors::black, HAlign::kLeft, VAlign::kBottom});
  if (!p.title_.empty())
    text(c, {(a.x0 + a.x1) / 2, a.y0 - pad}, p.title_,
         {style_.font, label_fs, colors::black, HAlign::kCenter, VAlign::kBottom});
  draw_legend(c, p);
  if (p.bar_.on) draw_colorbar(c, p);
}

Rect Figure::text(Canvas& c, Vec2 pos, const std::string& markup, const TextStyle& style) {
  const Rect box = c.text(pos, markup, style);
  boxes_.labels.push_back(box);
  return box;
}

// Every line, marker, error bar and reference line as drawn (clipped to the plot area);
// fills and cells are backgrounds, not marks.
std::vector<MarkBox> Figure::panel_marks(const Panel& p) const {
  using K = Panel::Kind;
  std::vector<MarkBox> out;
  const Rect a = p.area_;
  auto segment = [&](Vec2 u, Vec2 v, double half) {
    if (clip_segment(u, v, a)) out.push_back({u, v, half, a});
  };
  auto at = [&](const Panel::Series& s, size_t k) -> Vec2 {
    return {p.x_to_px(s.x[k]), p.y_to_px(s.y[k])};
  };
  for (const auto& s : p.series_) {
    const double line_half = 0.5 * px(s.style.line_width) + 0.5;
    const double bar_half = 0.5 * px(std::max(0.8, s.style.line_width * 0.7)) + 0.5;
    if (s.kind == K::kLine && s.style.line != LineStyle::kNone) {
      for (size_t k = 1; k < s.ok.size(); ++k)
        if (s.ok[k - 1] && s.ok[k]) segment(at(s, k - 1), at(s, k), line_half);
    } else if (s.kind == K::kHLine && !s.ok.empty() && s.ok[0]) {
      segment({a.x0, p.y_to_px(s.y[0])}, {a.x1, p.y_to_px(s.y[0])}, line_half);
    } else if (s.kind == K::kVLine && !s.ok.empty() && s.ok[0]) {
      segment({p.x_to_px(s.x[0]), a.y0}, {p.x_to_px(s.x[0]), a.y1}, line_half);
    } else if (s.kind == K::kErrorBars) {
      const double cap = px(s.style.marker_size) * 0.55;
      for (size_t k = 0; k < s.ok.size(); ++k) {
        if (!s.ok[k]) continue;
        const double x = p.x_to_px(s.x[k]), lo = s.y[k] - s.a[k];
        const double ylo = (p.y_.scale == AxisScale::kLog10 && lo <= 0) ? a.y1 : p.y_to_px(lo);
        const double yhi = p.y_to_px(s.y[k] + s.b[k]);
        segment({x, ylo}, {x, yhi}, bar_half);
        segment({x - cap, yhi}, {x + cap, yhi}, bar_half);
        segment({x - cap, ylo}, {x + cap, ylo}, bar_half);
      }
    }
    if ((s.kind == K::kLine || s.kind == K::kScatter || s.kind == K::kErrorBars) &&
        s.style.marker != Marker::kNone) {
      // Diamonds and triangles reach 1.3 radii out (Canvas::marker), plus the edge line.
      const double half =
          0.65 * px(s.style.marker_size) + 0.5 * px(std::max(0.8, s.style.line_width * 0.7)) + 0.5;
      for (size_t k = 0; k < s.ok.size(); ++k) {
        if (!s.ok[k]) continue;
        const Vec2 q = at(s, k);
        if (a.inset(-half).contains(q)) out.push_back({q, q, half, a});
      }
    }
  }
  return out;
}

// The boxes of the text the panel places at data points, as draw_panel sets it.
std::vector<Rect> Figure::panel_text_boxes(const Panel& p) const {
  std::vector<Rect> out;
  for (const auto& s : p.series_) {
    if (s.kind != Panel::Kind::kText || s.ok.empty() || !s.ok[0]) continue;
    const TextStyle st{style_.font, px(style_.legend_pt), s.fill, s.h, s.v};
    out.push_back(Canvas::text_box(
        {p.x_to_px(s.x[0]) + px(s.offset_pt.x), p.y_to_px(s.y[0]) + px(s.offset_pt.y)},
        layout_text(s.label, st.family, st.pixel_size), st));
  }
  return out;
}

// Each text_at_best text at its least covered place, in the order they were added (a text
// placed first is an obstacle to the next).
void Figure::place_texts() {
  for (Panel& p : panels_) {
    const std::vector<MarkBox> marks = panel_marks(p);
    std::vector<Rect> placed;
    for (auto& s : p.series_) {
      if (s.kind != Panel::Kind::kText || s.places.empty()) continue;
      const TextStyle st{style_.font, px(style_.legend_pt), s.fill, s.h, s.v};
      const TextLayout layout = layout_text(s.label, st.family, st.pixel_size);
      long best = -1;
      Rect chosen;
      for (const Panel::TextPlace& q : s.places) {
        const TextStyle at{st.family, st.pixel_size, s.fill, q.h, q.v};
        const Rect r = Canvas::text_box(
            {p.x_to_px(q.x) + px(q.offset_pt.x), p.y_to_px(q.y) + px(q.offset_pt.y)}, layout, at);
        long n = 0;
        for (const MarkBox& m : marks) n += m.overlaps(r);
        for (const Rect& t : placed) n += t.intersects(r);
        // Out of the plot area counts as covering: the text is clipped to it.
        n += 1000 * !(r.x0 >= p.area_.x0 && r.x1 <= p.area_.x1 && r.y0 >= p.area_.y0 &&
                      r.y1 <= p.area_.y1);
        if (best < 0 || n < best) {
          best = n, chosen = r;
          s.x = {q.x}, s.y = {q.y}, s.h = q.h, s.v = q.v, s.offset_pt = q.offset_pt;
        }
      }
      placed.push_back(chosen);
    }
  }
}

namespace {

// How much a candidate legend box covers: marks and labels first, then band edges (a
// legend over a translucent band hides less than one over a line).
struct Cover {
  long hard = 0, soft = 0;
  bool operator<(const Cover& o) const { return hard != o.hard ? hard < o.hard : soft < o.soft; }
};

}  // namespace

// Fixes every panel's legend box. True when a kBest legend found no free place inside
// and moved outside, so that the areas must be laid out again.
bool Figure::place_legends() {
  bool moved = false;
  for (Panel& p : panels_) {
    p.legend_box_ = {};
    if (p.legend_ == LegendPlace::kNone) continue;
    const Rect size = legend_size(p);
    if (size.width() <= 0) continue;
    const Rect a = p.area_;
    const double inset = px(5), w = size.width(), h = size.height();
    auto at = [&](double fx, double fy) {
      const double x0 = a.x0 + inset + fx * (a.width() - 2 * inset - w);
      const double y0 = a.y0 + inset + fy * (a.height() - 2 * inset - h);
      return Rect{x0, y0, x0 + w, y0 + h};
    };
    if (p.legend_outside_) {
      p.legend_box_ = {a.x1 + px(8), a.y0, a.x1 + px(8) + w, a.y0 + h};
      continue;
    }
    if (p.legend_ != LegendPlace::kBest) {
      const bool right =
          p.legend_ == LegendPlace::kUpperRight || p.legend_ == LegendPlace::kLowerRight;
      const bool lower =
          p.legend_ == LegendPlace::kLowerLeft || p.legend_ == LegendPlace::kLowerRight;
      p.legend_box_ = at(right ? 1 : 0, lower ? 1 : 0);
      continue;
    }
    const std::vector<MarkBox> marks = panel_marks(p);
    const std::vector<Rect> texts = panel_text_boxes(p);
    std::vector<MarkBox> band_edges;
    for (const auto& s : p.series_) {
      if (s.kind != Panel::Kind::kBand) continue;
      for (size_t k = 1; k < s.ok.size(); ++k) {
        if (!s.ok[k - 1] || !s.ok[k]) continue;
        for (const auto* edge : {&s.a, &s.b})
          band_edges.push_back({{p.x_to_px(s.x[k - 1]), p.y_to_px((*edge)[k - 1])},
                                {p.x_to_px(s.x[k]), p.y_to_px((*edge)[k])},
                                0.5,
                                a});
      }
    }
    // Matplotlib's order: upper right, upper left, lower left, lower right, right, centre
    // left, lower centre, upper centre, centre; the first of the least covered wins.
    const double cand[][2] = {{1, 0},   {0, 0},   {0, 1},   {1, 1},    {1, 0.5},
                              {0, 0.5}, {0.5, 1}, {0.5, 0}, {0.5, 0.5}};
    Cover best{-1, 0};
    for (const auto& f : cand) {
      const Rect r = at(f[0], f[1]);
      const Rect grown = r.inset(-px(2));
      Cover n;
      for (const MarkBox& m : marks) n.hard += m.overlaps(grown);
      for (const Rect& t : texts) n.hard += t.intersects(grown);
      for (const MarkBox& m : band_edges) n.soft += m.overlaps(r);
      if (best.hard < 0 || n < best) best = n, p.legend_box_ = r;
    }
    if (best.hard > 0) {
      p.legend_outside_ = true;
      moved = true;
    }
  }
  return moved;
}

void Figure::draw_legend(Canvas& c, Panel& p) {
  using K = Panel::Kind;
  if (p.legend_ == LegendPlace::kNone) return;
  const Rect box = p.legend_box_;
  if (box.width() <= 0) return;
  boxes_.legends.push_back(box);
  const double fs = px(style_.legend_pt), pad = 0.5 * fs, sample = 2.4 * fs;
  c.fill_rect(box, Color{1, 1, 1, 0.9f});
  c.stroke({{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}},
           {Color::rgb(0xb0b0b0), px(0.6)}, true);
  double y = box.y0 + pad + 0.7 * fs;
  for (const auto& s : p.series_) {
    if (s.label.empty() || s.kind == K::kText || s.kind == K::kCells) continue;
    const double sx0 = box.x0 + pad, sx1 = sx0 + sample, sy = std::round(y) + 0.5;
    if (s.kind == K::kBand || s.kind == K::kPatch) {
      c.fill_rect({sx0 + sample * 0.15, sy - 0.45 * fs, sx1 - sample * 0.15, sy + 0.45 * fs},
                  s.fill);
    } else {
      if (s.kind != K::kScatter && s.style.line != LineStyle::kNone) {
        c.line({sx0, sy}, {sx1, sy},
               {s.style.color, px(s.style.line_width), dash_of(s.style.line)});
      }
      if (s.kind == K::kErrorBars) {
        const Stroke st{s.style.color, px(std::max(0.8, s.style.line_width * 0.7))};
        const double cx = (sx0 + sx1) / 2, e = 0.55 * fs, cap = px(s.style.marker_size) * 0.55;
        c.line({cx, sy - e}, {cx, sy + e}, st);
        c.line({cx - cap, sy - e}, {cx + cap, sy - e}, st);
        c.line({cx - cap, sy + e}, {cx + cap, sy + e}, st);
      }
      if (s.style.marker != Marker::kNone)
        c.marker({(sx0 + sx1) / 2, sy}, shape_of(s.style.marker), px(s.style.marker_size),
                 s.style.color, s.style.filled, px(std::max(0.8, s.style.line_width * 0.7)));
    }
    c.text({sx1 + 0.6 * fs, sy}, s.label,
           {style_.font, fs, colors::black, HAlign::kLeft, VAlign::kCenter});
    y += 1.4 * fs;
  }
}

void Figure::draw_colorbar(Canvas& c, Panel& p) {
  const Rect a = p.area_;
  const double tick_fs = px(style_.tick_pt), label_fs = px(style_.label_pt);
  const double x0 =
      std::round(a.x1 + px(10) + (p.legend_outside_ ? legend_size(p).width() + px(8) : 0)) + 0.5;
  const Rect bar{x0, a.y0, x0 + std::round(px(10)), a.y1};
  const int n = std::max(2, int(bar.height()));
  for (int i = 0; i < n; ++i) {
    const double t0 = double(i) / n, t1 = double(i + 1) / n;
    // The outline is centred on the bar's edges (half pixels): the steps fill the whole
    // pixels inside it.
    c.fill_cell(
        {bar.x0 + 0.5, bar.y1 - t1 * bar.height(), bar.x1 - 0.5, bar.y1 - t0 * bar.height()},
        colormap(p.bar_.map, (t0 + t1) / 2));
  }
  const Stroke frame{colors::black, px(style_.frame_pt * 0.8)};
  double right = bar.x1;
  const double span = p.bar_.max - p.bar_.min;
  for (const Tick& t : p.bar_ticks_) {
    if (!(span != 0)) break;
    const double y = std::round(bar.y1 - (t.value - p.bar_.min) / span * bar.height() - 0.5) + 0.5;
    c.line({bar.x1 - (t.major ? px(3) : px(1.5)), y}, {bar.x1, y}, frame);
    if (t.major) {
      const Rect r = text(c, {bar.x1 + px(3.5), y}, t.label,
                          {style_.font, tick_fs, colors::black, HAlign::kLeft, VAlign::kCenter});
      right = std::max(right, r.x1);
    }
  }
  c.stroke({{bar.x0, bar.y0}, {bar.x1, bar.y0}, {bar.x1, bar.y1}, {bar.x0, bar.y1}}, frame, true);
  if (!p.bar_.label.empty())
    text(c, {right + px(4), (bar.y0 + bar.y1) / 2}, p.bar_.label,
         {style_.font, label_fs, colors::black, HAlign::kCenter, VAlign::kTop, 90});
}

}  // namespace washboard::render
