#include "sim/phase.h"

#include <algorithm>

namespace washboard::sim {

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kCorrugated:
      return "corrugated";
    case Phase::kFlattened:
      return "flattened";
    case Phase::kMarginal:
      return "marginal";
    case Phase::kUndetermined:
      return "undetermined";
  }
  return "marginal";
}

Phase classify(const std::vector<double>& G, const PhaseRule& rule) {
  if (G.size() < 3 || !(G[1] > 0)) return Phase::kMarginal;
  // Largest fall below the running maximum and rise above the running minimum, in units of
  // G(t_1): the ripple of a grid does not shrink with G as the road flattens.
  double high = G[1], low = G[1], fall = 0, rise = 0;
  for (std::size_t k = 2; k < G.size(); ++k) {
    high = std::max(high, G[k]);
    low = std::min(low, G[k]);
    fall = std::max(fall, high - G[k]);
    rise = std::max(rise, G[k] - low);
  }
  const double tol = rule.ripple * G[1];
  if (fall <= tol && G.back() > G[1] + tol) return Phase::kCorrugated;
  if (rise <= tol && G.back() < G[1] - tol) return Phase::kFlattened;
  return Phase::kMarginal;
}

Phase agreed_phase(Phase a, Phase b) {
  return a == b ? a : Phase::kUndetermined;
}

}  // namespace washboard::sim
