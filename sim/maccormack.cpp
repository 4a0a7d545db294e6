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

namespace {

inline double max0(double v) {
  return v > 0.0 ? v : 0.0;
}

// Mixed traffic (docs/model.md §2.9), the one-vehicle scheme for every class c:
//   Z_t = -u Z_x + Y,  Y_t = -u Y_x - 2 Gamma (Y - H_t - u H_x) - r2 (Z - H),
//   H_t = -sum_c mu_c(a) max(0, 1 + r2_c (H - Z_c)),
// predictor forward, corrector backward differences, then the average. Arrays with ghost
// cells as the one-vehicle kernel's (sim/detail/maccormack_kernel.h); per class Z, Y, Zs, Ys.
class MixtureState {
 public:
  explicit MixtureState(const Model& m)
      : n_(m.cells),
        classes_(m.mixture.size()),
        H_(n_ + 2),
        Hs_(n_ + 2),
        f_(n_ + 2),
        shift_(n_ + 2),
        vertical_(4 * classes_ * (n_ + 2), 0.0) {
    for (int j = 0; j < n_; ++j) {
      H_[j + 1] = m.H0[j];
      shift_[j + 1] = m.softness_shift[j];
      for (std::size_t c = 0; c < classes_; ++c) Z(c)[j + 1] = m.H0[j];
    }
  }
  double* H() { return H_.data(); }
  double* Z(std::size_t c) { return &vertical_[(4 * c) * (n_ + 2)]; }
  double* Y(std::size_t c) { return &vertical_[(4 * c + 1) * (n_ + 2)]; }
  double* Zs(std::size_t c) { return &vertical_[(4 * c + 2) * (n_ + 2)]; }
  double* Ys(std::size_t c) { return &vertical_[(4 * c + 3) * (n_ + 2)]; }

  // Largest |value| of the state, infinity if any is NaN.
  double worst() {
    double w = max_abs_or_inf(&H_[1], n_);
    for (std::size_t c = 0; c < classes_; ++c) {
      w = std::max({w, max_abs_or_inf(&Z(c)[1], n_), max_abs_or_inf(&Y(c)[1], n_)});
    }
    return w;
  }

  void steps(const Model& m, double dt, long long count) {
    const double r = dt / m.dx;
    for (long long step = 0; step < count; ++step) {
      H_[n_ + 1] = H_[1];
      for (std::size_t c = 0; c < classes_; ++c) {
        Z(c)[n_ + 1] = Z(c)[1];
        Y(c)[n_ + 1] = Y(c)[1];
      }
      settling(m, H_.data(), false);
      for (int j = 1; j <= n_; ++j) Hs_[j] = H_[j] + dt * f_[j];
      for (std::size_t c = 0; c < classes_; ++c) predictor(m.mixture[c], c, dt, r);
      Hs_[0] = Hs_[n_];
      for (std::size_t c = 0; c < classes_; ++c) {
        Zs(c)[0] = Zs(c)[n_];
        Ys(c)[0] = Ys(c)[n_];
      }
      settling(m, Hs_.data(), true);
      for (std::size_t c = 0; c < classes_; ++c) corrector(m.mixture[c], c, dt, r);
      for (int j = 1; j <= n_; ++j) H_[j] = 0.5 * (H_[j] + (Hs_[j] + dt * f_[j]));
    }
  }

 private:
  // f = H_t of the heights `h` against every class's Z (starred: the predictor's Zs).
  void settling(const Model& m, const double* __restrict h, bool starred) {
    double* __restrict f = f_.data();
    const double* __restrict sh = shift_.data();
    for (int j = 1; j <= n_; ++j) f[j] = 0.0;
    for (std::size_t c = 0; c < classes_; ++c) {
      const ClassTerms& k = m.mixture[c];
      const double* __restrict z = starred ? Zs(c) : Z(c);
      for (int j = 1; j <= n_; ++j) {
        f[j] -= k.softness.mu(h[j] - sh[j]) * max0(1.0 + k.r2 * (h[j] - z[j]));
      }
    }
  }

