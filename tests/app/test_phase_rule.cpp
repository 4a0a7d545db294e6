// The phase rule as configured (`[phase] rule`), on every cell of the report's two default
// maps, and the report's other-solver checks of them (docs/model.md §2.4 c, d).
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "config/budget.h"
#include "config/config.h"
#include "pipeline/map_checks.h"
#include "pipeline/sweep.h"
#include "run_washboard.h"

namespace wr = washboard::app;
namespace sim = washboard::sim;

namespace {

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    wr::load_config("", overrides);
  } catch (const wr::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("phase rule: [phase] rule picks the rule, the paper's by default", "[config]") {
  const wr::Config defaults = wr::load_config("", {});
  CHECK(defaults.solver.phase_rule.start == sim::PhaseStart::kPaper);
  CHECK(defaults.solver.phase_rule.ripple == sim::kPaperRipple);
  const wr::Config minute = wr::load_config("", {"phase.rule=\"after_first_minute\""});
  CHECK(minute.solver.phase_rule.start == sim::PhaseStart::kAfterFirstMinute);
  CHECK(minute.solver.phase_rule.ripple == sim::kAfterFirstMinuteRipple);
  CHECK(wr::load_config("", {"phase.rule=\"paper\""}).solver.phase_rule.start ==
        sim::PhaseStart::kPaper);
  const std::string bad = error_of({"phase.rule=\"monotone\""});
  CHECK(bad.find("phase.rule must be one of \"paper\", \"after_first_minute\"") !=
        std::string::npos);
  CHECK(error_of({"phase.rules=\"paper\""}).find("phase.rules") != std::string::npos);
  CHECK(error_of({"phase.rule=1"}).find("must be a string") != std::string::npos);
  // The rule is part of every cell's cache key: a cached label never outlives its rule.
  CHECK(sim::cell_key({}, {}, {}, defaults.solver, {}, "") !=
        sim::cell_key({}, {}, {}, minute.solver, {}, ""));
}

TEST_CASE(
    "phase rule: on both default maps no corrugated cell ends at or below G(0), no "
    "flattened one at or above",
    "[sweep][slow]") {
  const auto dir = washboard::testing::fresh_dir("phase-rule-maps");
  std::size_t earlier_wrong = 0;
  for (const char* reading : {"\"height\"", "\"settlement\""}) {
    const wr::Config config =
        wr::load_config("", {std::string("road.softness_argument=") + reading});
    wr::SweepRunOptions options;
    options.jobs = 2;
    options.use_cache = false;
    const wr::SweepOutcome s = wr::compute_sweep(config, options, dir.string());
    REQUIRE(s.result.cells.size() == 1024);
    std::size_t corrugated = 0, flattened = 0, differ = 0;
    for (const sim::SweepCell& c : s.result.cells) {
      INFO(reading << " λ = " << c.values[0] << " m, b = " << c.values[1]
                   << " kg/s, G(T)/G(0) = " << c.growth_ratio);
      if (c.phase == sim::Phase::kCorrugated) {
        CHECK(c.growth_ratio > 1);
        ++corrugated;
      }
      if (c.phase == sim::Phase::kFlattened) {
        CHECK(c.growth_ratio < 1);
        ++flattened;
      }
      differ += c.phase != c.other_rule_phase;
      // The earlier rule's labels: some contradict the end state (the 8, 7 and 23).
      earlier_wrong += (c.other_rule_phase == sim::Phase::kCorrugated && c.growth_ratio <= 1) ||
                       (c.other_rule_phase == sim::Phase::kFlattened && c.growth_ratio >= 1);
    }
    // Both phases occur on each map, so the check above is not vacuous.
    CHECK(corrugated > 50);
    CHECK(flattened > 50);
    CHECK(differ > 0);
    CHECK(differ < 200);
  }
  CHECK(earlier_wrong > 10);
  CHECK(earlier_wrong < 100);
}

TEST_CASE("map checks: maccormack checks the centre and the stripe row's lowest dampings",
          "[report]") {
  const wr::Config config = wr::load_config("", {});
  const std::vector<sim::Case> cases = wr::solver_check_cases(config);
  REQUIRE(cases.size() == 3);
  // The centre (index 16 of 32 on each axis), then the row nearest 2 x 2πv/ω0 = 1.257 m
  // (index 17, 1.277 m) at the two lowest dampings.
  CHECK(cases[0].wavelength_m == Approx(0.4 + 16 * 1.6 / 31));
  CHECK(cases[1].wavelength_m == Approx(0.4 + 17 * 1.6 / 31));
  CHECK(cases[2].wavelength_m == cases[1].wavelength_m);
  CHECK(cases[1].damping_kg_s == 5e3);
  CHECK(cases[2].damping_kg_s == Approx(5e3 * std::pow(40.0, 1.0 / 31)));
  CHECK(wr::solver_check_cases(wr::load_config("", {"sweep.solver_check_low_damping=0"})).size() ==
        1);
  CHECK(error_of({"sweep.solver_check_low_damping=-1"}).find("solver_check_low_damping") !=
        std::string::npos);

  // Their cost is in the budget: about 3e9 cell updates a map, refused above the limit.
  const double updates = wr::check_solver_checks_budget(config, cases, 2);
  CHECK(updates > 4e9);
  CHECK(updates < 1e10);
  wr::BudgetLimits tight;
  tight.max_check_cell_updates = 1e9;
  try {
    wr::check_solver_checks_budget(config, cases, 2, tight);
    FAIL("not refused");
  } catch (const wr::ConfigError& e) {
    CHECK(std::string(e.what()).find("the report's maccormack checks") != std::string::npos);
    CHECK(std::string(e.what()).find("sweep.solver_check_low_damping") != std::string::npos);
  }
}
