#pragma once

// A figure described as data: a grid of panels, each with axes and series, laid out and
// drawn onto a Canvas. Sizes in the styles are points; a point is `scale` pixels, so the
// same description looks the same at any resolution.
//
//   Figure fig(1600, 1200);
//   Panel& p = fig.panel();
//   p.x_axis({"t [s]", AxisScale::kLog10});
//   p.y_axis({"\\delta H [mm]"});
//   p.line(t, dh, {categorical(0)}, "M = 0.4 kg");
//   Image img = fig.render();

#include <limits>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/color.h"
#include "render/image.h"
#include "render/layout_boxes.h"
#include "render/ticks.h"

namespace washboard::render {

struct Axis {
  std::string label;  // markup
  AxisScale scale = AxisScale::kLinear;
  double min = std::numeric_limits<double>::quiet_NaN();  // NaN: from the data
  double max = std::numeric_limits<double>::quiet_NaN();
  bool tick_labels = true;
};

enum class LineStyle { kNone, kSolid, kDashed, kDotted, kDashDot };
enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kPlus, kCross };

struct Style {
  Color color = colors::black;
  LineStyle line = LineStyle::kSolid;
  double line_width = 1.5;  // points
  Marker marker = Marker::kNone;
  double marker_size = 6;  // points
  bool filled = true;
};

// kBest: the inside position (of matplotlib's nine) that covers the fewest data marks and
// text labels, or right of the axes when every one covers some: into the grid's spare cell
// to the right when there is one with room, else the panel's column made narrower.
enum class LegendPlace { kBest, kNone, kUpperRight, kUpperLeft, kLowerLeft, kLowerRight, kOutside };

// What was left out while drawing, so that callers can report it.
struct RenderStats {
  long nonfinite_skipped = 0;    // points with a NaN or infinite coordinate
  long nonpositive_dropped = 0;  // points at or below zero on a log axis
  std::vector<std::string> warnings;
};

class Panel {
 public:
  Panel& x_axis(Axis a) {
    x_ = std::move(a);
    return *this;
  }
  Panel& y_axis(Axis a) {
    y_ = std::move(a);
    return *this;
  }
  Panel& title(std::string t) {
    title_ = std::move(t);
    return *this;
  }
  Panel& tag(std::string t) {
    tag_ = std::move(t);
    return *this;
  }  // "(a)", top left
  Panel& legend(LegendPlace p) {
    legend_ = p;
    return *this;
  }
  // Not drawn: a grid's spare cell (its space stays empty).
  Panel& hide() {
    hidden_ = true;
    return *this;
  }
  bool hidden() const { return hidden_; }

  // Connected line (and markers if the style has them); a bad point breaks the line.
  void line(std::vector<double> x, std::vector<double> y, Style s, std::string label = {});
  // Markers only.
  void scatter(std::vector<double> x, std::vector<double> y, Style s, std::string label = {});
  // Vertical error bars from y - minus to y + plus with caps, and markers at y.
  void error_bars(std::vector<double> x, std::vector<double> y, std::vector<double> minus,
                  std::vector<double> plus, Style s, std::string label = {});
  // Filled region between lo(x) and hi(x).
  void band(std::vector<double> x, std::vector<double> lo, std::vector<double> hi, Color fill,
            std::string label = {});
  void hline(double y, Style s, std::string label = {});
  void vline(double x, Style s, std::string label = {});
  // Rectangular cells: nx + 1 x edges, ny + 1 y edges, colours row by row from the lowest y
  // (index iy * nx + ix).
  void cells(std::vector<double> x_edges, std::vector<double> y_edges, std::vector<Color> colors);
  // Text at a data point, moved by offset_pt (points, y down), clipped to the plot area.
  void text(double x, double y, std::string markup, HAlign h = HAlign::kLeft,
            VAlign v = VAlign::kCenter, Color c = colors::black, Vec2 offset_pt = {});
  // Text at the first of `places` where it covers the fewest data marks and other text
  // (e.g. a line's label above or below it, at either end); ties go to the earlier place.
  struct TextPlace {
    double x = 0, y = 0;
    HAlign h = HAlign::kLeft;
    VAlign v = VAlign::kCenter;
    Vec2 offset_pt;
  };
  void text_at_best(std::vector<TextPlace> places, std::string markup, Color c = colors::black);
  // Legend-only entries.
  void legend_entry(std::string label, Style s);
  void legend_patch(std::string label, Color fill);
  void colorbar(Colormap map, double min, double max, std::string label);

