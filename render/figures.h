#pragma once

// The paper's figures, each a function from plain data to a Figure (call render() on it).
// Nothing here knows physics: values arrive in the units their labels name, and every
// label comes from the caller.

#include <limits>
#include <string>
#include <vector>

#include "render/figure.h"

namespace washboard::render {

struct FigureSize {
  int width = 1600;
  int height = 1200;
  double scale = 0;  // points to pixels; 0 = from the size
};

struct XYSeries {
  std::string label;
  std::vector<double> x, y;
};

// A straight line in (x, log10 y): log10 y = slope * x + intercept, drawn for x in
// [x_from, x_to].
struct LogLine {
  std::string label;
  double slope = 0, intercept = 0, x_from = 0, x_to = 0;
};

// Fig. 3: settlement against time on a log axis, one series per load.
struct ConsolidationData {
  std::vector<XYSeries> loads;  // x = time [s], y = settlement [mm]
  std::string x_label;
  std::string y_label;
};
Figure consolidation_figure(const ConsolidationData& d, const FigureSize& size = {});

// Fig. 5: softness c against settlement, log y; points per load, fitted asymptotes dotted,
// vehicle asymptotes dashed.
struct SoftnessData {
  std::vector<XYSeries> loads;  // x = settlement [mm], y = c [m/(Pa s)]
  std::vector<LogLine> fitted;
  std::vector<LogLine> vehicle;
  std::string x_label;
  std::string y_label;
};
Figure softness_figure(const SoftnessData& d, const FigureSize& size = {});

// Fig. 6: one panel per P-law parameter.
struct PLawPanel {
  std::string y_label;  // e.g. "\\alpha [mm^{-1}]"
  std::vector<double> p, value, sigma;
  std::vector<bool> excluded;                            // left out of the fit: drawn open and grey
  std::vector<double> fit_p, fit_value, fit_lo, fit_hi;  // curve and its uncertainty band
  double vehicle_p = std::numeric_limits<double>::quiet_NaN();
  double vehicle_value = std::numeric_limits<double>::quiet_NaN();
  double vehicle_sigma = 0;
};
struct PLawData {
  std::vector<PLawPanel> panels;  // four in the paper: alpha, beta, gamma_a, gamma_b
  std::string x_label;
  std::string vehicle_label;
};
Figure plaw_figure(const PLawData& d, const FigureSize& size = {});

// Fig. 8: phase diagram on a grid of (x = damping, y = wavelength) cell centres.
struct PhaseMark {
  double x = 0, y = 0;
  std::string label;
};
// A horizontal reference line across a phase diagram, labelled at its right end.
struct PhaseLine {
  double y = 0;
  std::string label;
};
// A vertical reference line across a phase diagram (e.g. where a solver's tested domain
// ends), dotted, labelled at its top; named in the legend by PhaseData::vlines_label.
struct PhaseVLine {
  double x = 0;
  std::string label;
};
struct PhaseData {
  std::vector<double> x_centres;             // nx
  std::vector<double> y_centres;             // ny
  std::vector<int> category;                 // ny * nx, row iy * nx + ix; 0..3; < 0 = no data
  std::vector<std::string> category_labels;  // the legend's name of each category, in order
  // Optional continuous value per cell (e.g. log10 growth ratio): a diverging colour scale
  // with a colour bar; categories then show as boundaries between cells.
  std::vector<double> shade;
  std::string shade_label;
  // The colour scale spans -shade_limit..shade_limit; values beyond take the end colours (the
  // caller's caption says so). 0: the largest |shade|.
  double shade_limit = 0;
  // A sequential scale instead (viridis, 0..shade_limit), for a quantity that is never
  // negative, e.g. a probability.
  bool sequential = false;
  bool log_x = true;
  std::vector<PhaseMark> marks;
  std::vector<PhaseLine> lines;  // dashed, over the cells, each labelled where it covers least
  std::string x_label, y_label;
  std::string title;               // above the panel; empty: none
  std::string boundary_label;      // shaded maps: the legend's name of the category boundaries
  std::string lines_label;         // the legend's name of the dashed lines; empty: none
  std::vector<PhaseVLine> vlines;  // dotted, top to bottom; outside the x range: not drawn
  std::string vlines_label;        // the legend's name of the dotted lines; empty: none
};
Figure phase_figure(const PhaseData& d, const FigureSize& size = {});

// Figs. 9, 10: road H (solid) and vehicle Z (dashed) against x, one panel per time.
struct ProfileSnapshot {
  std::string title;  // e.g. "t = 10 min"
  std::vector<double> x, h, z;
};
struct ProfileData {
  std::vector<ProfileSnapshot> snapshots;
  std::string x_label;
  std::string y_label;
  std::string h_label;
  std::string z_label;
  // Optional last panel: the amplitude against log time, the snapshots' times
  // (those > 0) dotted, so that what happens between the snapshots shows.
  XYSeries amplitude;
  std::vector<double> snapshot_times;
  std::string times_label;  // the dotted lines' legend entry
  std::string amplitude_x_label, amplitude_y_label;
  bool amplitude_log_y = true;  // false: a linear G axis (for a G that changes little)
};
Figure profile_figure(const ProfileData& d, const FigureSize& size = {});

// Amplitude G(t) for several cases.
struct AmplitudeData {
  std::vector<XYSeries> series;
  bool log_y = true;
  std::string x_label;
  std::string y_label;
};
Figure amplitude_figure(const AmplitudeData& d, const FigureSize& size = {});

// Measured points against an analytic line over one variable.
struct ComparisonData {
  XYSeries measured;  // points
  XYSeries analytic;  // line
  XYSeries other;     // a second set of points (filled squares); empty: none
  bool log_x = false, log_y = false;
  std::string x_label, y_label;
};
Figure comparison_figure(const ComparisonData& d, const FigureSize& size = {});

// Two solutions on a common x, and their relative difference (b - a) / max|a| below.
struct SolverComparisonData {
  std::vector<double> x, a, b;
  std::string a_label, b_label;
  std::string x_label;
  std::string y_label;
  std::string difference_label;
};
Figure solver_comparison_figure(const SolverComparisonData& d, const FigureSize& size = {});

// A sampled curve against x on linear axes (e.g. a measured road profile).
struct LinePlotData {
  XYSeries line;
  std::string x_label, y_label;
};
Figure line_plot_figure(const LinePlotData& d, const FigureSize& size = {});

// A curve on log-log axes over shaded reference bands (each labelled inside the plot at
// its left end, where a band is taken as straight in log-log between its first and last
// points) and vertical marks (in the legend). The axes span the curve; the bands are cut
// to them.
struct ShadedBand {
  std::string label;
  std::vector<double> x, lo, hi;  // lo > 0
};
struct VerticalMark {
  double x = 0;
  std::string label;
};
struct LogLogBandsData {
  XYSeries line;
  std::vector<ShadedBand> bands;
  std::string bands_label;  // one legend entry for all bands; empty: none
  std::vector<VerticalMark> marks;
  std::string x_label, y_label;
};
Figure loglog_bands_figure(const LogLogBandsData& d, const FigureSize& size = {});

// A signed quantity over a rectangular grid (x across, y up), on a diverging colour scale
// symmetric about 0 with a colour bar; values beyond `limit` take the end colours.
struct HeatmapData {
  std::vector<double> x_edges, y_edges;  // nx + 1, ny + 1, increasing
  std::vector<double> values;            // ny * nx, row iy * nx + ix from the lowest y
  double limit = 0;                      // 0: the largest |value|
  std::string x_label, y_label, value_label;
};
Figure heatmap_figure(const HeatmapData& d, const FigureSize& size = {});

// Panels stacked top to bottom, each with lines (one colour and dash each; with more lines
// than the four dashes, each line also has its series' marker shape at its points, so that no
// two of the first six differ by colour alone), points (open markers), reference lines (thin,
// black, dotted, then dashed, then dash-dotted: what the data are read against, not data), shaded
// regions and dashed vertical marks, all in the legend. A region spans only the x of its points,
// between lo(x) and hi(x) joined by straight lines (a rectangle: two points), drawn under the data
// in light grey, each one lighter than the one before.
struct LinesPanel {
  std::vector<XYSeries> lines, points, references;
  std::vector<ShadedBand> bands;
  std::vector<VerticalMark> marks;
  bool log_x = false, log_y = false;
  std::string x_label, y_label;
};
Figure panels_figure(const std::vector<LinesPanel>& panels, const FigureSize& size = {});

// Fig. 7(b): the spring-mass model, drawn from primitives (no data). `boxes`, if given,
// receives its labels and its drawn lines (the road, spring, damper, mass and arrows; not
// the labels' leaders), as Figure::boxes() does for a figure.
Image spring_mass_sketch(const FigureSize& size = {}, LayoutBoxes* boxes = nullptr);

}  // namespace washboard::render
