// A run's plan and sim's check of its inputs (sim/run_plan.h): the numbers the budget reads
// are the numbers the run marches with, and inputs outside their documented ranges are
// refused by sim itself, with the configuration's wording.
#include "catch.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/case_json.h"
#include "sim/cost.h"
#include "sim/detail/model.h"
#include "sim/run_plan.h"
#include "sim/solver.h"
#include "sim/stability.h"

namespace ws = washboard::sim;
namespace d = washboard::sim::detail;

namespace {

std::vector<ws::VehicleClass> one(const ws::Vehicle& v = {}, double damping_kg_s = 2e4) {
  return std::vector<ws::VehicleClass>(1, ws::VehicleClass{"", v, damping_kg_s, 1.0, {}});
}

ws::Case paper_case(double wavelength_m = 1.0, double damping_kg_s = 2e4) {
  return {"plan", wavelength_m, damping_kg_s, {}};
}

}  // namespace

TEST_CASE("run plan: the paper's default case", "[sim][plan]") {
  const ws::SolverOptions options;
  const ws::RunPlan p = ws::plan_run(ws::Vehicle{}, ws::Road{}, options, paper_case());
  // 64 cells per resonance wavelength 2 pi 10 / 100 = 0.628 m: 102 on 1 m, up to 104.
  CHECK(p.cells == 104);
  CHECK(p.cells_per_wavelength == 104);
  CHECK(p.wavelengths == 1);
  CHECK(p.road_length_m == 1.0);
  CHECK(p.classes == 1);
  // Units v / omega0 = 0.1 m, 1 / omega0 = 0.01 s, g / omega0^2 = 0.98 mm.
  CHECK(p.length_unit_m == Approx(0.1).epsilon(1e-15));
  CHECK(p.time_unit_s == Approx(0.01).epsilon(1e-15));
  CHECK(p.height_unit_m == Approx(9.80665e-4).epsilon(1e-15));
  CHECK(p.dx == Approx(10.0 / 104).epsilon(1e-14));
  CHECK(p.dt_max == 0.5 * p.dx);
  REQUIRE(p.steps_known);
  // 3600 s x 10 m/s x 104 cells / (0.5 x 1 m), plus one per output.
  CHECK(p.steps == 7488000 + 60);
  CHECK(p.cell_updates == p.steps * 104);
  // 20 working arrays of 104 doubles, 3 series of 61 values of 48 bytes: no spectra.
  CHECK_FALSE(p.keep_spectra);
  CHECK(p.memory_bytes == 8 * 20 * 104 + 3 * 61 * 48);
  CHECK_FALSE(p.courant_limit.has_value());
}

TEST_CASE("run plan: the model marches the plan's grid and step, and takes its steps",
          "[sim][plan]") {
  for (const ws::Method method : {ws::Method::kMacCormack, ws::Method::kHeunCentral}) {
    ws::SolverOptions options;
    options.method = method;
    options.duration_s = method == ws::Method::kHeunCentral ? 2 : 36;
    options.outputs = 6;
    options.cells = 48;
    ws::Case c{"agree", 0.7, 2e4, {0.0, 1.3}};
    const ws::RunPlan p = ws::plan_run(one(), ws::Road{}, options, c);
    const d::Model m = d::make_model(one(), ws::Road{}, options, c);
    CHECK(m.cells == p.cells);
    CHECK(m.dx == p.dx);
    CHECK(m.dt_max == p.dt_max);
    CHECK(m.road_length_m == p.road_length_m);
    const d::Recorder recorder(m, options, c);
    const long long exact = ws::explicit_steps(p, recorder.event_times());
    // The plan's count bounds the solver's, tight to the output and snapshot times.
    CHECK(exact <= p.steps);
    CHECK(exact >= p.steps - options.outputs - 2);
    ws::CaseResult r;
    try {
      r = ws::run_case({}, {}, {}, options, c);
    } catch (const ws::SolverError&) {
      continue;  // heun-central may blow up: the plan still held, above
    }
    CHECK(r.stats.steps == exact);
    CHECK(r.stats.cell_updates == exact * p.cells);
    const nlohmann::json j = ws::case_to_json({}, {}, {}, options, c, r);
    CHECK(j["parameters"]["cells"].get<int>() == p.cells);
    CHECK(j["parameters"]["road_length_m"].get<double>() == p.road_length_m);
  }
}

