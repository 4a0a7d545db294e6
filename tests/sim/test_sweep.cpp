#include "sim/sweep.h"

#include "catch.h"

#include "sim/detail/maccormack_batch.h"

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace washboard::sim;
namespace fs = std::filesystem;

namespace {

SweepInputs small_sweep() {
  SweepInputs in;
  in.solver.method = Method::kQuasiStatic;
  in.solver.duration_s = 600;
  in.solver.outputs = 10;
  in.axes = {{"wavelength_m", {0.5, 1.0, 1.5}}, {"damping_kg_s", {2e4, 1e5}}};
  return in;
}

}  // namespace

TEST_CASE("sweep: cells are in row-major order, the last axis fastest", "[sweep]") {
  const SweepInputs in = small_sweep();
  REQUIRE(sweep_size(in) == 6);
  CellInputs cell;
  cell_inputs(in, 1, cell);
  CHECK(cell.values == std::vector<double>{0.5, 1e5});
  CHECK(cell.c.wavelength_m == 0.5);
  CHECK(cell.c.damping_kg_s == 1e5);
  cell_inputs(in, 4, cell);
  CHECK(cell.values == std::vector<double>{1.5, 2e4});
}

TEST_CASE("sweep: a small sweep's cells equal single runs of the same cases", "[sweep]") {
  const SweepInputs in = small_sweep();
  SweepOptions options;
  options.jobs = 2;
  const SweepResult result = run_sweep(in, options);
  REQUIRE(result.cells.size() == 6);
  CHECK_FALSE(result.interrupted);
  CHECK(result.computed == 6);
  for (std::size_t i = 0; i < 6; ++i) {
    CellInputs cell;
    cell_inputs(in, i, cell);
    const Vehicle& v = cell.vehicle;
    const Road& r = cell.road;
    const Case& c = cell.c;
    const CaseResult single = run_case(v, r, in.law, in.solver, c);
    CHECK(result.cells[i].phase == single.phase);
    CHECK(result.cells[i].growth_ratio == single.growth_ratio);  // bit for bit
    CHECK(result.cells[i].trend_ratio == single.trend_ratio);
    CHECK(result.cells[i].final_amplitude_m == single.final_amplitude_m);
    CHECK(result.cells[i].steps == single.stats.steps);
  }
}

TEST_CASE("sweep: the paper's two cases land in their phases inside a sweep", "[sweep]") {
  SweepInputs in;
  in.solver.method = Method::kQuasiStatic;
  in.axes = {{"wavelength_m", {1.0}}, {"damping_kg_s", {2.0e4, 1.0e5}}};
  const SweepResult result = run_sweep(in, {});
  CHECK(result.cells[0].phase == Phase::kCorrugated);
  CHECK(result.cells[1].phase == Phase::kFlattened);
}

TEST_CASE("sweep: results do not depend on jobs, and the cache returns them exactly", "[sweep]") {
  const SweepInputs in = small_sweep();
  const fs::path cache = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "sweep-cache-unit";
  fs::remove_all(cache);
  SweepOptions one;
  one.jobs = 1;
  SweepOptions two;
  two.jobs = 2;
  two.cache_dir = cache.string();
  two.cache_salt = "test";
  const SweepResult a = run_sweep(in, one);
  const SweepResult b = run_sweep(in, two);
  const SweepResult c = run_sweep(in, two);
  CHECK(b.computed == 6);
  CHECK(c.cached == 6);
  CHECK(c.computed == 0);
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    CHECK(a.cells[i].growth_ratio == b.cells[i].growth_ratio);
    CHECK(a.cells[i].growth_ratio == c.cells[i].growth_ratio);
    CHECK(a.cells[i].half_amplitude_time_s == c.cells[i].half_amplitude_time_s);
    CHECK(a.cells[i].trend_ratio == c.cells[i].trend_ratio);
    CHECK(a.cells[i].phase == c.cells[i].phase);
  }
  // A different salt (program version) or solver setting is a different cell.
  two.cache_salt = "other";
  CHECK(run_sweep(in, two).computed == 6);
  // The grid rule and its counts are solver settings too (at lambda = 0.5 m both rules give
  // 64 cells, and the key still tells them apart).
  SweepInputs other = in;
  other.solver.grid = Grid::kPerWavelength;
  CHECK(run_sweep(other, two).computed == 6);
  other = in;
  other.solver.resonance_cells = 128;
  CHECK(run_sweep(other, two).computed == 6);
  CHECK(run_sweep(in, two).cached == 6);
}

