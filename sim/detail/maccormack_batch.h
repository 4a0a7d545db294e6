// MacCormack for several cells of a sweep that share one grid: the same vehicle, road, law,
// solver options and wavelength, so the same dx, dt, steps and event times; only Gamma (the
// damping) differs. Their states are interleaved, [j][cell], so that the kernel's inner
// loop runs across the cells and vectorises even where one cell's loop over j is short.
// Each cell's arithmetic is the single-cell kernel's, operation for operation, so each
// result is bit for bit run_case's.
#pragma once

#include <cstddef>
#include <vector>

#include "sim/detail/model.h"

namespace washboard::sim::detail {

inline constexpr int kMaxBatch = 8;

// Row j (0..n+1, ghosts as in MacCormackArrays) holds `width` values, cell c at j*width+c.
// width is 4 or 8; lanes past the batch repeat cell 0 and are never read back.
struct MacCormackBatchArrays {
  int n = 0, width = 0;
  double *H = nullptr, *Z = nullptr, *Y = nullptr;
  double *Hs = nullptr, *Zs = nullptr, *Ys = nullptr;
  const double* shift = nullptr;  // one value per row, shared by all cells
};

struct MacCormackBatchConstants {
  double dt = 0, r = 0;
  double two_gamma[kMaxBatch] = {}, two_gamma_r[kMaxBatch] = {};
  Softness softness;
};

void maccormack_batch_steps_baseline(const MacCormackBatchArrays& a,
                                     const MacCormackBatchConstants& k, long long count);
void maccormack_batch_steps_avx2(const MacCormackBatchArrays& a, const MacCormackBatchConstants& k,
                                 long long count);

using MacCormackBatchKernel = void (*)(const MacCormackBatchArrays&,
                                       const MacCormackBatchConstants&, long long);
MacCormackBatchKernel maccormack_batch_kernel();

// run_case for 1..kMaxBatch cases sharing a grid (std::logic_error if they do not). On a
// blow-up, sets `failed` to the index of the case and throws its SolverError, the message
// run_case would give. core::Interrupted and the budget as in run_case.
std::vector<CaseResult> run_maccormack_batch(const Vehicle& vehicle, const Road& road,
                                             const SoftnessLaw& law, const SolverOptions& options,
                                             const std::vector<Case>& cases, std::size_t& failed,
                                             const RunControl& control = {});

}  // namespace washboard::sim::detail