TEST_CASE("run plan: a sine road of several wavelengths repeats the one wavelength's grid",
          "[sim][plan]") {
  ws::Road road;
  road.length_m = 3.0;
  const ws::RunPlan p = ws::plan_run(ws::Vehicle{}, road, {}, paper_case());
  CHECK(p.wavelengths == 3);
  CHECK(p.cells_per_wavelength == 104);
  CHECK(p.cells == 3 * 104);
  CHECK(p.road_length_m == 3.0);
  CHECK(p.keep_spectra);
  // The step count is the one-wavelength run's step over three times the cells.
  const ws::RunPlan single = ws::plan_run(ws::Vehicle{}, ws::Road{}, {}, paper_case());
  CHECK(p.steps == single.steps);
  CHECK(p.cell_updates == 3 * single.cell_updates);
}

TEST_CASE("run plan: a mixture's step is its fastest class's, its updates every class's",
          "[sim][plan]") {
  std::vector<ws::VehicleClass> traffic = one();
  traffic.front().share = 0.5;
  ws::Vehicle van;
  van.speed_m_s = 20;
  van.omega0_rad_s = 80;
  traffic.push_back({"van", van, 1e5, 0.5, {}});
  ws::SolverOptions options;
  options.duration_s = 10;
  options.outputs = 4;
  const ws::RunPlan p = ws::plan_run(traffic, ws::Road{}, options, paper_case(), true);
  CHECK(p.classes == 2);
  CHECK(p.fastest_speed_ratio == 2.0);
  CHECK(p.dt_max == options.courant * p.dx / 2);
  // The grid resolves the van's resonance 2 pi 20 / 80 = 1.57 m: the car's 0.628 m is shorter.
  CHECK(p.cells == 104);
  CHECK(p.envelope.speed_m_s == 20);
  CHECK(p.cell_updates == p.steps * p.cells * 2);
  // The Courant limit at the least damped class, as the budget has always taken it.
  REQUIRE(p.courant_limit.has_value());
  CHECK(p.least_damping_kg_s == 2e4);
  CHECK(*p.courant_limit == std::min(ws::maccormack_courant_limit(p.envelope, p.cells, 1.0, 2e4),
                                     ws::maccormack_courant_limit(p.envelope, p.cells, 1.0, 1e5)));
  const d::Model m = d::make_model(traffic, ws::Road{}, options, paper_case());
  CHECK(m.dt_max == p.dt_max);
  const ws::CaseResult r = ws::run_traffic(traffic, ws::Road{}, options, paper_case());
  const d::Recorder recorder(m, options, paper_case());
  CHECK(r.stats.steps == ws::explicit_steps(p, recorder.event_times()));
  CHECK(r.stats.cell_updates == r.stats.steps * p.cells * 2);
}

TEST_CASE("run plan: MacCormack's Courant limit on request, on the plan's grid", "[sim][plan]") {
  ws::SolverOptions paper;
  paper.grid = ws::Grid::kPerWavelength;
  // Measured (1 h runs): fig9 stable at 0.84, blows up at 0.845 (sim/stability.h).
  const ws::RunPlan p = ws::plan_run(ws::Vehicle{}, ws::Road{}, paper, paper_case(), true);
  REQUIRE(p.courant_limit.has_value());
  CHECK(*p.courant_limit > 0.840);
  CHECK(*p.courant_limit < 0.845);
  // More damping, a higher limit (fig10: 0.9350).
  const ws::RunPlan damped =
      ws::plan_run(ws::Vehicle{}, ws::Road{}, paper, paper_case(1.0, 1e5), true);
  CHECK(*damped.courant_limit > 0.93);
  CHECK(*damped.courant_limit < 0.94);
  // The other methods have no such limit: 1.
  paper.method = ws::Method::kQuasiStatic;
  CHECK(*ws::plan_run(ws::Vehicle{}, ws::Road{}, paper, paper_case(), true).courant_limit == 1.0);
}

