// The phase of a run: what G(t) did after t_1 (docs/model.md §2.4 d).
//
// The paper's words are "increases monotonically during the whole elapsed time". On a grid,
// G(t) carries ripples of the discretisation (the crest moving between grid points, the
// contact patch's edge crossing a cell): a rule that counts every one of them as a change of
// direction is decided by the grid, not by the physics. So the rule takes a tolerance, and
// a run whose label is not the same on a finer grid, or with the other solver, is neither of
// the paper's three phases but undetermined.
#pragma once

#include <vector>

namespace washboard::sim {

enum class Phase { kCorrugated, kFlattened, kMarginal, kUndetermined };

// "corrugated" | "flattened" | "marginal" | "undetermined"
const char* to_string(Phase phase);

// The tolerance of the rule, relative to G(t_1). The default is the numerical error measured
// on the report's phase map (docs/model.md §2.4 d: the median change of G(t)/G(t_1) when the
// grid is refined by 2 is 2.5e-4 to 9e-4; of the tolerances from 1e-6 to 1e-2 tried, none
// makes the labels converge, and 3e-4 flips the fewest with the height reading): changes of G
// smaller than it are not resolved, so they count neither as a change of direction nor as a
// trend.
struct PhaseRule {
  double ripple = 3e-4;
};

// The rule on samples 1..K of G (index 0, t = 0, is left out: the full solver's start-up
// transient), with tol = ripple x G(t_1):
//   corrugated  G never falls more than tol below its running maximum, and G(t_K) > G(t_1) + tol;
//   flattened   G never rises more than tol above its running minimum, and G(t_K) < G(t_1) - tol;
//   marginal    otherwise (also with fewer than two samples after t = 0, or G(t_1) = 0).
// Never undetermined: that takes a second run (agreed_phase).
Phase classify(const std::vector<double>& amplitude_m, const PhaseRule& rule = {});

// The phase two runs of one cell agree on (a coarser and a finer grid, or the two solvers):
// their common label, or undetermined when they differ (or either is).
Phase agreed_phase(Phase a, Phase b);

}  // namespace washboard::sim
