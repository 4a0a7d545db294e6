// The report's doubt (pipeline/uncertainty.h): sampled vehicle laws counted over cases and cells.
#include "catch.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "pipeline/uncertainty.h"

namespace wr = washboard::app;
namespace rp = washboard::report;
namespace ws = washboard::sim;

namespace {

wr::Config small_config() {
  return wr::load_config(
      "", {"solver.duration_s=600", "solver.grid=\"per-wavelength\"", "case.fig9.snapshots_s=[]",
           "case.fig10.snapshots_s=[]", "uncertainty.points=3", "uncertainty.samples=4"});
}

}  // namespace

TEST_CASE("uncertainty: laws without doubt give probabilities 0 or 1, the estimate's phases",
          "[uncertainty]") {
  const wr::Config config = small_config();
  const auto axes = wr::uncertainty_axes(config);
  REQUIRE(axes.size() == 2);
  REQUIRE(axes[0].values.size() == 3);  // the sweep's 0.4 .. 2 m, linear
  CHECK(axes[0].values[0] == 0.4);
  CHECK(axes[0].values[1] == Approx(1.2).epsilon(1e-15));
  CHECK(axes[0].values[2] == 2.0);
  CHECK(axes[1].values.size() == 3);
  CHECK(axes[1].values[1] == Approx(std::sqrt(5e3 * 2e5)));  // the sweep's log spacing
  const ws::SoftnessLaw table1;
  const washboard::core::FileCache no_cache("");
  wr::SweepRunOptions sweep;
  sweep.use_cache = false;
  const rp::UncertaintyMethod m = wr::count_phases(
      config, "table1", table1, std::vector<ws::SoftnessLaw>(4, table1), axes, no_cache, sweep);
  REQUIRE_FALSE(m.outcome.failed);
  REQUIRE(m.point.size() == 9);
  for (std::size_t k = 0; k < m.point.size(); ++k) {
    const int same = m.point[k] == ws::Phase::kCorrugated  ? 0
                     : m.point[k] == ws::Phase::kFlattened ? 1
                                                           : 2;
    CHECK(m.failed[k] == 0);
    CHECK(m.cells[k][same] == 4);  // P = 1 for the estimate's phase, 0 for the others
  }
  REQUIRE(m.cases.size() == 2);
  for (const rp::UncertainCase& c : m.cases) {
    const int same = c.point_phase == ws::Phase::kCorrugated  ? 0
                     : c.point_phase == ws::Phase::kFlattened ? 1
                                                              : 2;
    CHECK(c.counts[same] == 4);
    for (double g : c.growth_ratios) CHECK(g == c.point_growth_ratio);
  }
}

TEST_CASE("uncertainty: probabilities carry the binomial standard error", "[uncertainty]") {
  const rp::Probability p = rp::probability(3, 12);
  CHECK(p.p == 0.25);
  CHECK(p.se == Approx(std::sqrt(0.25 * 0.75 / 12)).epsilon(1e-15));
  CHECK(rp::probability(0, 10).se == 0);
  CHECK(rp::probability(10, 10).se == 0);
  CHECK(std::isnan(rp::probability(0, 0).p));
}

TEST_CASE("uncertainty: the coarse map needs a wavelength-damping sweep", "[uncertainty]") {
  const wr::Config speed =
      wr::load_config("", {"uncertainty.points=3",
                           "sweep={method=\"quasi-static\", speed_m_s={from=5.0, "
                           "to=15.0, count=3}, damping_kg_s={from=1e4, to=1e5, count=3}}"});
  CHECK_THROWS_AS(wr::uncertainty_axes(speed), wr::ConfigError);
}

TEST_CASE("uncertainty: a request beyond the sweep budget is refused before any run",
          "[uncertainty]") {
  const wr::Config fine = wr::load_config("", {"uncertainty.samples=32", "uncertainty.points=16"});
  CHECK_NOTHROW(wr::check_uncertainty_budget(fine));
  const wr::Config huge =
      wr::load_config("", {"uncertainty.samples=100000", "uncertainty.points=16"});
  CHECK_THROWS_WITH(wr::check_uncertainty_budget(huge),
                    Catch::Contains("beyond the sweep budget") &&
                        Catch::Contains("lower uncertainty.samples or uncertainty.points"));
}