TEST_CASE("run plan: the quasi-static solver's steps are not known in advance", "[sim][plan]") {
  ws::SolverOptions options;
  options.method = ws::Method::kQuasiStatic;
  const ws::RunPlan p = ws::plan_run(ws::Vehicle{}, ws::Road{}, options, paper_case());
  CHECK_FALSE(p.steps_known);
  CHECK(p.steps == 0);
  CHECK(p.cell_updates == 0);
  CHECK(p.cells == 104);
  CHECK(p.memory_bytes > 8 * 20 * 104);
  CHECK(p.memory_bytes < 8 * 20 * 104 + 1e5);
}

TEST_CASE("invalid_reason: the defaults are valid; each range refused with its key",
          "[sim][plan][validate]") {
  const ws::Road road;
  const ws::SolverOptions options;
  const ws::Case c = paper_case();
  CHECK(ws::invalid_reason(one(), road, options, c).empty());

  const auto solver = [&](auto change) {
    ws::SolverOptions o;
    change(o);
    return ws::invalid_reason(one(), road, o, c);
  };
  CHECK(solver([](ws::SolverOptions& o) { o.courant = 1.5; }) ==
        "solver.courant must be in (0, 1] (got 1.5)");
  CHECK(solver([](ws::SolverOptions& o) { o.courant = 0; }) ==
        "solver.courant must be in (0, 1] (got 0)");
  CHECK(solver([](ws::SolverOptions& o) { o.courant = 1; }).empty());
  CHECK(solver([](ws::SolverOptions& o) { o.cells = 7; }) == "solver.cells must be >= 8 (got 7)");
  CHECK(solver([](ws::SolverOptions& o) { o.cells = 8; }).empty());
  CHECK(solver([](ws::SolverOptions& o) { o.resonance_cells = 4; }) ==
        "solver.resonance_cells must be >= 8 (got 4)");
  CHECK(solver([](ws::SolverOptions& o) { o.outputs = 1; }) ==
        "solver.outputs must be >= 2 (got 1)");
  CHECK(solver([](ws::SolverOptions& o) { o.duration_s = -1; }) ==
        "solver.duration_s must be > 0 (got -1)");
  CHECK(solver([](ws::SolverOptions& o) { o.duration_s = HUGE_VAL; }) ==
        "solver.duration_s must be finite (got inf)");
  CHECK(solver([](ws::SolverOptions& o) { o.rtol = 0; }) == "solver.rtol must be > 0 (got 0)");

  ws::Vehicle light;
  light.mass_kg = 0;
  CHECK(ws::invalid_reason(one(light), road, options, c) == "vehicle.mass_kg must be > 0 (got 0)");
  ws::Vehicle lost;
  lost.speed_m_s = std::numeric_limits<double>::quiet_NaN();
  CHECK(ws::invalid_reason(one(lost), road, options, c) ==
        "vehicle.speed_m_s must be > 0 (got nan)");
  CHECK(ws::invalid_reason(one({}, -1), road, options, c) == "damping_kg_s must be >= 0 (got -1)");
  CHECK(ws::invalid_reason(one({}, 0), road, options, c).empty());
  CHECK(ws::invalid_reason(one(), road, options, paper_case(0)) ==
        "case \"plan\": wavelength_m must be > 0 (got 0)");
}