  // Valid after Figure::layout().
  Rect plot_area() const { return area_; }
  double x_to_px(double x) const;
  double y_to_px(double y) const;
  const std::vector<Tick>& x_ticks() const { return xticks_; }
  const std::vector<Tick>& y_ticks() const { return yticks_; }
  double x_min() const { return xr_[0]; }
  double x_max() const { return xr_[1]; }
  double y_min() const { return yr_[0]; }
  double y_max() const { return yr_[1]; }
  Rect legend_box() const { return legend_box_; }
  bool legend_outside() const { return legend_outside_; }

 private:
  friend class Figure;
  enum class Kind {
    kLine,
    kScatter,
    kErrorBars,
    kBand,
    kHLine,
    kVLine,
    kCells,
    kText,
    kLegendOnly,
    kPatch
  };
  struct Series {
    Series(Kind k, std::vector<double> x_ = {}, std::vector<double> y_ = {},
           std::vector<double> a_ = {}, std::vector<double> b_ = {}, Style s = {}, Color f = {},
           std::string l = {})
        : kind(k),
          x(std::move(x_)),
          y(std::move(y_)),
          a(std::move(a_)),
          b(std::move(b_)),
          style(s),
          fill(f),
          label(std::move(l)) {}
    Kind kind;
    std::vector<double> x, y, a, b;
    Style style;
    Color fill;
    std::string label;
    std::vector<Color> colors;
    HAlign h = HAlign::kLeft;
    VAlign v = VAlign::kCenter;
    Vec2 offset_pt;
    std::vector<TextPlace> places;  // text_at_best's choices; the chosen one is in x, y, h, v
    std::vector<bool> ok;           // per point, after validation
  };
  struct Bar {
    bool on = false;
    Colormap map = Colormap::kViridis;
    double min = 0, max = 1;
    std::string label;
  };

  Axis x_, y_;
  std::string title_, tag_;
  LegendPlace legend_ = LegendPlace::kBest;
  bool hidden_ = false;
  std::vector<Series> series_;
  Bar bar_;
  // Layout results.
  Rect area_;
  double xr_[2] = {0, 1}, yr_[2] = {0, 1};
  std::vector<Tick> xticks_, yticks_, bar_ticks_;
  Rect legend_box_;
  bool legend_outside_ = false;
};

struct FigureStyle {
  FontFamily font = FontFamily::kSerif;
  double label_pt = 11;
  double tick_pt = 9.5;
  double legend_pt = 9;
  double frame_pt = 0.9;
};

class Figure {
 public:
  // scale <= 0 picks points-to-pixels from the size: 1 pt = 1 px at 480 px per panel row
  // height... see scale(). Throws RenderError for bad sizes or grids.
  Figure(int width, int height, int rows = 1, int cols = 1, double scale = 0);

  Panel& panel(int row = 0, int col = 0);
  Figure& title(std::string t) {
    title_ = std::move(t);
    return *this;
  }
  FigureStyle& style() { return style_; }
  double scale() const { return scale_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Validates data, fixes ranges and ticks, places plot areas. Idempotent.
  void layout();
  void draw(Canvas& canvas);  // layout() + drawing
  Image render();             // draw() + rasterise
  const RenderStats& stats() const { return stats_; }
  // What the last draw() put where (data marks, text, legends), for overlap checks.
  const LayoutBoxes& boxes() const { return boxes_; }

 private:
  void validate(Panel& p);
  void place_areas();
  bool place_legends();
  void place_texts();
  std::vector<MarkBox> panel_marks(const Panel& p) const;
  std::vector<Rect> panel_text_boxes(const Panel& p) const;
  Rect text(Canvas& c, Vec2 pos, const std::string& markup, const TextStyle& style);
  void draw_panel(Canvas& c, Panel& p);
  void draw_legend(Canvas& c, Panel& p);
  void draw_colorbar(Canvas& c, Panel& p);
  Rect legend_size(const Panel& p) const;
  double px(double pt) const { return pt * scale_; }

  int width_, height_, rows_, cols_;
  double scale_;
  std::string title_;
  FigureStyle style_;
  std::vector<Panel> panels_;
  RenderStats stats_;
  LayoutBoxes boxes_;
};

}  // namespace washboard::render
