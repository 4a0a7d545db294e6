// The quasi-static solver's work estimated from the road at t = 0 (sim/cost.h
// quasi_static_work, sim/solver.h quasi_static_start) against the steps it takes.
#include "catch.h"

#include <cmath>
#include <string>

#include "sim/cost.h"
#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

struct Road {
  std::string name;
  ws::Road road;
  double duration_s;
};

ws::Road rough(char iso_class, double length_m, std::uint64_t seed) {
  ws::Road road;
  road.initial = ws::RoadInitial::kRandom;
  road.length_m = length_m;
  road.roughness.gd_n0_m3 = 16e-6 * std::pow(4.0, iso_class - 'A');  // the class's centre
  road.roughness.seed = seed;
  return road;
}

}  // namespace

TEST_CASE("quasi-static cost: the estimate from the road at t = 0 bounds the steps taken",
          "[sim][cost]") {
  // Measured (steps, estimate): the paper's sine 1 h 168, 967; class B 10 m 600 s 939, 1115;
  // class C 20 m 20 s 412, 861; class B 20 m 1 h 1284, 3081; class C 20 m 600 s 995, 4665.
  ws::Road paper;
  ws::Road band = rough('B', 10.0, 4);
  band.n_min_cycles_per_m = 0.5;
  band.n_max_cycles_per_m = 3.0;
  const std::vector<Road> roads = {
      {"paper sine, 1 h", paper, 3600},
      {"class B, 10 m, 0.5-3 /m, 600 s", band, 600},
      {"class C, 20 m, 20 s", rough('C', 20.0, 1), 20},
      {"class B, 20 m, 1 h", rough('B', 20.0, 7), 3600},
      {"class C, 20 m, 600 s", rough('C', 20.0, 1), 600},
  };
  for (const Road& r : roads) {
    ws::SolverOptions options;
    options.method = ws::Method::kQuasiStatic;
    options.duration_s = r.duration_s;
    options.outputs = 6;
    const ws::Case c{"cost", 1.0, 2e4, {}};
    const ws::VehicleClass car{"", {}, c.damping_kg_s, 1.0, {}};
    const ws::QuasiStaticStart start = ws::quasi_static_start({car}, r.road, options, c);
    const ws::QuasiStaticWork w = ws::quasi_static_work(start, options, 0, 1);
    const ws::CaseResult result = ws::run_case({}, r.road, {}, options, c);
    const double measured = static_cast<double>(result.stats.steps);
    INFO(r.name << ": " << start.cells << " cells, stiffness " << start.stiffness_per_s
                << " /s, settlement " << start.settlement_rate_m_s << " m/s, max height "
                << start.max_height_m << " m, slope " << start.max_slope << ", rosenbrock "
                << start.rosenbrock_available << ": estimated " << w.steps << " steps, measured "
                << measured << " (" << result.stats.wall_s << " s)");
    // An upper bound, and not a wild one: measured 1.2x (class B, 10 m) to 5.8x (the paper's
    // sine, which the Rosenbrock integrator takes over) below it. Class D and rougher are
    // outside the model (app::check_road_start) and not run.
    CHECK(w.steps >= measured);
    CHECK(w.steps <= 8 * measured);
    CHECK(w.cell_evaluations == Approx(6 * w.steps * start.cells));
  }
}

TEST_CASE("quasi-static cost: a stiff run on a grid no integrator takes over is without end",
          "[sim][cost]") {
  ws::SolverOptions options;
  options.method = ws::Method::kQuasiStatic;
  ws::QuasiStaticStart start;
  start.cells = 5120;
  start.max_height_m = 0.01;
  start.settlement_rate_m_s = 1e-3;
  start.stiffness_per_s = 1e3;
  const ws::QuasiStaticWork stiff = ws::quasi_static_work(start, options, 2, 1);
  CHECK(stiff.stiffness_bound);
  // 3600 s x 1000 /s / 3.3, the outputs and the transient 200 ln(1 + 3600 / 10).
  CHECK(stiff.steps == Approx(3600 * 1e3 / 3.3 + 62 + 200 * std::log1p(360.0)));
  start.rosenbrock_available = true;  // handed over: the transient and the events only
  const ws::QuasiStaticWork handed = ws::quasi_static_work(start, options, 2, 1);
  CHECK_FALSE(handed.stiffness_bound);
  CHECK(handed.steps == Approx(62 + 200 * std::log1p(360.0)));
  CHECK(ws::quasi_static_work(start, options, 2, 3).cell_evaluations ==
        Approx(3 * handed.cell_evaluations));
  start.stiffness_per_s = NAN;  // the law overflowing at the road's heights
  CHECK(std::isinf(ws::quasi_static_work(start, options, 2, 1).steps));
}