  void predictor(const ClassTerms& k, std::size_t c, double dt, double r) {
    const double ur = k.u * r, g2 = k.two_gamma, g2ur = k.two_gamma * ur, r2 = k.r2;
    const double* __restrict H = H_.data();
    const double* __restrict f = f_.data();
    const double* __restrict Zc = Z(c);
    const double* __restrict Yc = Y(c);
    double* __restrict Zsc = Zs(c);
    double* __restrict Ysc = Ys(c);
    for (int j = 1; j <= n_; ++j) {
      Zsc[j] = Zc[j] - ur * (Zc[j + 1] - Zc[j]) + dt * Yc[j];
      Ysc[j] = Yc[j] - ur * (Yc[j + 1] - Yc[j]) + g2ur * (H[j + 1] - H[j]) +
               dt * (g2 * (f[j] - Yc[j]) - r2 * (Zc[j] - H[j]));
    }
  }

  void corrector(const ClassTerms& k, std::size_t c, double dt, double r) {
    const double ur = k.u * r, g2 = k.two_gamma, g2ur = k.two_gamma * ur, r2 = k.r2;
    const double* __restrict Hs = Hs_.data();
    const double* __restrict f = f_.data();
    double* __restrict Zc = Z(c);
    double* __restrict Yc = Y(c);
    const double* __restrict Zsc = Zs(c);
    const double* __restrict Ysc = Ys(c);
    for (int j = 1; j <= n_; ++j) {
      const double z = Zsc[j] - ur * (Zsc[j] - Zsc[j - 1]) + dt * Ysc[j];
      const double y = Ysc[j] - ur * (Ysc[j] - Ysc[j - 1]) + g2ur * (Hs[j] - Hs[j - 1]) +
                       dt * (g2 * (f[j] - Ysc[j]) - r2 * (Zsc[j] - Hs[j]));
      Zc[j] = 0.5 * (Zc[j] + z);
      Yc[j] = 0.5 * (Yc[j] + y);
    }
  }

  int n_;
  std::size_t classes_;
  std::vector<double> H_, Hs_, f_, shift_, vertical_;
};

void run_maccormack_mixture(const Model& model, const SolverOptions& options,
                            const RunControl& control, Recorder& recorder, RunStats& stats) {
  const int n = model.cells;
  MixtureState state(model);
  recorder.record_initial(&state.H()[1], &state.Z(0)[1]);
  double fastest = 0;
  for (const ClassTerms& k : model.mixture) fastest = std::max(fastest, k.u);
  const double dt_max = options.courant * model.dx / fastest;
  explicit_steps_within_budget("maccormack", recorder.event_times(), dt_max, model, control);
  const long long per_step = static_cast<long long>(n) * model.mixture.size();
  const long long kCheckEvery = std::clamp<long long>(kCellUpdatesPerCheck / per_step, 1, 1024);
  constexpr long long kWatchEvery = 64;
  double t = 0;
  long long steps = 0;
  const std::vector<double>& events = recorder.event_times();
  for (std::size_t e = 0; e < events.size(); ++e) {
    const double span = events[e] - t;
    const long long count = std::max(1LL, static_cast<long long>(std::ceil(span / dt_max)));
    const double dt = span / count;
    for (long long done = 0; done < count;) {
      const long long chunk =
          std::min(recorder.watching() ? kWatchEvery : kCheckEvery, count - done);
      state.steps(model, dt, chunk);
      done += chunk;
      steps += chunk;
      const double worst = state.worst();
      if (!(worst <= kAbsurd)) {
        throw_unstable(
            "maccormack", t + done * dt, steps, model,
            std::isfinite(worst) ? "values beyond 1e6 vertical units" : "non-finite values");
      }
      check_stop(control, "maccormack", t + done * dt, model);
      if (done < count) recorder.watch(t + done * dt, &state.H()[1]);
    }
    t = events[e];
    recorder.record(e, &state.H()[1], &state.Z(0)[1]);
  }
  stats.steps = steps;
  stats.cell_updates = steps * per_step;
}

}  // namespace

void run_maccormack(const Model& model, const SolverOptions& options, const RunControl& control,
                    Recorder& recorder, RunStats& stats) {
  if (!model.mixture.empty()) {
    run_maccormack_mixture(model, options, control, recorder, stats);
    return;
  }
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
