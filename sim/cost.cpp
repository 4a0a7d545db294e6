#include "sim/cost.h"

#include <algorithm>
#include <cmath>

namespace washboard::sim {

QuasiStaticWork quasi_static_work(const QuasiStaticStart& start, const SolverOptions& solver,
                                  std::size_t snapshots, std::size_t classes) {
  // Dormand-Prince 5(4)'s stability boundary on the negative real axis.
  constexpr double kStabilityBoundary = 3.3;
  QuasiStaticWork w;
  const double events = solver.outputs + static_cast<double>(snapshots);
  const bool taken_over = start.implicit_available || start.rosenbrock_available;
  const double stiff = taken_over || !(start.stiffness_per_s >= 0)
                           ? 0
                           : solver.duration_s * start.stiffness_per_s / kStabilityBoundary;
  // A flat road (nothing settles differently) has no transient to speak of.
  const double tau_s = start.settlement_rate_m_s > 0 && start.max_height_m > 0
                           ? start.max_height_m / start.settlement_rate_m_s
                           : HUGE_VAL;
  const double transient = kQuasiStaticStepsPerEFold * std::log1p(solver.duration_s / tau_s);
  // A NaN rate (the law overflowing at the road's heights) is a run without end.
  w.steps = std::isnan(start.stiffness_per_s) || std::isnan(tau_s) ? HUGE_VAL
                                                                   : events + transient + stiff;
  w.stiffness_bound = stiff > events + transient;
  w.cell_evaluations =
      6.0 * w.steps * start.cells * static_cast<double>(std::max<std::size_t>(1, classes));
  w.fft_work = w.cell_evaluations * std::log2(std::max(start.cells, 2));
  return w;
}

}  // namespace washboard::sim