TEST_CASE("sweep: a damaged cache entry is recomputed, not trusted", "[sweep]") {
  const SweepInputs in = small_sweep();
  const fs::path cache = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "sweep-cache-damaged";
  fs::remove_all(cache);
  SweepOptions options;
  options.cache_dir = cache.string();
  const SweepResult first = run_sweep(in, options);
  for (const auto& entry : fs::directory_iterator(cache)) fs::resize_file(entry.path(), 20);
  const SweepResult second = run_sweep(in, options);
  CHECK(second.computed == 6);
  CHECK(second.cells[3].growth_ratio == first.cells[3].growth_ratio);
}

TEST_CASE("sweep: a stop request finishes no new cell", "[sweep]") {
  const SweepInputs in = small_sweep();
  std::atomic<bool> stop{true};
  SweepOptions options;
  options.stop = &stop;
  const SweepResult result = run_sweep(in, options);
  CHECK(result.interrupted);
  CHECK(result.computed == 0);
}

TEST_CASE("sweep: ranks split the cells and together cover the grid", "[sweep]") {
  const SweepInputs in = small_sweep();
  SweepOptions r0, r1;
  r0.ranks = r1.ranks = 2;
  r1.rank = 1;
  const SweepResult a = run_sweep(in, r0), b = run_sweep(in, r1);
  for (std::size_t i = 0; i < 6; ++i) CHECK(a.done[i] != b.done[i]);
}

TEST_CASE("sweep: an unknown parameter is refused", "[sweep]") {
  SweepInputs in = small_sweep();
  in.axes.push_back({"gravity", {9.8}});
  CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);
}

// A short wavelength flattens within seconds (docs/model.md §2.6: lambda < 0.628 m always decays),
// far inside the first output interval of a minute: the half-amplitude time must come from
// the solver's own steps, not from interpolating between outputs (that gave 34 s here,
// against 3.13 s with 3600 outputs).
TEST_CASE("sweep: the half-amplitude time does not depend on the output spacing", "[sweep]") {
  for (const Method method : {Method::kQuasiStatic, Method::kMacCormack}) {
    SweepInputs coarse;
    coarse.solver.method = method;
    coarse.solver.duration_s = method == Method::kMacCormack ? 60 : 3600;
    coarse.solver.outputs = 4;
    coarse.axes = {{"wavelength_m", {0.4}}, {"damping_kg_s", {5e3, 1e5}}};
    SweepInputs fine = coarse;
    fine.solver.outputs = method == Method::kMacCormack ? 600 : 3600;
    const SweepResult a = run_sweep(coarse, {}), b = run_sweep(fine, {});
    for (std::size_t i = 0; i < 2; ++i) {
      INFO(to_string(method) << " cell " << i);
      REQUIRE(b.cells[i].half_amplitude_time_s > 0);
      CHECK(a.cells[i].half_amplitude_time_s < 10);
      CHECK(a.cells[i].half_amplitude_time_s ==
            Approx(b.cells[i].half_amplitude_time_s).epsilon(0.02));
      // The other outputs of a cell are the last sample (the adaptive steps, which land on
      // the outputs, differ: rtol) and its ratio to G(0) = 2 h0.
      CHECK(a.cells[i].final_amplitude_m == Approx(b.cells[i].final_amplitude_m).epsilon(1e-4));
      CHECK(a.cells[i].growth_ratio == Approx(a.cells[i].final_amplitude_m / 0.02).epsilon(1e-12));
    }
  }
}

