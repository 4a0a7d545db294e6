// app::fit_extrapolation: how far a class's pressure lies outside the fitted loads, and when
// that is beyond the paper's own extrapolation.
#include "catch.h"

#include <string>
#include <utility>
#include <vector>

#include "config/softness.h"

namespace wa = washboard::app;

TEST_CASE("softness: a pressure's distance from the fitted loads, on both sides", "[softness]") {
  const washboard::law::PressureRange fitted{2000, 22000};
  CHECK(wa::fit_extrapolation(fitted, 10000).factor == 1);
  CHECK_FALSE(wa::fit_extrapolation(fitted, 10000).beyond_paper);
  CHECK(wa::fit_extrapolation(fitted, 44000).factor == Approx(2.0));
  CHECK_FALSE(wa::fit_extrapolation(fitted, 44000).beyond_paper);
  CHECK(wa::fit_extrapolation(fitted, 500).factor == Approx(4.0));
  CHECK(wa::fit_extrapolation(fitted, 500).beyond_paper);
  // The paper's own vehicle over its largest load is exactly the paper's factor: not beyond.
  const double paper = wa::paper_extrapolation_factor();
  CHECK(paper == Approx(2.7612).epsilon(1e-4));
  const double largest = 6.4 * 9.80665 / (3.14159265358979323846 * 0.03 * 0.03);
  const double vehicle = wa::contact_pressure_Pa(washboard::sim::Vehicle{});
  CHECK_FALSE(wa::fit_extrapolation({1000, largest}, vehicle).beyond_paper);
  CHECK(wa::fit_extrapolation({1000, largest}, vehicle * 1.001).beyond_paper);
}

TEST_CASE("softness: far extrapolations are one line per distinct factor, beyond 10 only",
          "[softness]") {
  const std::vector<std::pair<std::string, double>> factors = {{"car", 1.0},
                                                               {"edge", wa::kFarExtrapolation},
                                                               {"van-1", 11.04},
                                                               {"van-2", 11.04},
                                                               {"truck", 30.2}};
  const std::vector<std::string> lines = wa::far_extrapolation_warnings(factors, false);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] ==
        "vehicle \"van-1\", \"van-2\": its softness law is the fit's P-laws 11 times beyond the "
        "fitted loads' pressures (more than 10 times: an extrapolation the data do not support; "
        "the paper's own vehicle is at 2.76)");
  CHECK(lines[1].find("vehicle \"truck\": its softness law is the fit's P-laws 30.2 times") == 0);
  // A speed distribution's nodes, named by their class: one name.
  const std::vector<std::string> nodes =
      wa::far_extrapolation_warnings({{"van", 11.04}, {"van", 11.04}, {"van", 11.04}}, false);
  REQUIRE(nodes.size() == 1);
  CHECK(nodes[0].find("vehicle \"van\": its softness law") == 0);
  const std::vector<std::string> up_to = wa::far_extrapolation_warnings({{"truck", 30.2}}, true);
  REQUIRE(up_to.size() == 1);
  CHECK(up_to[0].find("P-laws up to 30.2 times") != std::string::npos);
  CHECK(wa::far_extrapolation_warnings({{"car", 9.99}}, true).empty());
}
