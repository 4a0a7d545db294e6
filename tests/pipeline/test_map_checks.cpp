// The other-solver check's cells (pipeline/map_checks.h), called directly: the low-damping
// cells are the row nearest the resonance's second harmonic at its lowest dampings, in any
// axis order, and the cases the budget is held to are the centred points and those, each
// once; none for a map that is not λ–b. (The subgrids every_nth_index and centred_indices,
// and the checks end to end: tests/report/test_map_checks.cpp.)
#include "catch.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/map_checks.h"

namespace wa = washboard::app;
namespace ws = washboard::sim;
using Picks = std::vector<std::vector<std::size_t>>;

namespace {

const std::vector<std::string> kLambdaB = {"wavelength_m", "damping_kg_s"};

// The default vehicle (10 m/s, 100 rad/s): its second harmonic 2 x 2 pi v / omega0 = 1.2566 m.
wa::Config config_with(int low_damping, int points = 1) {
  wa::Config c;
  c.sweep.solver_check_low_damping = low_damping;
  c.sweep.solver_check_points = points;
  return c;
}

}  // namespace

TEST_CASE("map checks: only a wavelength-then-damping map is a λ–b map", "[pipeline][map_checks]") {
  CHECK(wa::is_wavelength_damping(kLambdaB));
  CHECK_FALSE(wa::is_wavelength_damping({"damping_kg_s", "wavelength_m"}));
  CHECK_FALSE(wa::is_wavelength_damping({"wavelength_m"}));
  CHECK_FALSE(wa::is_wavelength_damping({"wavelength_m", "damping_kg_s", "speed_m_s"}));
  CHECK_FALSE(wa::is_wavelength_damping({"wavelength_m", "mass_kg"}));
}

TEST_CASE("map checks: the low-damping cells are the harmonic's row at its lowest dampings",
          "[pipeline][map_checks]") {
  const wa::Config c = config_with(2);
  const double harmonic = 2 * 2 * std::numbers::pi * c.vehicle.speed_m_s / c.vehicle.omega0_rad_s;
  REQUIRE(harmonic == Approx(1.2566).epsilon(1e-4));
  // Rows around it: 1.2 is 0.057 below, 1.3 0.043 above; dampings out of order.
  const std::vector<std::vector<double>> values = {{0.5, 1.2, 1.3, 2.0}, {5e4, 1e4, 2e4, 1e5}};
  CHECK(wa::low_damping_picks(kLambdaB, values, c) == Picks{{2}, {1, 2}});
  // One damping, or more than the axis has.
  CHECK(wa::low_damping_picks(kLambdaB, values, config_with(1)) == Picks{{2}, {1}});
  CHECK(wa::low_damping_picks(kLambdaB, values, config_with(9)) == Picks{{2}, {0, 1, 2, 3}});
  // Equal dampings keep the axis order; a faster vehicle moves the row.
  CHECK(wa::low_damping_picks(kLambdaB, {{0.5, 1.2, 1.3, 2.0}, {1e4, 1e4, 1e4}}, c) ==
        Picks{{2}, {0, 1}});
  wa::Config fast = c;
  fast.vehicle.speed_m_s = 15;  // 1.885 m
  CHECK(wa::low_damping_picks(kLambdaB, values, fast) == Picks{{3}, {1, 2}});
  // None asked for, or not a λ–b map.
  CHECK(wa::low_damping_picks(kLambdaB, values, config_with(0)).empty());
  CHECK(wa::low_damping_picks({"damping_kg_s", "wavelength_m"}, values, c).empty());
}

TEST_CASE("map checks: the solver check's cases are the centre and the low-damping cells, once",
          "[pipeline][map_checks]") {
  wa::Config c = config_with(2);
  c.sweep.axes = {{"wavelength_m", {0.5, 1.2, 1.3, 2.0}, {}},
                  {"damping_kg_s", {5e4, 1e4, 2e4, 1e5}, {}}};
  // Centre (2, 2): 1.3 m, 2e4 kg/s; the low-damping cells (2, 1) and (2, 2): the centre's
  // row, so one of them is the centre itself.
  std::vector<ws::Case> cases = wa::solver_check_cases(c);
  REQUIRE(cases.size() == 2);
  CHECK(cases[0].name == "solver check");
  CHECK(cases[0].wavelength_m == 1.3);
  CHECK(cases[0].damping_kg_s == 2e4);
  CHECK(cases[1].wavelength_m == 1.3);
  CHECK(cases[1].damping_kg_s == 1e4);
  // Two points per axis: (1, 1) (1, 3) (3, 1) (3, 3), then (2, 1) and (2, 2).
  c.sweep.solver_check_points = 2;
  cases = wa::solver_check_cases(c);
  REQUIRE(cases.size() == 6);
  CHECK(cases[3].wavelength_m == 2.0);
  CHECK(cases[3].damping_kg_s == 1e5);
  CHECK(cases[5].wavelength_m == 1.3);
  CHECK(cases[5].damping_kg_s == 2e4);
  c.sweep.solver_check_low_damping = 0;
  CHECK(wa::solver_check_cases(c).size() == 4);
  // Not a λ–b map: no check cases at all.
  std::swap(c.sweep.axes[0], c.sweep.axes[1]);
  CHECK(wa::solver_check_cases(c).empty());
  c.sweep.axes.clear();
  CHECK(wa::solver_check_cases(c).empty());
}
