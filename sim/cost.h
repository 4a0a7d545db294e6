// What a run will cost, known before it starts, so that one that would take absurd time or
// memory can be refused up front.
//
// The explicit schemes (maccormack, heun-central) take a fixed number of steps, which the
// run's plan gives (sim/run_plan.h RunPlan::steps) with its grid and memory: the paper's
// default case (104 cells, 1 m, 10 m/s, courant 0.5, 3600 s) is 7.5e6 steps and 7.8e8 cell
// updates. The quasi-static solver's steps are adaptive and cannot be known in advance:
// quasi_static_work estimates them from the road at t = 0. The characteristics (docs/model.md
// §2.11) step dt = dx (courant 1), each cell update costing kCharacteristicsCellCost
// MacCormack updates (measured; RunPlan::cost_per_cell_update).
#pragma once

#include "sim/parameters.h"

namespace washboard::sim {

// The road and its loading at t = 0 as the quasi-static solver starts from them, for the
// budget's estimate of its work and its check of the model's domain (quasi_static_work;
// sim/solver.h quasi_static_start computes it): the
// stiffest cell's rate (its row of the Jacobian of dH/dt: the softness terms and the contact
// force's coupling of the cell to itself), which an explicit step must resolve, the fastest
// settlement, and the road's heights and slopes.
struct QuasiStaticStart {
  int cells = 0;
  double time_unit_s = 0, height_unit_m = 0;  // 1 / omega0, g / omega0^2 of the first class
  double stiffness_per_s = 0;                 // max_j |J_jj| [1/s]
  double settlement_rate_m_s = 0;             // max_j |dH/dt|
  double max_height_m = 0, rms_m = 0;         // of H0 (rms about its mean)
  double max_slope = 0;                       // max_j |H0_{j+1} - H0_j| / dx
  bool implicit_available = false;            // the grid is small enough for backward Euler
  bool rosenbrock_available = false;  // few enough stiff cells for the Rosenbrock integrator
};
inline constexpr double kCharacteristicsCellCost = 2.0;
inline constexpr double kCharacteristicsUnilateralCellCost = 2.7;

// The quasi-static solver's work, estimated from the road at t = 0 (docs/model.md §5). The
// road settles as the softness law's exponential lets it, about evenly in log t, from the
// settling time tau = max |H0| / max |dH/dt| on: the transient's steps grow as ln(1 + T/tau),
//   steps = events + kQuasiStaticStepsPerEFold * ln(1 + T / tau)
//           + duration_s * stiffness_per_s / 3.3   (stiff, and no integrator takes over)
// Dormand-Prince's step is held below its stability boundary 3.3 / (the stiffest cell's
// rate) for as long as the stiffness lasts, and the estimate takes it to last the whole run,
// unless the run can hand a stiff stretch over to the Rosenbrock integrator (few stiff
// cells) or the implicit one (a small grid). An evaluation of dH/dt costs one per cell and
// class; a DP5 step six.
inline constexpr double kQuasiStaticStepsPerEFold = 200;
// An evaluation's FFTs (the steady response Z of H, forward and back) cost N log2 N, its
// contact loop N: fft_work weighs each cell evaluation by log2 N, the measure the budget's
// time estimate is calibrated on (config/budget.h, docs/model.md §5).
struct QuasiStaticWork {
  double steps = 0;
  double cell_evaluations = 0;
  double fft_work = 0;           // cell_evaluations x log2(max(cells, 2))
  bool stiffness_bound = false;  // the stiffness term is the larger
};
QuasiStaticWork quasi_static_work(const QuasiStaticStart& start, const SolverOptions& solver,
                                  std::size_t snapshots, std::size_t classes);

}  // namespace washboard::sim