// MacCormack cells that share a grid (one wavelength, several dampings) run as full batches
// of 8 or 4, interleaved, and the rest alone; each must still be bit for bit its own
// run_case. 8, 7 and 3 dampings: one batch of 8; a batch of 4 and 3 alone; 3 alone.
TEST_CASE("sweep: batched maccormack cells equal single runs bit for bit", "[sweep]") {
  for (const std::size_t dampings : {8u, 7u, 3u}) {
    SweepInputs in;
    in.solver.method = Method::kMacCormack;
    in.solver.duration_s = 6;
    in.solver.outputs = 12;
    std::vector<double> b;
    for (std::size_t i = 0; i < dampings; ++i) b.push_back(5e3 * std::pow(2.2, i));
    in.axes = {{"wavelength_m", {0.4, 1.3}}, {"damping_kg_s", b}};
    SweepOptions options;
    options.jobs = 2;
    const SweepResult result = run_sweep(in, options);
    REQUIRE(result.computed == 2 * dampings);
    bool halved = false;
    for (std::size_t i = 0; i < 2 * dampings; ++i) {
      INFO("dampings " << dampings << " cell " << i);
      CellInputs inputs;
      cell_inputs(in, i, inputs);
      const Vehicle& v = inputs.vehicle;
      const Road& r = inputs.road;
      const Case& c = inputs.c;
      const CaseResult single = run_case(v, r, in.law, in.solver, c);
      const SweepCell& cell = result.cells[i];
      CHECK(cell.phase == single.phase);
      CHECK(cell.growth_ratio == single.growth_ratio);
      CHECK(cell.final_amplitude_m == single.final_amplitude_m);
      CHECK(cell.half_amplitude_time_s == single.half_amplitude_time_s);
      CHECK(cell.steps == single.stats.steps);
      CHECK(cell.cell_updates == single.stats.cell_updates);
      halved = halved || single.half_amplitude_time_s > 0;
    }
    CHECK(halved);  // the watch for G/2 was exercised, not only the outputs
  }
}

// The batch kernel itself with lanes left over (6 of 8, 3 of 4), which the sweep no longer
// schedules: still each case's run_case, bit for bit.
TEST_CASE("sweep: a maccormack batch with lanes left over equals single runs", "[sweep]") {
  for (const std::size_t count : {6u, 3u}) {
    SolverOptions solver;
    solver.method = Method::kMacCormack;
    solver.duration_s = 6;
    solver.outputs = 12;
    std::vector<Case> cases;
    for (std::size_t i = 0; i < count; ++i)
      cases.push_back({"cell", 1.3, 5e3 * std::pow(3.0, i), {}});
    std::size_t failed = 0;
    const std::vector<CaseResult> batch =
        detail::run_maccormack_batch({}, {}, {}, solver, cases, failed);
    REQUIRE(batch.size() == count);
    for (std::size_t i = 0; i < count; ++i) {
      INFO("count " << count << " case " << i);
      const CaseResult single = run_case({}, {}, {}, solver, cases[i]);
      CHECK(batch[i].phase == single.phase);
      CHECK(batch[i].amplitude_m == single.amplitude_m);
      CHECK(batch[i].half_amplitude_time_s == single.half_amplitude_time_s);
      CHECK(batch[i].stats.cell_updates == single.stats.cell_updates);
    }
  }
}

TEST_CASE("sweep: a blow-up in a maccormack batch names its cell, as run_case does", "[sweep]") {
  SweepInputs in;
  in.solver.method = Method::kMacCormack;
  in.solver.courant = 1.0;  // beyond every cell's stability limit: they blow up
  in.solver.duration_s = 20;
  in.solver.outputs = 4;
  // 4 dampings: one full batch.
  in.axes = {{"wavelength_m", {1.0}}, {"damping_kg_s", {5e3, 2e4, 1e5, 2e5}}};
  SweepOptions options;
  options.jobs = 1;
  std::string message;
  try {
    run_sweep(in, options);
  } catch (const SolverError& e) {
    message = e.what();
  }
  REQUIRE_FALSE(message.empty());
  bool matched = false;
  for (std::size_t i = 0; i < 4; ++i) {
    CellInputs cell;
    cell_inputs(in, i, cell);
    const Vehicle& v = cell.vehicle;
    const Road& r = cell.road;
    const Case& c = cell.c;
    std::string single;
    try {
      run_case(v, r, in.law, in.solver, c);
    } catch (const SolverError& e) {
      single = e.what();
    }
    std::ostringstream suffix;
    suffix.precision(6);
    suffix << " (sweep cell wavelength_m = " << cell.values[0]
           << ", damping_kg_s = " << cell.values[1] << ")";
    matched = matched || message == single + suffix.str();
  }
  CHECK(matched);
  INFO(message);
}

