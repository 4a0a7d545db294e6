// The phase rule of docs/model.md §2.4 d: what G did after t_1, with changes smaller than
// the tolerance (3e-4 x G(t_1)) not counted, and undetermined where two runs disagree.
#include "catch.h"

#include <string>
#include <vector>

#include "sim/solver.h"

using washboard::sim::agreed_phase;
using washboard::sim::classify;
using washboard::sim::Phase;
using washboard::sim::PhaseRule;

TEST_CASE("classify: monotone growth after t_1 is corrugated", "[sim][classify]") {
  // Index 0 (t = 0) is left out: a start-up dip before t_1 does not count.
  CHECK(classify({1.0, 0.99, 1.0, 1.1, 1.2}) == Phase::kCorrugated);
  CHECK(classify({1.0, 0.5, 0.6, 0.7}) == Phase::kCorrugated);
}

TEST_CASE("classify: monotone decay is flattened", "[sim][classify]") {
  CHECK(classify({1.0, 0.9, 0.5, 0.2, 0.1}) == Phase::kFlattened);
  CHECK(classify({1.0, 1.2, 1.1, 1.05}) == Phase::kFlattened);
}

TEST_CASE("classify: ripples below the tolerance are classified by the trend", "[sim][classify]") {
  // tol = 3e-4 x G(t_1) = 3e-4 here.
  CHECK(classify({1.0, 1.0, 1.1, 1.1 - 2e-4, 1.2}) == Phase::kCorrugated);
  CHECK(classify({1.0, 1.0, 0.9, 0.9 + 2e-4, 0.8}) == Phase::kFlattened);
  // Several ripples, each below the tolerance, on a rising trend.
  CHECK(classify({1.0, 1.0, 1.01, 1.0098, 1.02, 1.0199, 1.03}) == Phase::kCorrugated);
  // The tolerance is relative to G(t_1), not to G where the ripple is: a grid's ripple does
  // not shrink with G as the road flattens. 1e-4 is 1 % of G = 0.01 but 1e-4 of G(t_1).
  CHECK(classify({1.0, 1.0, 0.5, 0.01, 0.01 + 1e-4, 0.005}) == Phase::kFlattened);
}

TEST_CASE("classify: a reversal larger than the tolerance is marginal", "[sim][classify]") {
  CHECK(classify({1.0, 1.0, 1.1, 1.1 - 4e-4, 1.2}) == Phase::kMarginal);
  CHECK(classify({1.0, 1.0, 0.9, 0.9 + 4e-4, 0.8}) == Phase::kMarginal);
  CHECK(classify({1.0, 1.0, 1.2, 1.1, 1.3}) == Phase::kMarginal);
  CHECK(classify({1.0, 1.0, 0.8, 0.9, 0.7}) == Phase::kMarginal);
  // Measured from the running maximum, so a slow slide in steps each below the tolerance
  // adds up: 1.1 to 1.0996 in four falls of 1e-4.
  CHECK(classify({1.0, 1.0, 1.1, 1.0999, 1.0998, 1.0997, 1.0996, 1.2}) == Phase::kMarginal);
  // Relative to G(t_1) again: on a road grown tenfold a fall of 1e-3 is 1e-4 of G there,
  // but 1e-3 of G(t_1).
  CHECK(classify({1.0, 1.0, 10.0, 10.0 - 1e-3, 11.0}) == Phase::kMarginal);
}

TEST_CASE("classify: a change within the tolerance is marginal", "[sim][classify]") {
  CHECK(classify({1.0, 1.0, 1.0001, 1.0002}) == Phase::kMarginal);  // ends 2e-4 above G(t_1)
  CHECK(classify({1.0, 1.0, 0.9999, 0.9998}) == Phase::kMarginal);
  CHECK(classify({1.0, 2.0, 2.0, 2.0}) == Phase::kMarginal);  // ends neither above nor below
  // Up and back down by more than the tolerance is a reversal either way.
  CHECK(classify({1.0, 1.0, 1.5, 1.0}) == Phase::kMarginal);
}

TEST_CASE("classify: too few samples or G(t_1) = 0 is marginal", "[sim][classify]") {
  CHECK(classify({1.0, 2.0}) == Phase::kMarginal);  // fewer than two samples after t = 0
  CHECK(classify({}) == Phase::kMarginal);
  CHECK(classify({1.0, 0.0, 0.0, 0.0}) == Phase::kMarginal);
  CHECK(classify({1.0, 0.0, 0.1, 0.2}) == Phase::kMarginal);  // no scale for the tolerance
}

TEST_CASE("classify: the tolerance is the rule's", "[sim][classify]") {
  const std::vector<double> G{1.0, 1.0, 1.1, 1.1 - 2e-4, 1.2};
  CHECK(classify(G, PhaseRule{}) == Phase::kCorrugated);
  CHECK(classify(G, PhaseRule{1e-4}) == Phase::kMarginal);
  CHECK(classify(G, PhaseRule{0}) == Phase::kMarginal);  // every fall counts
  CHECK(classify({1.0, 1.0, 1.0, 1.0000001}, PhaseRule{0}) == Phase::kCorrugated);
  CHECK(classify({1.0, 1.0, 1.05, 1.1}, PhaseRule{0.2}) == Phase::kMarginal);
}

TEST_CASE("agreed_phase: a label that flips under refinement is undetermined", "[sim][classify]") {
  for (const Phase p : {Phase::kCorrugated, Phase::kFlattened, Phase::kMarginal}) {
    CHECK(agreed_phase(p, p) == p);
    CHECK(agreed_phase(p, Phase::kUndetermined) == Phase::kUndetermined);
    CHECK(agreed_phase(Phase::kUndetermined, p) == Phase::kUndetermined);
  }
  CHECK(agreed_phase(Phase::kUndetermined, Phase::kUndetermined) == Phase::kUndetermined);
  CHECK(agreed_phase(Phase::kCorrugated, Phase::kFlattened) == Phase::kUndetermined);
  CHECK(agreed_phase(Phase::kMarginal, Phase::kCorrugated) == Phase::kUndetermined);
  CHECK(agreed_phase(Phase::kFlattened, Phase::kMarginal) == Phase::kUndetermined);

  // The same growth on two grids: the coarse one's ripple is above the tolerance, the fine
  // one's below, so the label is the grid's and not the physics'.
  const std::vector<double> coarse{1.0, 1.0, 1.1, 1.1 - 5e-4, 1.2};
  const std::vector<double> fine{1.0, 1.0, 1.1, 1.1 - 1e-4, 1.2};
  REQUIRE(classify(coarse) == Phase::kMarginal);
  REQUIRE(classify(fine) == Phase::kCorrugated);
  CHECK(agreed_phase(classify(coarse), classify(fine)) == Phase::kUndetermined);
  CHECK(agreed_phase(classify(fine), classify(fine)) == Phase::kCorrugated);
  CHECK(std::string(washboard::sim::to_string(Phase::kUndetermined)) == "undetermined");
}
