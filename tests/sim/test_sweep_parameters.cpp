// The rules of a sweep axis (sim/sweep_parameters.h check_sweep_axis): one place for the
// configuration's refusals (FILE:LINE) and run_sweep's (std::invalid_argument).
#include "catch.h"

#include <stdexcept>
#include <vector>

#include "sim/sweep_parameters.h"

namespace ws = washboard::sim;
using ws::AxisProblem;

namespace {

AxisProblem problem(const ws::SweepAxis& axis, const std::vector<ws::SweepClassName>& traffic) {
  return ws::check_sweep_axis(axis, traffic).problem;
}

// A car, and a van as a speed distribution's two nodes.
const std::vector<ws::SweepClassName> kTraffic = {{"car", ""}, {"van-1", "van"}, {"van-2", "van"}};

}  // namespace

TEST_CASE("sweep axis: a field of the vehicle, road or case needs no class", "[sim][sweep]") {
  CHECK(problem({"wavelength_m", {1.0}}, {}) == AxisProblem::kOk);
  CHECK(problem({"damping_kg_s", {0.0, 1e4}}, kTraffic) == AxisProblem::kOk);
  CHECK(problem({"share", {0.5}}, kTraffic) == AxisProblem::kNeedsClass);
  CHECK_THROWS_AS(problem({"colour", {1.0}}, {}), std::invalid_argument);
}

TEST_CASE("sweep axis: a class axis names a class of the traffic", "[sim][sweep]") {
  CHECK(problem({"wavelength_m", {1.0}, "car"}, kTraffic) == AxisProblem::kNotClassField);
  CHECK(problem({"initial_amplitude_m", {0.01}, "car"}, kTraffic) == AxisProblem::kNotClassField);
  CHECK(problem({"mass_kg", {1000}, "car"}, {}) == AxisProblem::kNoClasses);
  CHECK(problem({"mass_kg", {1000}, "truck"}, kTraffic) == AxisProblem::kNoSuchClass);
  CHECK(problem({"mass_kg", {1000}, "van"}, kTraffic) == AxisProblem::kOk);   // the group
  CHECK(problem({"speed_m_s", {8}, "van-1"}, kTraffic) == AxisProblem::kOk);  // one node
  CHECK(problem({"speed_m_s", {8}, "van"}, kTraffic) == AxisProblem::kGroupSpeed);
}

TEST_CASE("sweep axis: a share leaves another class to rescale, and lies in [0, 1]",
          "[sim][sweep]") {
  CHECK(problem({"share", {0.0, 0.5, 1.0}, "van"}, kTraffic) == AxisProblem::kOk);
  CHECK(problem({"share", {0.5}, "car"}, {{"car", ""}}) == AxisProblem::kShareWithoutOthers);
  const ws::AxisCheck above = ws::check_sweep_axis({"share", {0.2, 1.5, 2.0}, "car"}, kTraffic);
  CHECK(above.problem == AxisProblem::kShareOutOfRange);
  CHECK(above.value == 1.5);
  CHECK(problem({"share", {-0.1}, "car"}, kTraffic) == AxisProblem::kShareOutOfRange);
}