namespace {

// A car and a van of their own damping, on the small sweep's settings, quasi-static.
SweepInputs traffic_sweep() {
  SweepInputs in;
  in.solver.method = Method::kQuasiStatic;
  in.solver.duration_s = 600;
  in.solver.outputs = 10;
  in.base.wavelength_m = 1.0;
  in.base.damping_kg_s = 2e4;
  VehicleClass car{"car", Vehicle{}, 0, 0.8, SoftnessLaw{}};
  VehicleClass van{"van", Vehicle{1600.0, 8.0, 0.22, 80.0, Contact::kBilateral}, 3e4, 0.2,
                   SoftnessLaw{}};
  van.law.alpha_per_mm *= 1.5;  // a law of its own, so that leaving the class out shows
  in.traffic = {{car, false}, {van, true}};
  return in;
}

}  // namespace

TEST_CASE("sweep: a share axis rescales the other classes and leaves out an empty one",
          "[sweep][traffic]") {
  SweepInputs in = traffic_sweep();
  in.axes = {{"share", {0.0, 0.5, 1.0}, "van"}};
  SweepOptions options;
  options.jobs = 2;
  const SweepResult result = run_sweep(in, options);
  REQUIRE(result.computed == 3);

  CellInputs cell;
  cell_inputs(in, 1, cell);
  REQUIRE(cell.traffic.size() == 2);
  CHECK(cell.traffic[0].share == 0.5);  // 0.8 (1 - 0.5) / (1 - 0.2)
  CHECK(cell.traffic[1].share == 0.5);
  CHECK(cell.traffic[0].damping_kg_s == 2e4);  // the case's
  CHECK(cell.traffic[1].damping_kg_s == 3e4);  // its own
  const CaseResult mixed = run_traffic(cell.traffic, cell.road, in.solver, cell.c);
  CHECK(result.cells[1].growth_ratio == mixed.growth_ratio);

  // Share 0: the car alone, the paper's model bit for bit; share 1: the van alone.
  cell_inputs(in, 0, cell);
  REQUIRE(cell.traffic.size() == 1);
  CHECK(cell.traffic[0].name == "car");
  CHECK(cell.traffic[0].share == 1.0);
  const CaseResult car = run_case(Vehicle{}, {}, SoftnessLaw{}, in.solver, cell.c);
  CHECK(result.cells[0].growth_ratio == car.growth_ratio);
  CHECK(result.cells[0].steps == car.stats.steps);
  cell_inputs(in, 2, cell);
  REQUIRE(cell.traffic.size() == 1);
  CHECK(cell.traffic[0].name == "van");
  const CaseResult van = run_traffic(cell.traffic, cell.road, in.solver, cell.c);
  CHECK(result.cells[2].growth_ratio == van.growth_ratio);
  CHECK(result.cells[0].growth_ratio != result.cells[2].growth_ratio);
  CHECK(result.cells[1].growth_ratio != result.cells[0].growth_ratio);
  CHECK(result.cells[1].growth_ratio != result.cells[2].growth_ratio);
}

