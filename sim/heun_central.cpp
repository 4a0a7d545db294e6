// Appendix B as printed: forward-Euler predictor, Heun corrector, central differences in x.
// Signs of the advection terms follow eqs. (B2) and (B4) (-Z_x, -Y_x); the printed
// difference equations (B6, B7) drop them, which only mirrors the direction of travel.
// The scheme is unstable for advection (|g|^2 = 1 + nu^4 sin^4(theta) / 4 > 1), so every
// step is checked and a blow-up ends the run with SolverError.
#include <algorithm>
#include <cmath>

#include "sim/detail/explicit_march.h"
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

// The scheme's state for the march (sim/detail/explicit_march.h).
class HeunState {
 public:
  explicit HeunState(const Model& m) : m_(m), n_(m.cells), R_(n_), star_(n_), f0_(n_), f1_(n_) {
    for (int j = 0; j < n_; ++j) R_.H[j + 1] = R_.Z[j + 1] = m.H0[j];
  }
  const double* H() const { return &R_.H[1]; }
  const double* Z() const { return &R_.Z[1]; }
  double worst() const {
    return std::max(
        {max_abs_or_inf(&R_.H[1], n_), max_abs_or_inf(&R_.Z[1], n_), max_abs_or_inf(&R_.Y[1], n_)});
  }
  static const char* blown_up(bool finite) {
    return finite ? "|H|, |Z| or |Y| beyond 1e6 vertical units (central differences with Heun "
                    "amplify every mode; use maccormack)"
                  : "non-finite values (central differences with Heun amplify every mode; use "
                    "maccormack)";
  }

  void steps(double dt, long long count) {
    for (long long i = 0; i < count; ++i) {
      rhs(m_, R_, f0_);
      for (int j = 1; j <= n_; ++j) {
        star_.H[j] = R_.H[j] + dt * f0_.H[j];
        star_.Z[j] = R_.Z[j] + dt * f0_.Z[j];
        star_.Y[j] = R_.Y[j] + dt * f0_.Y[j];
      }
      rhs(m_, star_, f1_);
      for (int j = 1; j <= n_; ++j) {
        R_.H[j] += 0.5 * dt * (f0_.H[j] + f1_.H[j]);
        R_.Z[j] += 0.5 * dt * (f0_.Z[j] + f1_.Z[j]);
        R_.Y[j] += 0.5 * dt * (f0_.Y[j] + f1_.Y[j]);
      }
    }
  }

 private:
  const Model& m_;
  int n_;
  Fields R_, star_, f0_, f1_;
};

}  // namespace

void run_heun_central(const Model& model, const SolverOptions& /*options*/,
                      const RunControl& control, Recorder& recorder, RunStats& stats) {
  HeunState state(model);
  recorder.record_initial(state.H(), state.Z());
  const double dt_max = model.dt_max;
  explicit_steps_within_budget("heun-central", recorder.event_times(), model, control);
  // Every step checked: the scheme amplifies every mode, and the run should stop at the
  // step its state leaves the plausible, not a thousand steps later.
  stats.steps = march_explicit("heun-central", model, control, recorder, dt_max, 1, state);
  stats.cell_updates = stats.steps * model.cells;
}

}  // namespace washboard::sim::detail
