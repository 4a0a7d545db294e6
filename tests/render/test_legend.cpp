// Legend placement and the figures' layout boxes: a kBest legend covers no data mark and no
// label, goes outside the axes when every inside place would, and a pinned one stays put;
// across every sample figure no legend or text label overlaps a data mark or another label.

#include "catch.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/figure.h"
#include "render/figures.h"
#include "render_samples/render_samples.h"

using namespace washboard::render;

namespace {

// A cluster of points and a short line in the corner (fx, fy) of the unit square (fy = 1
// the top), so that the data fill that corner.
void fill_corner(Panel& p, double fx, double fy, int i) {
  std::vector<double> x, y;
  for (int k = 0; k < 30; ++k) {
    x.push_back(std::abs(fx - 0.02 * (k % 6) - 0.01));
    y.push_back(std::abs(fy - 0.03 * (k / 6) - 0.01));
  }
  p.scatter(x, y, {categorical(i), LineStyle::kNone, 1, Marker::kSquare, 6},
            "cluster " + std::to_string(i));
  p.line({std::abs(fx - 0.3), std::abs(fx - 0.02)}, {std::abs(fy - 0.02), std::abs(fy - 0.3)},
         {categorical(i), LineStyle::kSolid, 1.5});
}

Figure three_corners(LegendPlace place) {
  Figure fig(800, 600);
  Panel& p = fig.panel();
  // y from -0.1: ticks at both axes' zero would meet in the corner.
  p.x_axis({"x", AxisScale::kLinear, 0, 1}).y_axis({"y", AxisScale::kLinear, -0.1, 1});
  fill_corner(p, 1, 1, 0);  // upper right
  fill_corner(p, 0, 1, 1);  // upper left
  fill_corner(p, 0, 0, 2);  // lower left
  p.legend(place);
  return fig;
}

bool near_white(const std::uint8_t* px) {
  return px[0] >= 250 && px[1] >= 250 && px[2] >= 250;
}

// Every overlap the figure's own layout boxes show, one line each.
std::string overlap_text(const LayoutBoxes& b) {
  std::string out;
  for (const std::string& line : washboard::render::overlaps(b)) out += line + "\n";
  return out;
}

LayoutBoxes boxes_of(Figure& fig) {
  Canvas c(fig.width(), fig.height());
  fig.draw(c);
  return fig.boxes();
}

// The road spectra as the report draws them (Fig. 12): four spiky curves over most of the
// panel and a dashed mark, so that every inside place covers a curve.
Figure spectra_like() {
  LinesPanel p;
  const double t[] = {0, 2.5, 5, 10};
  for (int k = 0; k < 4; ++k) {
    XYSeries s{"t = " + std::to_string(int(t[k])) + " min", {}, {}};
    for (int i = 0; i < 14; ++i) {
      const double n = 0.4 * std::pow(2.8 / 0.4, i / 13.0);
      const double spike = (i == 5 || i == 12) ? 40.0 * (k > 0 ? 1 : 0.03) : 1.0;
      s.x.push_back(n);
      s.y.push_back(1e-6 * spike * std::pow(n, -2.0 + 0.4 * k) * (1 + 0.6 * std::sin(3 * i + k)));
    }
    p.lines.push_back(s);
  }
  p.marks.push_back({1.3, "1/\\lambda* (linear theory)"});
  p.log_x = p.log_y = true;
  p.x_label = "n [cycles/m]";
  p.y_label = "G_d(n) [m^3]";
  return panels_figure({p}, {1200, 900});
}

}  // namespace

TEST_CASE("legend: with data in three corners it takes the fourth, over no data pixel",
          "[render][legend]") {
  Figure fig = three_corners(LegendPlace::kBest);
  const Image with = fig.render();
  const Rect box = fig.panel().legend_box();
  const Rect a = fig.panel().plot_area();
  REQUIRE(box.width() > 20);
  REQUIRE(box.height() > 20);
  CHECK_FALSE(fig.panel().legend_outside());
  // The empty corner is the lower right.
  CHECK(box.x0 > (a.x0 + a.x1) / 2);
  CHECK(box.y0 > (a.y0 + a.y1) / 2);
  CHECK(box.x1 < a.x1);
  CHECK(box.y1 < a.y1);
  CHECK(overlap_text(fig.boxes()) == "");

  // The same panel without its legend: every pixel under the box is background.
  Figure bare = three_corners(LegendPlace::kNone);
  const Image without = bare.render();
  REQUIRE(bare.panel().plot_area().x0 == a.x0);
  REQUIRE(bare.panel().plot_area().x1 == a.x1);
  long data_pixels = 0, legend_pixels = 0;
  // Pixels with their centre under the box (the frame's ticks end just outside it).
  for (int y = int(std::ceil(box.y0 - 0.5)); y + 0.5 <= box.y1; ++y)
    for (int x = int(std::ceil(box.x0 - 0.5)); x + 0.5 <= box.x1; ++x) {
      data_pixels += !near_white(without.pixel(x, y));
      legend_pixels += !near_white(with.pixel(x, y));
    }
  CHECK(data_pixels == 0);
  CHECK(legend_pixels > 100);  // the legend was drawn there

  // Pinned, it stays in its corner, over the data.
  Figure pinned = three_corners(LegendPlace::kUpperLeft);
  pinned.layout();
  const Rect p = pinned.panel().legend_box();
  CHECK(p.x0 < (a.x0 + a.x1) / 2);
  CHECK(p.y1 < (a.y0 + a.y1) / 2);
  CHECK_FALSE(pinned.panel().legend_outside());
  CHECK_FALSE(overlap_text(boxes_of(pinned)).empty());
}

