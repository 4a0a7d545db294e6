#include "render/figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/error.h"

namespace washboard::render {
namespace {

// Series are told apart without colour too (grey print, colour-blind readers): the i-th
// has the i-th marker shape and dash, so (shape, dash) differs for the first 12 and the
// shape alone for the first 6.
const Marker kMarkers[] = {Marker::kCircle,  Marker::kSquare, Marker::kTriangle,
                           Marker::kDiamond, Marker::kPlus,   Marker::kCross};
const LineStyle kDashes[] = {LineStyle::kSolid, LineStyle::kDashed, LineStyle::kDashDot,
                             LineStyle::kDotted};

Marker marker_of(int i) {
  return kMarkers[i % 6];
}
LineStyle dash_of(int i) {
  return kDashes[i % 4];
}

Style series_style(int i, bool line, bool markers) {
  Style s;
  s.color = categorical(i);
  s.line = line ? dash_of(i) : LineStyle::kNone;
  s.marker = markers ? marker_of(i) : Marker::kNone;
  s.marker_size = 5;
  return s;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

// Cell edges from centres: midpoints, half a step beyond the ends (in log space if log).
std::vector<double> edges_of(const std::vector<double>& c, bool log) {
  std::vector<double> t(c);
  if (log)
    for (double& v : t) v = std::log10(v);
  std::vector<double> e(t.size() + 1);
  if (t.size() == 1) {
    e[0] = t[0] - 0.5, e[1] = t[0] + 0.5;
  } else if (!t.empty()) {
    for (size_t i = 1; i < t.size(); ++i) e[i] = (t[i - 1] + t[i]) / 2;
    e.front() = t.front() - (t[1] - t[0]) / 2;
    e.back() = t.back() + (t.back() - t[t.size() - 2]) / 2;
  }
  if (log)
    for (double& v : e) v = std::pow(10.0, v);
  return e;
}

}  // namespace

Figure consolidation_figure(const ConsolidationData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  p.x_axis({d.x_label, AxisScale::kLog10}).y_axis({d.y_label});
  for (size_t i = 0; i < d.loads.size(); ++i)
    p.line(d.loads[i].x, d.loads[i].y, series_style(int(i), true, true), d.loads[i].label);
  return fig;
}

Figure softness_figure(const SoftnessData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  p.x_axis({d.x_label}).y_axis({d.y_label, AxisScale::kLog10});
  for (size_t i = 0; i < d.loads.size(); ++i) {
    Style s = series_style(int(i), false, true);
    s.filled = false;
    p.scatter(d.loads[i].x, d.loads[i].y, s, d.loads[i].label);
  }
  auto draw = [&](const LogLine& l, Style s) {
    std::vector<double> x = linspace(l.x_from, l.x_to, 2), y(2);
    for (int k = 0; k < 2; ++k) y[k] = std::pow(10.0, l.slope * x[k] + l.intercept);
    p.line(x, y, s, l.label);
  };
  for (const LogLine& l : d.fitted) draw(l, {colors::black, LineStyle::kDotted, 1.3});
  for (const LogLine& l : d.vehicle) draw(l, {colors::black, LineStyle::kDashed, 1.5});
  return fig;
}

namespace {

// The figure with the shared legend's entries in panel `legend_panel` only.
Figure plaw_figure_with_legend(const PLawData& d, const FigureSize& size, size_t legend_panel) {
  const int n = std::max<int>(1, int(d.panels.size()));
  const int cols = n == 1 ? 1 : 2, rows = (n + cols - 1) / cols;
  Figure fig(size.width, size.height, rows, cols, size.scale);
  const Color fit_colour = categorical(0);
  for (size_t i = 0; i < d.panels.size(); ++i) {
    const PLawPanel& in = d.panels[i];
    Panel& p = fig.panel(int(i) / cols, int(i) % cols);
    p.x_axis({d.x_label}).y_axis({in.y_label});
    p.tag("(" + std::string(1, char('a' + i)) + ")");
    p.legend(i == legend_panel ? LegendPlace::kBest : LegendPlace::kNone);
    if (!in.fit_lo.empty() && in.fit_lo.size() == in.fit_hi.size())
      p.band(in.fit_p, in.fit_lo, in.fit_hi, fit_colour.with_alpha(0.2f),
             i == legend_panel ? "fit \\pm 1\\sigma" : "");
    if (!in.fit_p.empty())
      p.line(in.fit_p, in.fit_value, {fit_colour, LineStyle::kSolid, 1.5},
             i == legend_panel ? "quadratic fit" : "");
    std::vector<double> px[2], py[2], ps[2];
    for (size_t k = 0; k < in.p.size() && k < in.value.size(); ++k) {
      const int ex = k < in.excluded.size() && in.excluded[k] ? 1 : 0;
      px[ex].push_back(in.p[k]);
      py[ex].push_back(in.value[k]);
      ps[ex].push_back(k < in.sigma.size() ? in.sigma[k] : 0.0);
    }
    p.error_bars(px[0], py[0], ps[0], ps[0],
                 {colors::black, LineStyle::kNone, 1.2, Marker::kCircle, 6},
                 i == legend_panel ? "per load" : "");
    if (!px[1].empty())
      p.error_bars(px[1], py[1], ps[1], ps[1],
                   {colors::grey, LineStyle::kNone, 1.2, Marker::kCircle, 6, false},
                   i == legend_panel ? "excluded" : "");
    if (std::isfinite(in.vehicle_p) && std::isfinite(in.vehicle_value))
      p.error_bars({in.vehicle_p}, {in.vehicle_value}, {in.vehicle_sigma}, {in.vehicle_sigma},
                   {categorical(1), LineStyle::kNone, 1.2, Marker::kDiamond, 7},
                   i == legend_panel ? d.vehicle_label : "");
  }
  return fig;
}

}  // namespace

// One legend serves all panels: in the first panel with room for it inside (and as many
// entries as the first panel's), else right of the first panel.
Figure plaw_figure(const PLawData& d, const FigureSize& size) {
  Figure first = plaw_figure_with_legend(d, size, 0);
  first.layout();
  if (!first.panel().legend_outside()) return first;
  const int cols = d.panels.size() <= 1 ? 1 : 2;
  const double rows_of_first = first.panel().legend_box().height();
  for (size_t k = 1; k < d.panels.size(); ++k) {
    Figure fig = plaw_figure_with_legend(d, size, k);
    fig.layout();
    const Panel& p = fig.panel(int(k) / cols, int(k) % cols);
    if (!p.legend_outside() && p.legend_box().height() == rows_of_first) return fig;
  }
  return first;
}

Figure phase_figure(const PhaseData& d, const FigureSize& size) {
  const size_t nx = d.x_centres.size(), ny = d.y_centres.size();
  if (d.category.size() != nx * ny)
    throw RenderError("phase diagram: " + std::to_string(d.category.size()) + " categories for a " +
                      std::to_string(nx) + " x " + std::to_string(ny) + " grid");
  const bool shaded = !d.shade.empty();
  if (shaded && d.shade.size() != nx * ny)
    throw RenderError("phase diagram: shade has " + std::to_string(d.shade.size()) +
                      " values for " + std::to_string(nx * ny) + " cells");
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  const AxisScale xs = d.log_x ? AxisScale::kLog10 : AxisScale::kLinear;
  const std::vector<double> xe = edges_of(d.x_centres, d.log_x), ye = edges_of(d.y_centres, false);
  Axis xa{d.x_label, xs}, ya{d.y_label};
  if (!xe.empty()) xa.min = xe.front(), xa.max = xe.back();
  if (!ye.empty()) ya.min = ye.front(), ya.max = ye.back();
  p.x_axis(xa).y_axis(ya);
  // The paper's colours: corrugated red, flattened blue; a third category grey, a fourth
  // (e.g. undetermined) yellow, to stand out from all three.
  const Color cat[] = {Color::rgb(0xD55E00).lighter(0.35f), Color::rgb(0x0072B2).lighter(0.45f),
                       Color::rgb(0xBBBBBB), Color::rgb(0xF0E442)};
  double vmax = 0;
  for (double v : d.shade)
    if (std::isfinite(v)) vmax = std::max(vmax, std::abs(v));
  if (d.shade_limit > 0) vmax = d.shade_limit;
  if (vmax == 0) vmax = 1;
  std::vector<Color> colours(nx * ny, colors::white);
  for (size_t k = 0; k < nx * ny; ++k) {
    const int c = d.category[k];
    if (shaded && d.sequential)
      colours[k] = colormap(Colormap::kViridis, std::clamp(d.shade[k] / vmax, 0.0, 1.0));
    else if (shaded)
      colours[k] =
          colormap(Colormap::kBlueRed, 0.5 + 0.5 * std::clamp(d.shade[k] / vmax, -1.0, 1.0));
    else if (c >= 0)
      colours[k] = cat[std::min(c, 3)];
    if (c < 0) colours[k] = colors::white;
  }
  p.cells(xe, ye, colours);
  if (shaded) {
    // Category boundaries: a line wherever neighbouring cells differ.
    const Style edge{colors::black, LineStyle::kSolid, 1.6};
    bool any_edge = false;
    for (size_t iy = 0; iy < ny; ++iy)
      for (size_t ix = 0; ix < nx; ++ix) {
        const int c = d.category[iy * nx + ix];
        if (ix + 1 < nx && d.category[iy * nx + ix + 1] != c)
          p.line({xe[ix + 1], xe[ix + 1]}, {ye[iy], ye[iy + 1]}, edge), any_edge = true;
        if (iy + 1 < ny && d.category[(iy + 1) * nx + ix] != c)
          p.line({xe[ix], xe[ix + 1]}, {ye[iy + 1], ye[iy + 1]}, edge), any_edge = true;
      }
    if (d.sequential) {
      p.colorbar(Colormap::kViridis, 0.0, vmax, d.shade_label);
    } else {
      p.colorbar(Colormap::kBlueRed, -vmax, vmax, d.shade_label);
    }
    // Named only where drawn: a legend entry for boundaries a map does not have would mislead.
    if (!d.boundary_label.empty() && any_edge) p.legend_entry(d.boundary_label, edge);
    if ((!d.boundary_label.empty() && any_edge) || (!d.lines_label.empty() && !d.lines.empty()) ||
        (!d.vlines_label.empty() && !d.vlines.empty()))
      p.legend(LegendPlace::kBest);
    else
      p.legend(LegendPlace::kNone);
  } else {
    for (size_t c = 0; c < d.category_labels.size() && c < 4; ++c)
      p.legend_patch(d.category_labels[c], cat[c]);
    p.legend(LegendPlace::kOutside);
  }
  if (!d.title.empty()) p.title(d.title);
  const Style dashed{colors::black, LineStyle::kDashed, 1.2};
  bool first_line = true;
  for (const PhaseLine& l : d.lines) {
    if (ye.empty() || xe.empty() || l.y < ye.front() || l.y > ye.back()) continue;
    p.line({xe.front(), xe.back()}, {l.y, l.y}, dashed, first_line ? d.lines_label : "");
    first_line = false;
  }
  // The labels after every line, so that each avoids them all: above or below its line
  // (clear of it by 2.5 pt), at the right end, the left end or the middle.
  for (const PhaseLine& l : d.lines) {
    if (ye.empty() || xe.empty() || l.y < ye.front() || l.y > ye.back()) continue;
    const double mid = d.log_x ? std::sqrt(xe.front() * xe.back()) : (xe.front() + xe.back()) / 2;
    using H = HAlign;
    using V = VAlign;
    p.text_at_best({{xe.back(), l.y, H::kRight, V::kBottom, {-4, -2.5}},
                    {xe.back(), l.y, H::kRight, V::kTop, {-4, 2.5}},
                    {xe.front(), l.y, H::kLeft, V::kBottom, {4, -2.5}},
                    {xe.front(), l.y, H::kLeft, V::kTop, {4, 2.5}},
                    {mid, l.y, H::kCenter, V::kBottom, {0, -2.5}},
                    {mid, l.y, H::kCenter, V::kTop, {0, 2.5}}},
                   l.label);
  }
  const Style dotted{colors::black, LineStyle::kDotted, 1.6};
  bool first_vline = true;
  for (const PhaseVLine& l : d.vlines) {
    if (ye.empty() || xe.empty() || l.x < xe.front() || l.x > xe.back()) continue;
    p.line({l.x, l.x}, {ye.front(), ye.back()}, dotted, first_vline ? d.vlines_label : "");
    first_vline = false;
    using H = HAlign;
    using V = VAlign;
    p.text_at_best({{l.x, ye.back(), H::kLeft, V::kTop, {4, 4}},
                    {l.x, ye.back(), H::kRight, V::kTop, {-4, 4}},
                    {l.x, ye.front(), H::kLeft, V::kBottom, {4, -4}},
                    {l.x, ye.front(), H::kRight, V::kBottom, {-4, -4}}},
                   l.label);
  }
  for (const PhaseMark& m : d.marks) {
    p.scatter({m.x}, {m.y}, {colors::white, LineStyle::kNone, 1, Marker::kCircle, 9});
    p.scatter({m.x}, {m.y}, {colors::black, LineStyle::kNone, 1.4, Marker::kCircle, 9, false});
    // Beside the marker (9 pt across, 1.4 pt edge), not over it: right of it, else left,
    // above or below, on a pale box that reads over dark cells.
    p.text_at_best({{m.x, m.y, HAlign::kLeft, VAlign::kCenter, {7.5, 0}},
                    {m.x, m.y, HAlign::kRight, VAlign::kCenter, {-7.5, 0}},
                    {m.x, m.y, HAlign::kCenter, VAlign::kBottom, {0, -7.5}},
                    {m.x, m.y, HAlign::kCenter, VAlign::kTop, {0, 7.5}}},
                   m.label);
  }
  return fig;
}

Figure profile_figure(const ProfileData& d, const FigureSize& size) {
  const int snaps = int(d.snapshots.size());
  const bool evolution = !d.amplitude.x.empty();
  const int n = std::max(1, snaps + (evolution ? 1 : 0));
  const int cols = n <= 3 ? 1 : 2, rows = (n + cols - 1) / cols;
  Figure fig(size.width, size.height, rows, cols, size.scale);
  // One y range for all snapshots, so that growth and decay read across them.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : d.snapshots)
    for (const auto* v : {&s.h, &s.z})
      for (double y : *v)
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
  auto tag = [](int i) { return "(" + std::string(1, char('a' + i)) + ")"; };
  for (int i = 0; i < snaps; ++i) {
    const ProfileSnapshot& s = d.snapshots[size_t(i)];
    Panel& p = fig.panel(i / cols, i % cols);
    Axis ya{d.y_label};
    if (lo < hi) {
      const double m = 0.08 * (hi - lo);
      ya.min = lo - m, ya.max = hi + m;
    }
    // The x label under the lowest snapshot of each column.
    Axis xa{i + cols >= snaps ? d.x_label : ""};
    if (!s.x.empty())
      xa.min = *std::min_element(s.x.begin(), s.x.end()),
      xa.max = *std::max_element(s.x.begin(), s.x.end());
    p.x_axis(xa).y_axis(ya).title(s.title).tag(tag(i));
    // Every panel names its series: a reader looks at one panel at a time.
    p.line(s.x, s.h, {categorical(1), LineStyle::kSolid, 1.6}, d.h_label);
    p.line(s.x, s.z, {categorical(0), LineStyle::kDashed, 1.6}, d.z_label);
  }
  if (evolution) {
    Panel& p = fig.panel(snaps / cols, snaps % cols);
    p.x_axis({d.amplitude_x_label, AxisScale::kLog10})
        .y_axis({d.amplitude_y_label, d.amplitude_log_y ? AxisScale::kLog10 : AxisScale::kLinear})
        .tag(tag(snaps));
    bool first = true;
    for (double t : d.snapshot_times) {
      if (!(t > 0)) continue;
      p.vline(t, {colors::grey, LineStyle::kDotted, 1.2}, first ? d.times_label : "");
      first = false;
    }
    p.line(d.amplitude.x, d.amplitude.y, {colors::black, LineStyle::kSolid, 1.6},
           d.amplitude.label);
  }
  for (int i = n; i < rows * cols; ++i) fig.panel(i / cols, i % cols).hide();
  return fig;
}

Figure amplitude_figure(const AmplitudeData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  p.x_axis({d.x_label}).y_axis({d.y_label, d.log_y ? AxisScale::kLog10 : AxisScale::kLinear});
  for (size_t i = 0; i < d.series.size(); ++i) {
    Style s = series_style(int(i), true, false);
    s.line_width = 1.8;
    p.line(d.series[i].x, d.series[i].y, s, d.series[i].label);
  }
  return fig;
}

Figure comparison_figure(const ComparisonData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  p.x_axis({d.x_label, d.log_x ? AxisScale::kLog10 : AxisScale::kLinear})
      .y_axis({d.y_label, d.log_y ? AxisScale::kLog10 : AxisScale::kLinear});
  p.line(d.analytic.x, d.analytic.y, {colors::black, LineStyle::kSolid, 1.5}, d.analytic.label);
  p.scatter(d.measured.x, d.measured.y,
            {categorical(1), LineStyle::kNone, 1.2, Marker::kCircle, 7, false}, d.measured.label);
  if (!d.other.x.empty())
    p.scatter(d.other.x, d.other.y, {categorical(2), LineStyle::kNone, 1.2, Marker::kSquare, 4},
              d.other.label);
  return fig;
}

Figure solver_comparison_figure(const SolverComparisonData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 2, 1, size.scale);
  Panel& top = fig.panel(0, 0);
  top.x_axis({}).y_axis({d.y_label});
  top.line(d.x, d.a, {categorical(0), LineStyle::kSolid, 1.8}, d.a_label);
  top.line(d.x, d.b, {categorical(1), LineStyle::kDashed, 1.8}, d.b_label);
  double scale = 0;
  for (double v : d.a)
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  std::vector<double> diff(std::min(d.a.size(), d.b.size()));
  for (size_t i = 0; i < diff.size(); ++i)
    diff[i] = scale > 0 ? (d.b[i] - d.a[i]) / scale : std::numeric_limits<double>::quiet_NaN();
  Panel& bottom = fig.panel(1, 0);
  bottom.x_axis({d.x_label}).y_axis({d.difference_label});
  bottom.hline(0, {colors::grey, LineStyle::kDotted, 1.0});
  bottom.line(
      std::vector<double>(d.x.begin(), d.x.begin() + long(std::min(d.x.size(), diff.size()))), diff,
      {colors::black, LineStyle::kSolid, 1.5});
  bottom.legend(LegendPlace::kNone);
  return fig;
}

Figure line_plot_figure(const LinePlotData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  p.x_axis({d.x_label}).y_axis({d.y_label});
  p.line(d.line.x, d.line.y, {colors::black, LineStyle::kSolid, 0.8}, d.line.label);
  if (d.line.label.empty()) p.legend(LegendPlace::kNone);
  return fig;
}

Figure loglog_bands_figure(const LogLogBandsData& d, const FigureSize& size) {
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  // The curve's extent, so that bands reaching far above or below do not squash it.
  double x_lo = INFINITY, x_hi = 0, y_lo = INFINITY, y_hi = 0;
  for (size_t i = 0; i < std::min(d.line.x.size(), d.line.y.size()); ++i) {
    const double x = d.line.x[i], y = d.line.y[i];
    if (!(std::isfinite(x) && std::isfinite(y) && x > 0 && y > 0)) continue;
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
  Axis xa{d.x_label, AxisScale::kLog10}, ya{d.y_label, AxisScale::kLog10};
  if (x_hi > x_lo) xa.min = x_lo, xa.max = x_hi;
  if (y_hi > y_lo) ya.min = y_lo / 2, ya.max = y_hi * 2;
  p.x_axis(xa).y_axis(ya);
  const Color shades[2] = {Color::rgb(0xDDE6F0), Color::rgb(0xF2F5F9)};
  for (size_t i = 0; i < d.bands.size(); ++i) {
    const ShadedBand& b = d.bands[i];
    p.band(b.x, b.lo, b.hi, shades[i % 2]);
    if (b.x.empty() || b.lo.empty() || b.hi.empty()) continue;
    // The label where the band's middle crosses the middle height of the axes (log), so
    // that the labels of parallel bands stand side by side; none for a band not in view.
    if (!(std::isfinite(ya.min) && b.x.size() >= 2 && b.x.back() > b.x.front())) continue;
    const double u0 = std::log(b.x.front()), u1 = std::log(b.x.back());
    const double v0 = 0.5 * std::log(b.lo.front() * b.hi.front());
    const double v1 = 0.5 * std::log(b.lo.back() * b.hi.back());
    const double v = 0.5 * std::log(ya.min * ya.max);
    if (v1 == v0) continue;
    const double x = std::exp(u0 + (v - v0) / (v1 - v0) * (u1 - u0));
    if (x < xa.min * 1.05 || x > xa.max / 1.5) continue;
    p.text(x, std::exp(v), b.label, HAlign::kCenter, VAlign::kCenter, colors::grey);
  }
  if (!d.bands_label.empty() && !d.bands.empty()) p.legend_patch(d.bands_label, shades[0]);
  // Marks under the curve, so that a peak they mark stays visible.
  for (size_t i = 0; i < d.marks.size(); ++i)
    p.vline(d.marks[i].x, {categorical(int(i) + 1), dash_of(int(i) + 1), 1.5}, d.marks[i].label);
  p.line(d.line.x, d.line.y, {colors::black, LineStyle::kSolid, 1.2}, d.line.label);
  return fig;
}

namespace {

// The sketch's canvas, recording what it draws as layout boxes.
class SketchCanvas {
 public:
  SketchCanvas(int w, int h) : c_(w, h), all_{0, 0, double(w), double(h)} {}
  Canvas& canvas() { return c_; }
  LayoutBoxes& boxes() { return boxes_; }
  void stroke(const std::vector<Vec2>& pts, const Stroke& s, bool closed = false) {
    c_.stroke(pts, s, closed);
    for (size_t i = 1; i < pts.size(); ++i) mark(pts[i - 1], pts[i], s.width);
    if (closed && pts.size() > 2) mark(pts.back(), pts.front(), s.width);
  }
  void line(Vec2 a, Vec2 b, const Stroke& s) {
    c_.line(a, b, s);
    mark(a, b, s.width);
  }
  void leader(Vec2 a, Vec2 b, const Stroke& s) { c_.line(a, b, s); }  // not a mark
  Rect text(Vec2 at, const std::string& markup, const TextStyle& st) {
    const Rect r = c_.text(at, markup, st);
    boxes_.labels.push_back(r);
    return r;
  }

 private:
  void mark(Vec2 a, Vec2 b, double width) {
    boxes_.marks.push_back({a, b, 0.5 * width + 0.5, all_});
  }
  Canvas c_;
  Rect all_;
  LayoutBoxes boxes_;
};

}  // namespace

Image spring_mass_sketch(const FigureSize& size, LayoutBoxes* boxes) {
  SketchCanvas sc(size.width, size.height);
  Canvas& c = sc.canvas();
  const double s =
      size.scale > 0 ? size.scale : std::min(size.width / 640.0, size.height / 480.0) * 1.39;
  const double w = size.width, h = size.height;
  const TextStyle label{FontFamily::kSerif, 13 * s, colors::black, HAlign::kLeft, VAlign::kCenter};
  const Stroke thin{Color::rgb(0x555555), 0.9 * s};
  // Road: a sine over the lower part, filled below; the drawing fills the height.
  std::vector<Vec2> road;
  const double base = h * 0.70, amp = h * 0.05;
  auto road_y = [&](double x) {
    return base - amp * std::sin(2 * std::numbers::pi * ((x / w - 0.05) / 0.9 * 200) / 100.0);
  };
  for (int i = 0; i <= 200; ++i) {
    const double x = w * (0.05 + 0.9 * i / 200.0);
    road.push_back({x, road_y(x)});
  }
  std::vector<Vec2> ground;
  for (const Vec2& q : road) ground.push_back({q.x, h * 0.86});
  c.fill_band(road, ground, Color::rgb(0xE6D3B3));
  sc.stroke(road, {Color::rgb(0x6B4F2A), 2.2 * s});
  // Wheel contact at the crest under the mass.
  const double cx = w * 0.45;
  const double contact = road_y(cx);
  const double mass_y0 = h * 0.06, mass_y1 = h * 0.24, mass_w = w * 0.16;
  c.fill_rect({cx - mass_w / 2, mass_y0, cx + mass_w / 2, mass_y1}, Color::rgb(0x9ECAE1));
  sc.stroke({{cx - mass_w / 2, mass_y0},
             {cx + mass_w / 2, mass_y0},
             {cx + mass_w / 2, mass_y1},
             {cx - mass_w / 2, mass_y1}},
            {colors::black, 1.6 * s}, true);
  sc.text({cx, (mass_y0 + mass_y1) / 2}, "M",
          {FontFamily::kSerif, 18 * s, colors::black, HAlign::kCenter, VAlign::kCenter});
  // Spring (zigzag) on the left, damper on the right.
  const double sx = cx - mass_w * 0.22, top = mass_y1, bottom = contact - h * 0.03;
  std::vector<Vec2> spring{{sx, top}, {sx, top + (bottom - top) * 0.15}};
  for (int i = 1; i <= 8; ++i)
    spring.push_back(
        {sx + (i % 2 ? 1 : -1) * w * 0.02, top + (bottom - top) * (0.15 + 0.7 * (i - 0.5) / 8)});
  spring.push_back({sx, top + (bottom - top) * 0.85});
  spring.push_back({sx, bottom});
  sc.stroke(spring, {colors::black, 1.6 * s});
  const double dx = cx + mass_w * 0.22, mid = (top + bottom) / 2;
  sc.line({dx, top}, {dx, mid + h * 0.02}, {colors::black, 1.6 * s});
  sc.stroke({{dx - w * 0.02, mid - h * 0.03},
             {dx - w * 0.02, mid + h * 0.05},
             {dx + w * 0.02, mid + h * 0.05},
             {dx + w * 0.02, mid - h * 0.03}},
            {colors::black, 1.6 * s});
  sc.line({dx - w * 0.014, mid + h * 0.02}, {dx + w * 0.014, mid + h * 0.02},
          {colors::black, 2.4 * s});
  sc.line({dx, mid + h * 0.05}, {dx, bottom}, {colors::black, 1.6 * s});
  sc.line({sx - w * 0.03, bottom}, {dx + w * 0.03, bottom}, {colors::black, 2.4 * s});
  c.fill_rect({sx - w * 0.03, bottom, dx + w * 0.03, contact}, Color::rgb(0x444444));
  sc.text({sx - w * 0.09, mid}, "\\omega_0", label);
  sc.text({dx + w * 0.04, mid}, "b", label);
  // Velocity arrow.
  const Stroke arrow{colors::black, 1.8 * s};
  const double ay = mass_y0 + h * 0.04;
  sc.line({cx + mass_w * 0.7, ay}, {cx + mass_w * 1.3, ay}, arrow);
  c.fill_convex({{cx + mass_w * 1.3 + 12 * s, ay},
                 {cx + mass_w * 1.3, ay - 5 * s},
                 {cx + mass_w * 1.3, ay + 5 * s}},
                colors::black);
  sc.text({cx + mass_w * 1.35 + 12 * s, ay}, "v_x", label);
  // Z and H, each with a leader to what it names: the mass's height, the road's surface.
  const Rect z = sc.text({cx - mass_w * 1.9, (mass_y0 + mass_y1) / 2}, "Z(x, t)", label);
  sc.leader({z.x1 + 6 * s, (z.y0 + z.y1) / 2}, {cx - mass_w / 2 - 3 * s, (z.y0 + z.y1) / 2}, thin);
  const double hx = w * 0.17;
  const Rect hl =
      sc.text({hx, base - amp * 3.2}, "H(x, t)",
              {label.family, label.pixel_size, colors::black, HAlign::kCenter, VAlign::kCenter});
  sc.leader({hx, hl.y1 + 4 * s}, {hx, road_y(hx) - 4 * s}, thin);
  sc.text({cx + mass_w * 0.55, contact + h * 0.09}, "S", label);
  const double axis_y = h * 0.93;
  sc.line({w * 0.05, axis_y}, {w * 0.95, axis_y}, {colors::black, 1.4 * s});
  c.fill_convex(
      {{w * 0.95 + 12 * s, axis_y}, {w * 0.95, axis_y - 5 * s}, {w * 0.95, axis_y + 5 * s}},
      colors::black);
  sc.text({w * 0.95 - 20 * s, axis_y - 16 * s}, "x", label);
  if (boxes) *boxes = sc.boxes();
  return c.rasterize();
}

Figure heatmap_figure(const HeatmapData& d, const FigureSize& size) {
  const size_t nx = d.x_edges.size() < 2 ? 0 : d.x_edges.size() - 1;
  const size_t ny = d.y_edges.size() < 2 ? 0 : d.y_edges.size() - 1;
  if (nx == 0 || ny == 0 || d.values.size() != nx * ny)
    throw RenderError("heat map: " + std::to_string(d.values.size()) + " values for a " +
                      std::to_string(nx) + " x " + std::to_string(ny) + " grid");
  double vmax = d.limit;
  if (!(vmax > 0)) {
    vmax = 0;
    for (double v : d.values)
      if (std::isfinite(v)) vmax = std::max(vmax, std::abs(v));
  }
  if (!(vmax > 0)) vmax = 1;
  std::vector<Color> colours(nx * ny);
  for (size_t k = 0; k < colours.size(); ++k)
    colours[k] =
        colormap(Colormap::kBlueRed, 0.5 + 0.5 * std::clamp(d.values[k] / vmax, -1.0, 1.0));
  Figure fig(size.width, size.height, 1, 1, size.scale);
  Panel& p = fig.panel();
  Axis xa{d.x_label}, ya{d.y_label};
  xa.min = d.x_edges.front(), xa.max = d.x_edges.back();
  ya.min = d.y_edges.front(), ya.max = d.y_edges.back();
  p.x_axis(xa).y_axis(ya);
  p.cells(d.x_edges, d.y_edges, colours);
  p.colorbar(Colormap::kBlueRed, -vmax, vmax, d.value_label);
  p.legend(LegendPlace::kNone);
  return fig;
}

Figure panels_figure(const std::vector<LinesPanel>& panels, const FigureSize& size) {
  const int rows = std::max<int>(1, int(panels.size()));
  Figure fig(size.width, size.height, rows, 1, size.scale);
  for (int r = 0; r < int(panels.size()); ++r) {
    const LinesPanel& d = panels[r];
    Panel& p = fig.panel(r, 0);
    p.x_axis({d.x_label, d.log_x ? AxisScale::kLog10 : AxisScale::kLinear})
        .y_axis({d.y_label, d.log_y ? AxisScale::kLog10 : AxisScale::kLinear});
    for (size_t i = 0; i < d.bands.size(); ++i) {
      const ShadedBand& b = d.bands[i];
      p.band(b.x, b.lo, b.hi, colors::grey.lighter(0.6f + 0.15f * float(i)), b.label);
    }
    int index = 0;
    const bool marked = d.lines.size() > std::size(kDashes);
    for (const XYSeries& s : d.lines) {
      p.line(s.x, s.y,
             {categorical(index), dash_of(index), 1.8, marked ? marker_of(index) : Marker::kNone, 6,
              true},
             s.label);
      ++index;
    }
    // References are told apart by dash alone (all black: they are not data).
    const LineStyle reference_dashes[] = {LineStyle::kDotted, LineStyle::kDashed,
                                          LineStyle::kDashDot};
    for (size_t i = 0; i < d.references.size(); ++i)
      p.line(d.references[i].x, d.references[i].y,
             {colors::black, reference_dashes[i % std::size(reference_dashes)], 1.2},
             d.references[i].label);
    for (const XYSeries& s : d.points) {
      p.scatter(s.x, s.y, {categorical(index), LineStyle::kNone, 1.4, marker_of(index), 8, false},
                s.label);
      ++index;
    }
    for (const VerticalMark& m : d.marks)
      p.vline(m.x, {colors::black, LineStyle::kDashed, 1.2}, m.label);
  }
  return fig;
}

}  // namespace washboard::render