TEST_CASE(
    "sweep: a class's field goes to that class, a case's damping to the classes "
    "without their own",
    "[sweep][traffic]") {
  SweepInputs in = traffic_sweep();
  int laws = 0;
  in.class_law = [&laws](const Vehicle& v) {
    ++laws;
    SoftnessLaw law;
    law.gamma_a += 1e-6 * v.mass_kg;
    return law;
  };
  in.axes = {{"damping_kg_s", {1e4, 5e4}},
             {"speed_m_s", {6.0, 12.0}, "van"},
             {"mass_kg", {1200.0, 2000.0}, "van"}};
  CellInputs cell;
  cell_inputs(in, 7, cell);  // 5e4, 12, 2000
  CHECK(cell.c.damping_kg_s == 5e4);
  REQUIRE(cell.traffic.size() == 2);
  CHECK(cell.traffic[0].damping_kg_s == 5e4);
  CHECK(cell.traffic[0].vehicle.speed_m_s == Vehicle{}.speed_m_s);
  CHECK(cell.traffic[1].damping_kg_s == 3e4);
  CHECK(cell.traffic[1].vehicle.speed_m_s == 12.0);
  CHECK(cell.traffic[1].vehicle.mass_kg == 2000.0);
  CHECK(cell.traffic[1].law.gamma_a == SoftnessLaw{}.gamma_a + 2e-3);
  CHECK(cell.traffic[0].law.gamma_a == SoftnessLaw{}.gamma_a);  // its mass unchanged
  CHECK(laws == 1);
  // The key holds every class: another van speed is another cell.
  CellInputs other;
  cell_inputs(in, 5, other);  // 5e4, 6, 2000
  CHECK(cell_key(cell.traffic, cell.road, in.solver, cell.c, "") !=
        cell_key(other.traffic, other.road, in.solver, other.c, ""));
}

namespace {

// The car and a van whose speed is a distribution: three nodes of group "van", weights
// 1/4, 1/2, 1/4 of the van's 0.2.
SweepInputs distribution_sweep() {
  SweepInputs in = traffic_sweep();
  const VehicleClass van = in.traffic[1].vehicle_class;
  in.traffic.resize(1);
  const double speeds[] = {6.0, 8.0, 10.0}, weights[] = {0.25, 0.5, 0.25};
  for (int k = 0; k < 3; ++k) {
    SweptClass node{van, true, "van"};
    node.vehicle_class.name = "van-" + std::to_string(k + 1);
    node.vehicle_class.vehicle.speed_m_s = speeds[k];
    node.vehicle_class.share = 0.2 * weights[k];
    in.traffic.push_back(node);
  }
  return in;
}

}  // namespace

TEST_CASE("sweep: a share axis on a speed distribution's class scales its nodes together",
          "[sweep][traffic]") {
  SweepInputs in = distribution_sweep();
  in.axes = {{"share", {0.0, 0.5, 1.0}, "van"}, {"mass_kg", {1200.0, 2000.0}, "van"}};
  CellInputs cell;
  cell_inputs(in, 3, cell);  // share 0.5, mass 2000
  REQUIRE(cell.traffic.size() == 4);
  CHECK(cell.traffic[0].share == Approx(0.5).epsilon(1e-15));  // 0.8 (1 - 0.5) / (1 - 0.2)
  CHECK(cell.traffic[1].share == Approx(0.125).epsilon(1e-15));
  CHECK(cell.traffic[2].share == Approx(0.25).epsilon(1e-15));
  CHECK(cell.traffic[3].share == Approx(0.125).epsilon(1e-15));
  double total = 0;
  for (const VehicleClass& k : cell.traffic) total += k.share;
  CHECK(total == Approx(1.0).epsilon(1e-15));
  for (int k = 1; k < 4; ++k) CHECK(cell.traffic[k].vehicle.mass_kg == 2000.0);
  CHECK(cell.traffic[0].vehicle.mass_kg == Vehicle{}.mass_kg);
  CHECK(cell.traffic[1].vehicle.speed_m_s == 6.0);  // the nodes keep their speeds
  CHECK(cell.traffic[3].vehicle.speed_m_s == 10.0);

  cell_inputs(in, 0, cell);  // share 0: the car alone
  REQUIRE(cell.traffic.size() == 1);
  CHECK(cell.traffic[0].name == "car");
  CHECK(cell.traffic[0].share == 1.0);
  cell_inputs(in, 4, cell);  // share 1: the van's nodes alone, in their weights
  REQUIRE(cell.traffic.size() == 3);
  CHECK(cell.traffic[0].name == "van-1");
  CHECK(cell.traffic[0].share == Approx(0.25).epsilon(1e-15));
  CHECK(cell.traffic[1].share == Approx(0.5).epsilon(1e-15));

  // A node is still a class of its own: its share moves alone, its group's others with the car.
  in.axes = {{"share", {0.4}, "van-2"}};
  cell_inputs(in, 0, cell);
  REQUIRE(cell.traffic.size() == 4);
  CHECK(cell.traffic[2].share == 0.4);
  CHECK(cell.traffic[1].share == Approx(0.05 * 0.6 / 0.9).epsilon(1e-15));
  CHECK(cell.traffic[0].share == Approx(0.8 * 0.6 / 0.9).epsilon(1e-15));
  in.axes = {{"share", {0.5}, "van"}};
  SweepOptions options;
  options.jobs = 2;
  const SweepResult result = run_sweep(in, options);
  REQUIRE(result.computed == 1);
  cell_inputs(in, 0, cell);
  CHECK(result.cells[0].growth_ratio ==
        run_traffic(cell.traffic, cell.road, in.solver, cell.c).growth_ratio);
}

