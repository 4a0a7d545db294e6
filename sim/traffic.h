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
// at v <= 0 (a vehicle does not drive backwards) are left out and the others' weights
// rescaled to sum to 1; `dropped` says how many, `dropped_weight` what share of the normal
// they carried. Requires mean > 0, sd > 0, 1 <= count <= 64.
struct SpeedClasses {
  std::vector<SpeedNode> nodes;  // increasing speed
  int dropped = 0;
  double dropped_weight = 0;
};
SpeedClasses gauss_hermite_speeds(double mean_m_s, double sd_m_s, int count);

}  // namespace washboard::sim