TEST_CASE("legend: goes right of the axes, the panel narrower, when every inside place is taken",
          "[render][legend]") {
  Figure fig(800, 600);
  Panel& p = fig.panel();
  // y from -0.1: ticks at both axes' zero would meet in the corner.
  p.x_axis({"x", AxisScale::kLinear, 0, 1}).y_axis({"y", AxisScale::kLinear, -0.1, 1});
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) x.push_back(i / 40.0), y.push_back(j / 40.0);
  p.scatter(x, y, {categorical(0), LineStyle::kNone, 1, Marker::kCircle, 3}, "grid");
  Figure inside = fig;
  inside.panel().legend(LegendPlace::kUpperRight);
  inside.layout();
  const LayoutBoxes b = boxes_of(fig);
  const Rect box = fig.panel().legend_box(), a = fig.panel().plot_area();
  CHECK(fig.panel().legend_outside());
  CHECK(box.x0 > a.x1);
  CHECK(box.x1 <= fig.width());
  CHECK(a.x1 < inside.panel().plot_area().x1 - box.width());  // narrower by the legend
  CHECK(b.legends.size() == 1);
  CHECK(overlap_text(b) == "");
  // Laying out again changes nothing.
  fig.layout();
  CHECK(fig.panel().legend_box().x0 == box.x0);
  CHECK(fig.panel().plot_area().x1 == a.x1);
}

TEST_CASE("legend: outside it takes the grid's spare cell to its right and keeps its column",
          "[render][legend]") {
  // Two rows by two columns, the last cell spare: the lower left panel's data fill it, so its
  // legend goes outside, into the spare cell, and the panel above keeps its width.
  Figure fig(1000, 700, 2, 2);
  for (int r = 0; r < 2; ++r) {
    Panel& p = fig.panel(r, 0);
    p.x_axis({"x", AxisScale::kLinear, 0, 1}).y_axis({"y", AxisScale::kLinear, -0.1, 1});
  }
  fig.panel(0, 0).line({0, 0.3}, {0, 0.2}, {categorical(0)}, "short");
  std::vector<double> x, y;
  for (int i = 0; i <= 30; ++i)
    for (int j = 0; j <= 30; ++j) x.push_back(i / 30.0), y.push_back(j / 30.0);
  fig.panel(1, 0).scatter(x, y, {categorical(1), LineStyle::kNone, 1, Marker::kCircle, 3}, "grid");
  fig.panel(0, 1).line({0, 1}, {0, 1}, {categorical(2)}, "diagonal");
  fig.panel(1, 1).hide();
  const LayoutBoxes b = boxes_of(fig);
  const Panel& low = fig.panel(1, 0);
  const Rect box = low.legend_box(), a = low.plot_area();
  CHECK(low.legend_outside());
  CHECK_FALSE(fig.panel(0, 0).legend_outside());
  CHECK(box.x0 > a.x1);
  CHECK(box.x0 > fig.width() / 2.0 - 60);  // in the spare cell's half, or at its edge
  CHECK(box.x1 <= fig.width());
  CHECK(a.x1 == fig.panel(0, 0).plot_area().x1);  // the column keeps its width
  CHECK(a.x1 > fig.width() / 2.0 - 40);
  CHECK(overlap_text(b) == "");
}

TEST_CASE("legend: a line crossing a candidate counts though none of its points is in it",
          "[render][legend]") {
  Figure fig(800, 600);
  Panel& p = fig.panel();
  // y from -0.1: ticks at both axes' zero would meet in the corner.
  p.x_axis({"x", AxisScale::kLinear, 0, 1}).y_axis({"y", AxisScale::kLinear, -0.1, 1});
  // One straight segment through the upper right and upper left corners' candidates, its
  // two points outside both.
  p.line({-0.2, 1.2}, {0.93, 0.93}, {colors::black, LineStyle::kSolid, 1.5}, "across the top");
  fig.layout();
  const Rect box = fig.panel().legend_box(), a = fig.panel().plot_area();
  CHECK_FALSE(fig.panel().legend_outside());
  CHECK(box.y0 > a.y0 + 0.2 * a.height());  // not in the top row
  CHECK(overlap_text(boxes_of(fig)) == "");
}

TEST_CASE("layout boxes: no legend or label of any sample figure covers data or a label",
          "[render][legend]") {
  for (const FigureSize& size : {FigureSize{800, 600, 0}, FigureSize{1600, 1200, 0},
                                 FigureSize{1200, 900, 0}, FigureSize{1400, 1050, 0}}) {
    for (SampleFigure& s : sample_figures(size)) {
      INFO(s.name << " at " << size.width << " x " << size.height);
      const LayoutBoxes b = boxes_of(s.figure);
      CHECK(b.labels.size() >= 4);  // ticks and axis labels at least
      CHECK(overlap_text(b) == "");
    }
  }
  Figure spectra = spectra_like();
  const LayoutBoxes b = boxes_of(spectra);
  CHECK(b.legends.size() == 1);
  CHECK(overlap_text(b) == "");
}