TEST_CASE("invalid_reason: roads, snapshots and methods", "[sim][plan][validate]") {
  const ws::SolverOptions options;
  ws::Road long_road;
  long_road.length_m = 2.5;
  CHECK(ws::invalid_reason(one(), long_road, options, paper_case()) ==
        "case \"plan\": road.length_m = 2.5 m is not a whole number (1 to 10^6) of its "
        "wavelength 1 m: the initial sine must close on the loop");
  long_road.length_m = 3;
  CHECK(ws::invalid_reason(one(), long_road, options, paper_case()).empty());

  ws::Road random;
  random.initial = ws::RoadInitial::kRandom;
  CHECK(ws::invalid_reason(one(), random, options, paper_case(0)) ==
        "road.length_m must be > 0 (got 0)");
  random.length_m = 20;
  CHECK(ws::invalid_reason(one(), random, options, paper_case(0)).empty());
  random.n_min_cycles_per_m = 5;
  CHECK(ws::invalid_reason(one(), random, options, paper_case(0)) ==
        "road.n_min_cycles_per_m = 5 must be below road.n_max_cycles_per_m = 4");
  random.n_min_cycles_per_m = 0;
  random.n_max_cycles_per_m = 0.01;  // below the loop's fundamental 0.05 cycles/m
  CHECK(ws::invalid_reason(one(), random, options, paper_case(0)).find("holds no harmonic") !=
        std::string::npos);

  ws::Case late = paper_case();
  late.snapshots_s = {0, 3600.5};
  CHECK(ws::invalid_reason(one(), {}, options, late) ==
        "case 'plan': snapshot time 3600.5 s lies outside the run [0, 3600] s");

  ws::SolverOptions quasi = options;
  quasi.method = ws::Method::kQuasiStatic;
  ws::Vehicle unilateral;
  unilateral.contact = ws::Contact::kUnilateral;
  CHECK(ws::invalid_reason(one(unilateral), {}, quasi, paper_case()) ==
        "unilateral contact runs with maccormack or characteristics, not quasi-static");
  CHECK(ws::invalid_reason({}, {}, options, paper_case()) ==
        "a traffic needs at least one vehicle class");
  std::vector<ws::VehicleClass> two = one();
  two.push_back(two.front());
  ws::SolverOptions heun = options;
  heun.method = ws::Method::kHeunCentral;
  CHECK(ws::invalid_reason(two, {}, heun, paper_case()) ==
        "heun-central runs one vehicle class, not a mixed traffic");
  two.back().share = 1.5;
  CHECK(ws::invalid_reason(two, {}, options, paper_case()) ==
        "vehicle \"\": vehicle.share must be in [0, 1] (got 1.5)");
}

TEST_CASE("invalid_reason: a library caller of the solvers gets the check",
          "[sim][plan][validate]") {
  ws::SolverOptions options;
  options.courant = 1.6;
  options.duration_s = 1;
  try {
    ws::run_case({}, {}, {}, options, paper_case());
    FAIL("a Courant number of 1.6 ran");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "solver.courant must be in (0, 1] (got 1.6)");
  }
  options.courant = 0.5;
  options.cells = 4;
  CHECK_THROWS_AS(ws::quasi_static_start(one(), {}, options, paper_case()), std::invalid_argument);
}

TEST_CASE("range_refusal: the configuration's wording of each range", "[sim][plan][validate]") {
  CHECK(ws::range_refusal("k", 1, ws::kPositive).empty());
  CHECK(ws::range_refusal("k", 0, ws::kPositive) == "k must be > 0 (got 0)");
  CHECK(ws::range_refusal("k", 0, ws::kNonNegative).empty());
  CHECK(ws::range_refusal("k", -0.25, ws::kNonNegative) == "k must be >= 0 (got -0.25)");
  CHECK(ws::range_refusal("k", 1, ws::kCourantRange).empty());
  CHECK(ws::range_refusal("k", 1.0000001, ws::kCourantRange) ==
        "k must be in (0, 1] (got 1.0000001)");
  CHECK(ws::range_refusal("k", -HUGE_VAL, ws::kNonNegative) == "k must be finite (got -inf)");
}
