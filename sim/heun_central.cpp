// Appendix B as printed: forward-Euler predictor, Heun corrector, central differences in x.
// Signs of the advection terms follow eqs. (B2) and (B4) (-Z_x, -Y_x); the printed
// difference equations (B6, B7) drop them, which only mirrors the direction of travel.
// The scheme is unstable for advection (|g|^2 = 1 + nu^4 sin^4(theta) / 4 > 1), so every
// step is checked and a blow-up ends the run with SolverError.
#include <algorithm>
#include <cmath>

#include "sim/detail/model.h"

namespace washboard::sim::detail {
namespace {

struct Fields {
  std::vector<double> H, Z, Y;  // N cells at [1, N], ghosts at [0] and [N+1]
  explicit Fields(int n) : H(n + 2), Z(n + 2), Y(n + 2) {}
  void wrap(int n) {
    for (auto* v : {&H, &Z, &Y}) {
      (*v)[0] = (*v)[n];
      (*v)[n + 1] = (*v)[1];
    }
  }
};

// f(R) of the three equations with central differences.
void rhs(const Model& m, Fields& in, Fields& out) {
  const int n = m.cells;
  in.wrap(n);
  const double inv2dx = 0.5 / m.dx, g2 = 2.0 * m.gamma;
  for (int j = 1; j <= n; ++j) {
    const double F = std::max(0.0, 1.0 + in.H[j] - in.Z[j]);
    const double fH = -m.softness.mu(in.H[j] - m.softness_shift[j - 1]) * F;
    out.H[j] = fH;
    out.Z[j] = -(in.Z[j + 1] - in.Z[j - 1]) * inv2dx + in.Y[j];
    out.Y[j] = -(in.Y[j + 1] - in.Y[j - 1]) * inv2dx - g2 * in.Y[j] + g2 * fH +
               g2 * (in.H[j + 1] - in.H[j - 1]) * inv2dx - (in.Z[j] - in.H[j]);
  }
}

}  // namespace

void run_heun_central(const Model& model, const SolverOptions& options, const RunControl& control,
                      Recorder& recorder, RunStats& stats) {
  const int n = model.cells;
  Fields R(n), star(n), f0(n), f1(n);
  for (int j = 0; j < n; ++j) R.H[j + 1] = R.Z[j + 1] = model.H0[j];
  recorder.record_initial(&R.H[1], &R.Z[1]);
  const double dt_max = options.courant * model.dx;
  explicit_steps_within_budget("heun-central", recorder.event_times(), dt_max, model, control);
  double t = 0;
  long long steps = 0;
  const std::vector<double>& events = recorder.event_times();
  for (std::size_t e = 0; e < events.size(); ++e) {
    const double span = events[e] - t;
    const long long count = std::max(1LL, static_cast<long long>(std::ceil(span / dt_max)));
    const double dt = span / count;
    for (long long i = 0; i < count; ++i) {
      check_stop(control, "heun-central", t + i * dt, model);
      rhs(model, R, f0);
      for (int j = 1; j <= n; ++j) {
        star.H[j] = R.H[j] + dt * f0.H[j];
        star.Z[j] = R.Z[j] + dt * f0.Z[j];
        star.Y[j] = R.Y[j] + dt * f0.Y[j];
      }
      rhs(model, star, f1);
      for (int j = 1; j <= n; ++j) {
        R.H[j] += 0.5 * dt * (f0.H[j] + f1.H[j]);
        R.Z[j] += 0.5 * dt * (f0.Z[j] + f1.Z[j]);
        R.Y[j] += 0.5 * dt * (f0.Y[j] + f1.Y[j]);
      }
      ++steps;
      const double worst = std::max(
          {max_abs_or_inf(&R.H[1], n), max_abs_or_inf(&R.Z[1], n), max_abs_or_inf(&R.Y[1], n)});
      if (!(worst <= kAbsurd)) {
        throw_unstable("heun-central", t + (i + 1) * dt, steps, model,
                       std::isfinite(worst)
                           ? "|H|, |Z| or |Y| beyond 1e6 vertical units (central differences "
                             "with Heun amplify every mode; use maccormack)"
                           : "non-finite values (central differences with Heun amplify every "
                             "mode; use maccormack)");
      }
    }
    t = events[e];
    recorder.record(e, &R.H[1], &R.Z[1]);
  }
  stats.steps = steps;
  stats.cell_updates = steps * n;
}

}  // namespace washboard::sim::detail
