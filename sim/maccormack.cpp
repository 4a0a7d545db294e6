// MacCormack for the full system (docs/model.md §2.2 and §2.4 c):
//   H_t = -mu F,  Z_t = -Z_x + Y,  Y_t = -Y_x - 2 Gamma Y + 2 Gamma H_t + 2 Gamma H_x - (Z - H)
// predictor with forward differences, corrector with backward differences, then the average.
// Second order, stable for Courant number <= 1 (advection speed 1 in these units). The step
// loop itself is in maccormack_kernel.inc.
#include <algorithm>
#include <cmath>

#include "sim/detail/maccormack_kernel.h"
#include "sim/detail/model.h"

namespace washboard::sim::detail {

void run_maccormack(const Model& model, const SolverOptions& options, const RunControl& control,
                    Recorder& recorder, RunStats& stats) {
  const int n = model.cells;
  std::vector<double> H(n + 2), Z(n + 2), Y(n + 2), Hs(n + 2), Zs(n + 2), Ys(n + 2), shift(n + 2);
  for (int j = 0; j < n; ++j) {
    H[j + 1] = Z[j + 1] = model.H0[j];
    shift[j + 1] = model.softness_shift[j];
  }
  const MacCormackArrays arrays{n,         H.data(),  Z.data(),  Y.data(),
                                Hs.data(), Zs.data(), Ys.data(), shift.data()};
  const MacCormackKernel kernel = maccormack_kernel();
  recorder.record_initial(&H[1], &Z[1]);

  const double dt_max = options.courant * model.dx;
  explicit_steps_within_budget("maccormack", recorder.event_times(), dt_max, model, control);
  // Checking every step would cost more than the step; a blow-up of a stable scheme is
  // still caught long before it turns into NaN everywhere. On a large grid, more often:
  // the check is also where a stop request is seen (about every 10 ms).
  const long long kCheckEvery = std::clamp<long long>(kCellUpdatesPerCheck / n, 1, 1024);
  // Until G has halved (if it does), the recorder watches G this often: a few hundredths of
  // a second of road time, at the cost of one pass over H per 64 steps.
  constexpr long long kWatchEvery = 64;
  double t = 0;
  long long steps = 0;
  auto check = [&](double now) {
    const double worst =
        std::max({max_abs_or_inf(&H[1], n), max_abs_or_inf(&Z[1], n), max_abs_or_inf(&Y[1], n)});
    if (!(worst <= kAbsurd)) {
      throw_unstable(
          "maccormack", now, steps, model,
          std::isfinite(worst) ? "values beyond 1e6 vertical units" : "non-finite values");
    }
  };
  const std::vector<double>& events = recorder.event_times();
  for (std::size_t e = 0; e < events.size(); ++e) {
    // Equal steps no longer than the Courant limit that land exactly on the event.
    const double span = events[e] - t;
    const long long count = std::max(1LL, static_cast<long long>(std::ceil(span / dt_max)));
    const double dt = span / count;
    const MacCormackConstants k{dt, dt / model.dx, 2.0 * model.gamma,
                                2.0 * model.gamma * dt / model.dx, model.softness};
    for (long long done = 0; done < count;) {
      const long long chunk =
          std::min(recorder.watching() ? kWatchEvery : kCheckEvery, count - done);
      kernel(arrays, k, chunk);
      done += chunk;
      steps += chunk;
      check(t + done * dt);
      check_stop(control, "maccormack", t + done * dt, model);
      if (done < count) recorder.watch(t + done * dt, &H[1]);
    }
    t = events[e];
    recorder.record(e, &H[1], &Z[1]);
  }
  stats.steps = steps;
  stats.cell_updates = steps * n;
}

}  // namespace washboard::sim::detail
