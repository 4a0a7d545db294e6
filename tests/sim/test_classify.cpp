#include <catch2/catch.hpp>

#include "sim/solver.h"

using washboard::sim::classify;
using washboard::sim::Phase;

TEST_CASE("classify: monotone growth after t_1 is corrugated", "[sim][classify]") {
  // Index 0 (t = 0) is left out: a start-up dip before t_1 does not count.
  CHECK(classify({1.0, 0.99, 1.0, 1.1, 1.2}) == Phase::kCorrugated);
  CHECK(classify({1.0, 1.0, 1.0, 1.0, 1.0000001}) == Phase::kCorrugated);
}

TEST_CASE("classify: monotone decay is flattened", "[sim][classify]") {
  CHECK(classify({1.0, 0.9, 0.5, 0.2, 0.1}) == Phase::kFlattened);
  CHECK(classify({1.0, 1.2, 1.1, 1.05}) == Phase::kFlattened);
}

TEST_CASE("classify: changes within 1e-6 relative are not a change of direction",
          "[sim][classify]") {
  CHECK(classify({1.0, 1.0, 1.1, 1.1 * (1 - 5e-7), 1.2}) == Phase::kCorrugated);
  CHECK(classify({1.0, 1.0, 1.1, 1.1 * (1 - 2e-6), 1.2}) == Phase::kMarginal);
  CHECK(classify({1.0, 1.0, 0.9, 0.9 * (1 + 5e-7), 0.8}) == Phase::kFlattened);
}

TEST_CASE("classify: non-monotone or flat is marginal", "[sim][classify]") {
  CHECK(classify({1.0, 1.0, 1.2, 1.1, 1.3}) == Phase::kMarginal);
  CHECK(classify({1.0, 1.0, 0.8, 0.9, 0.7}) == Phase::kMarginal);
  CHECK(classify({1.0, 2.0, 2.0, 2.0}) == Phase::kMarginal);  // ends neither above nor below
  CHECK(classify({1.0, 2.0}) == Phase::kMarginal);            // fewer than two samples
  CHECK(classify({}) == Phase::kMarginal);
}
