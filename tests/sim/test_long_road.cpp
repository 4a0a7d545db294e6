// A road of several wavelengths (Road::length_m, sim/grid.h road_wavelengths): the paper's
// one-wavelength loop repeated, with the same cell size.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/solver.h"

namespace ws = washboard::sim;

TEST_CASE("road_wavelengths: whole wavelengths only", "[sim][long_road]") {
  ws::Road road;
  CHECK(ws::road_wavelengths(road, 1.0) == 1);  // 0: one wavelength, the paper's loop
  road.length_m = 20.0;
  CHECK(ws::road_wavelengths(road, 1.0) == 20);
  CHECK(ws::road_wavelengths(road, 0.8) == 25);
  CHECK(ws::road_wavelengths(road, 3.0) == 0);   // 6.67 wavelengths: the sine would not close
  CHECK(ws::road_wavelengths(road, 40.0) == 0);  // shorter than one wavelength
  // The cell size is the one-wavelength grid's: 20 x 104 cells at 1 m.
  CHECK(ws::road_cells({}, road, {}, 1.0) == 20 * 104);
}

TEST_CASE("a sine on a road of n wavelengths gives the one-wavelength run's G(t), both solvers",
          "[sim][long_road]") {
  for (const ws::Method method : {ws::Method::kQuasiStatic, ws::Method::kMacCormack}) {
    INFO(ws::to_string(method));
    ws::SolverOptions options;
    options.method = method;
    // MacCormack over a short time: the comparison is of the scheme, not of the hour.
    options.duration_s = method == ws::Method::kMacCormack ? 20.0 : 3600.0;
    options.outputs = 20;
    const ws::Case c{"long", 1.0, 2.0e4, {options.duration_s}};
    ws::Road one, three;
    three.length_m = 3.0;
    const ws::CaseResult a = ws::run_case({}, one, {}, options, c);
    const ws::CaseResult b = ws::run_case({}, three, {}, options, c);
    REQUIRE(a.amplitude_m.size() == b.amplitude_m.size());
    double worst = 0;
    for (std::size_t k = 0; k < a.amplitude_m.size(); ++k) {
      worst = std::max(worst, std::fabs(b.amplitude_m[k] / a.amplitude_m[k] - 1));
    }
    // MacCormack: rounding only, the same cells and steps. Quasi-static: its adaptive steps
    // follow the rounding (below), and its outputs are interpolated between them, so the two
    // runs differ by the integrator's error between two step sequences: 3e-9 measured, far
    // below its tolerance (rtol 1e-6); 1e-9 while its steps were cut at every output.
    CHECK(worst < (method == ws::Method::kMacCormack ? 1e-9 : 1e-8));
    if (method == ws::Method::kMacCormack) CHECK(b.amplitude_m == a.amplitude_m);
    CHECK(b.phase == a.phase);
    if (method == ws::Method::kMacCormack) {
      CHECK(b.stats.cell_updates == 3 * a.stats.cell_updates);  // the same steps
    } else {
      // Three times the cells a step. The adaptive steps follow the rounding through the
      // start-up transient, whose rejections at the kink of max(0, F) amplify it: measured
      // 155 and 158 steps (163 and 166 while the Rosenbrock steps were cut at the outputs;
      // DP5 alone, before the Rosenbrock handover: 930 on one wavelength and on 3, but 931
      // on 2 and 926 on 5).
      CHECK(b.stats.cell_updates == 3 * b.stats.steps * (a.stats.cell_updates / a.stats.steps));
      CHECK(std::abs(b.stats.steps - a.stats.steps) <= a.stats.steps / 20);
    }
    // The snapshot spans the whole road, three periods of the one-wavelength profile.
    REQUIRE(b.snapshots.size() == 1);
    const std::vector<double>& H = b.snapshots[0].H_m;
    const std::size_t n = a.snapshots[0].H_m.size();
    REQUIRE(H.size() == 3 * n);
    CHECK(b.snapshots[0].x_m.back() == Approx(3.0 * (3 * n - 1) / (3 * n)));
    // MacCormack does each cell's arithmetic of the one-wavelength run: the same bits. The
    // quasi-static FFTs of 3N and N points round differently, and the adaptive steps follow
    // within its error control (rtol 1e-6 of max|H|, here 10 mm): up to 1.1e-8 m apart after
    // 1 h (measured), allowed 5 x rtol x h0.
    const double margin = method == ws::Method::kMacCormack ? 0.0 : 5e-8;
    for (std::size_t j = 0; j < n; ++j) {
      CHECK(H[j + n] == Approx(a.snapshots[0].H_m[j]).margin(margin).epsilon(0));
      CHECK(H[j + 2 * n] == Approx(a.snapshots[0].H_m[j]).margin(margin).epsilon(0));
    }
  }
}
