// Speed distributions as vehicle classes (docs/model.md §2.9).
#pragma once

#include <vector>

namespace washboard::sim {

// One node of a speed distribution: a speed and the fraction of the traffic at it.
struct SpeedNode {
  double speed_m_s = 0;
  double weight = 0;
};

// A normal distribution of speeds N(mean, sd^2) as `count` classes: the Gauss-Hermite nodes
// v_k = mean + sqrt(2) sd x_k with weights w_k / sqrt(pi) (Golub-Welsch), which integrate a
// polynomial in v of degree 2 count - 1 against the normal exactly. Truncated at zero: nodes
// at v <= 0 (a vehicle does not drive backwards) are left out, and so are the negligible
// nodes, whose weight is below kNegligibleSpeedWeight of the normal's: far out in the tails
// (64 nodes of N(10, 1) reach down to 0.06 m/s with weight 4e-34), such a node adds nothing
// to the road's loading that the solver's tolerance could see, yet as the slowest class it
// would set the grid (its resonance wavelength; sim/grid.h envelope_vehicle). The others'
// weights are rescaled to sum to 1; `dropped` and `negligible` say how many of each,
// `dropped_weight` and `negligible_weight` what share of the normal they carried. Requires
// mean > 0, sd > 0, 1 <= count <= 64.
inline constexpr double kNegligibleSpeedWeight = 1e-6;
struct SpeedClasses {
  std::vector<SpeedNode> nodes;  // increasing speed
  int dropped = 0;
  double dropped_weight = 0;
  int negligible = 0;
  double negligible_weight = 0;
};
SpeedClasses gauss_hermite_speeds(double mean_m_s, double sd_m_s, int count);

}  // namespace washboard::sim
