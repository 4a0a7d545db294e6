// app::fit_extrapolation: how far a class's pressure lies outside the fitted loads, and when
// that is beyond the paper's own extrapolation.
#include "catch.h"

#include "app/softness.h"

namespace wa = washboard::app;

TEST_CASE("softness: a pressure's distance from the fitted loads, on both sides", "[softness]") {
  const double min = 2000, max = 22000;
  CHECK(wa::fit_extrapolation(10000, min, max).factor == 1);
  CHECK_FALSE(wa::fit_extrapolation(10000, min, max).beyond_paper);
  CHECK(wa::fit_extrapolation(44000, min, max).factor == Approx(2.0));
  CHECK(wa::fit_extrapolation(500, min, max).factor == Approx(4.0));
  CHECK(wa::fit_extrapolation(500, min, max).beyond_paper);
  // The paper's own vehicle over its largest load is exactly the paper's factor: not beyond.
  const double paper = wa::paper_extrapolation_factor();
  CHECK(paper == Approx(2.7612).epsilon(1e-4));
  const double largest = 6.4 * 9.80665 / (3.14159265358979323846 * 0.03 * 0.03);
  const double vehicle = wa::contact_pressure_Pa(washboard::sim::Vehicle{});
  CHECK_FALSE(wa::fit_extrapolation(vehicle, 1000, largest).beyond_paper);
  CHECK(wa::fit_extrapolation(vehicle * 1.001, 1000, largest).beyond_paper);
}
