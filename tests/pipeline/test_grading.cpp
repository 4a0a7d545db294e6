// The grading stage's plan (pipeline/grading.h), called directly: its speeds are 5 to 20 m/s
// with the configured one among them, its volumes the table's, and its budget is the
// quasi-static runs it makes of the paper's cases, whatever solver the configuration names.
// (The section's numbers from G(t): tests/report/test_grading.cpp.)
#include "catch.h"

#include <algorithm>
#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/grading.h"

namespace wa = washboard::app;
namespace ws = washboard::sim;

TEST_CASE("grading stage: the speeds are 5 to 20 m/s and the configured one, sorted",
          "[pipeline][grading]") {
  wa::Config c;
  CHECK(c.vehicle.speed_m_s == 10);
  CHECK(wa::grading_speeds(c) == std::vector<double>{5, 10, 15, 20});
  c.vehicle.speed_m_s = 12.5;
  CHECK(wa::grading_speeds(c) == std::vector<double>{5, 10, 12.5, 15, 20});
  c.vehicle.speed_m_s = 3;
  CHECK(wa::grading_speeds(c) == std::vector<double>{3, 5, 10, 15, 20});
  c.vehicle.speed_m_s = 25;
  CHECK(wa::grading_speeds(c) == std::vector<double>{5, 10, 15, 20, 25});
}

TEST_CASE("grading stage: the figure's volumes are the table's least and greatest",
          "[pipeline][grading]") {
  const std::vector<double>& table = wa::grading_volumes();
  CHECK(table == std::vector<double>{50, 100, 250, 500, 1000});
  CHECK(std::is_sorted(table.begin(), table.end()));
  CHECK(wa::grading_figure_volumes() == std::vector<double>{table.front(), table.back()});
}

TEST_CASE("grading stage: the budget is the paper cases' quasi-static runs",
          "[pipeline][grading]") {
  wa::Config c = wa::load_config("", {});
  CHECK_NOTHROW(wa::check_grading_budget(c));
  // A maccormack Courant number above its limit, a grid of the configured cases too fine
  // for maccormack's steps: not this stage's, whose runs are quasi-static on the paper's grid.
  c.solver.courant = 1;
  c.solver.duration_s = 2e5;  // 4e8 maccormack steps on the paper's grid, over max_steps
  c.cases.clear();
  CHECK_NOTHROW(wa::check_grading_budget(c));
  // Over the road time every method is held to: refused, naming a paper case.
  c.solver.duration_s = 2e7;
  try {
    wa::check_grading_budget(c);
    FAIL("not refused");
  } catch (const wa::ConfigError& e) {
    const std::string m = e.what();
    CHECK(m.rfind("case \"fig9\" (quasi-static) would take an estimated 2e+07 s of road time "
                  "(limit 1e+07 s): refused before starting",
                  0) == 0);
  }
}
