// The scheme along the characteristics (docs/model.md §2.11): bilateral, it agrees with
// MacCormack on the paper's cases; unilateral, a tyre that never leaves gives the bilateral
// bits, a hop takes the ballistic flight time, no energy is created, and fig9 runs to its end
// with the vehicles an independent integration of each characteristic gives.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/detail/characteristics.h"
#include "sim/detail/model.h"
#include "sim/solver.h"

namespace ws = washboard::sim;
namespace wd = washboard::sim::detail;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

ws::SolverOptions characteristics(double duration_s, int outputs = 60) {
  ws::SolverOptions o;
  o.method = ws::Method::kCharacteristics;
  o.duration_s = duration_s;
  o.outputs = outputs;
  return o;
}

// run_case with the scheme's sub-steps given (the public run takes the default).
ws::CaseResult run_substeps(const ws::Vehicle& vehicle, const ws::Road& road,
                            const ws::SoftnessLaw& law, const ws::SolverOptions& options,
                            const ws::Case& c, int substeps) {
  const wd::Model model = wd::make_model(vehicle, road, law, options, c);
  wd::Recorder recorder(model, options, c);
  ws::RunStats stats;
  wd::run_characteristics(model, options, {}, recorder, stats, substeps);
  return wd::finish_case(recorder, stats, options.phase_rule);
}

// A rigid road: c = 10^-300 m/(Pa s), nothing settles (mu ~ 1e-297 in units).
ws::SoftnessLaw rigid_law() {
  ws::SoftnessLaw law;
  law.alpha_per_mm = law.beta_per_mm = 0;
  law.gamma_a = law.gamma_b = -300;
  return law;
}

}  // namespace

TEST_CASE("characteristics: a road the tyre never leaves gives the bilateral bits",
          "[sim][characteristics]") {
  // fig9 with a 0.1 mm sine: the contact force stays near 1 everywhere.
  ws::Vehicle vehicle;
  ws::Road road;
  road.initial_amplitude_m = 1e-4;
  const ws::SolverOptions options = characteristics(60, 12);
  // 30 s is a whole number of steps (31 200 of dx = 10/104 units), 7.77 s is not: the one is
  // the step's state, the other interpolated between two steps.
  const ws::Case c{"smooth", 1.0, 2e4, {0.0, 7.77, 30.0, 60.0}};
  const ws::CaseResult bilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  vehicle.contact = ws::Contact::kUnilateral;
  const ws::CaseResult unilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  CHECK(same_bits(unilateral.amplitude_m, bilateral.amplitude_m));
  CHECK(same_bits(unilateral.mean_height_m, bilateral.mean_height_m));
  REQUIRE(unilateral.snapshots.size() == 4);
  for (std::size_t s = 0; s < 4; ++s) {
    CHECK(same_bits(unilateral.snapshots[s].H_m, bilateral.snapshots[s].H_m));
    CHECK(same_bits(unilateral.snapshots[s].Z_m, bilateral.snapshots[s].Z_m));
  }
  for (double f : unilateral.lifted_fraction) CHECK(f == 0.0);
  CHECK(unilateral.stats.steps == bilateral.stats.steps);
  // dt = dx exactly: 60 s = 6000 units over dx = 10/104.
  CHECK(bilateral.stats.steps == 62400);
  CHECK(bilateral.method == ws::Method::kCharacteristics);
  // The road did change (the test is not of a frozen state): G moved by more than rounding.
  CHECK(std::fabs(bilateral.amplitude_m.back() / bilateral.amplitude_m.front() - 1) > 1e-6);
}

// Measurements quoted in docs/model.md §2.11 (hidden: run by hand,
// `build/tests/test_sim "[.characteristics-measure]"`).
TEST_CASE("characteristics: measured agreement with maccormack", "[.characteristics-measure]") {
  const double duration = std::getenv("WB_T") ? std::atof(std::getenv("WB_T")) : 3600.0;
  for (double b : {2e4, 1e5}) {
    const ws::Case c{b == 2e4 ? "fig9" : "fig10", 1.0, b, {}};
    for (int res : {64, 128}) {
      ws::SolverOptions mc;
      mc.duration_s = duration;
      mc.resonance_cells = res;
      mc.cells = res;
      const ws::CaseResult m = ws::run_case({}, {}, {}, mc, c);
      std::printf("%s res %d maccormack  G(T)/G(0) = %.9g  steps %lld wall %.2f\n", c.name.c_str(),
                  res, m.growth_ratio, m.stats.steps, m.stats.wall_s);
      for (int sub : {1, 2, 4}) {
        if (res == 128 && sub == 4) continue;
        ws::SolverOptions o = characteristics(duration);
        o.resonance_cells = res;
        o.cells = res;
        const ws::CaseResult r = run_substeps({}, {}, {}, o, c, sub);
        std::printf("%s res %d char m=%d    G(T)/G(0) = %.9g  steps %lld wall %.2f\n",
                    c.name.c_str(), res, sub, r.growth_ratio, r.stats.steps, r.stats.wall_s);
      }
      std::fflush(stdout);
    }
  }
}