TEST_CASE("sweep: a speed distribution's class refuses a speed axis and a share with no other",
          "[sweep][traffic]") {
  SweepInputs in = distribution_sweep();
  in.axes = {{"speed_m_s", {5.0}, "van"}};  // would make the distribution one speed
  CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);
  in.axes = {{"speed_m_s", {5.0}, "van-1"}};  // one node's speed is a class's field
  CellInputs cell;
  cell_inputs(in, 0, cell);
  CHECK(cell.traffic[1].vehicle.speed_m_s == 5.0);
  CHECK(cell.traffic[2].vehicle.speed_m_s == 8.0);
  in.traffic.erase(in.traffic.begin());  // the van's nodes alone: nothing to rescale
  in.axes = {{"share", {0.5}, "van"}};
  CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);
}

TEST_CASE("sweep: traffic axes that name no class, the wrong place or two shares are refused",
          "[sweep][traffic]") {
  SweepInputs in = traffic_sweep();
  const std::vector<std::vector<SweepAxis>> bad = {
      {{"share", {0.1}}},                                  // a share of no class
      {{"share", {0.1}, "truck"}},                         // no such class
      {{"wavelength_m", {1.0}, "van"}},                    // not a class's
      {{"share", {0.1}, "van"}, {"share", {0.1}, "car"}},  // two share axes
      {{"share", {1.5}, "van"}},                           // beyond 1
      {{kLawSampleAxis, {0.0}}},                           // law samples with traffic
  };
  for (const auto& axes : bad) {
    in.axes = axes;
    INFO(axes.front().label());
    CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);
  }
  in.traffic.resize(1);
  in.traffic[0].vehicle_class.share = 1.0;
  in.axes = {{"share", {0.5}, "car"}};
  CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);  // one class: nothing to rescale
}

TEST_CASE("sweep: a law-sample axis runs each cell with the law it picks", "[sweep]") {
  SweepInputs in = small_sweep();
  SoftnessLaw softer;
  softer.alpha_per_mm *= 2;
  in.laws = {SoftnessLaw{}, softer};
  in.axes = {{kLawSampleAxis, {0, 1}}, {"damping_kg_s", {2e4, 1e5}}};
  const SweepResult result = run_sweep(in, {});
  REQUIRE(result.computed == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CellInputs cell;
    cell_inputs(in, i, cell);
    const CaseResult single = run_case(cell.vehicle, cell.road, in.laws[i / 2], in.solver, cell.c);
    CHECK(result.cells[i].growth_ratio == single.growth_ratio);
  }
  CHECK(result.cells[0].growth_ratio != result.cells[2].growth_ratio);
  in.axes = {{kLawSampleAxis, {2}}};
  CHECK_THROWS_AS(run_sweep(in, {}), std::invalid_argument);
}
