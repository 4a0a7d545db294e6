// Quasi-static solver (ours, MODEL.md section 2): Z relaxes on 1/Gamma (10-100 units), H on
// 1/mu (hundreds or more), so Z is replaced by its exact periodic steady response to the
// current H. A steady profile moving under the vehicle has D/Dt = d/dx, so eq. (A2) gives,
// for H = H_k e^{ikx}, (1 - k^2 + 2i Gamma k) Z_k = (1 + 2i Gamma k) H_k. With FFTW's
// convention (inverse transform sums X_m e^{+2 pi i m j / N}) mode m has k = 2 pi m / L.
// Only H_t = -mu(H) max(0, 1 + H - Z[H]) is stepped, by Dormand-Prince 5(4) with error
// control (SolverOptions::rtol, relative to max |H|: H crosses zero, so a per-cell
// relative error would be meaningless).
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>

#include "sim/model.h"

namespace washboard::sim::detail {
namespace {

// The bound on one run's work (RunControl): attempted steps, and cells x evaluations of
// dH/dt (six per attempt). Stiffness shows as a step size that shrinks until the run would
// need far more than its budget: the run stops then, or at the latest when the budget is
// used up, with the time reached, the step size and the largest softness rate.
class WorkBudget {
 public:
  WorkBudget(const Model& m, const RunControl& control, double T)
      : m_(m), T_(T), cost_(6.0 * m.cells) {
    if (control.max_steps > 0) max_attempts_ = control.max_steps;
    if (control.max_cell_evaluations > 0) {
      max_attempts_ = std::min(max_attempts_, control.max_cell_evaluations / cost_);
    }
  }

  void attempt(double t, double h, const double* H) {
    ++attempts_;
    if (attempts_ > max_attempts_) {
      fail(t, h, H,
           "the run budget of " + sci(max_attempts_) + " attempted steps (" +
               sci(max_attempts_ * cost_) + " cell evaluations) is used up");
    }
    if (attempts_ % kWindow != 0) return;
    // The step size of the last window, kept up, would need this many more attempts; far
    // beyond what is left, the step size has collapsed: waiting out the budget is pointless.
    const double progress = t - window_t_;
    window_t_ = t;
    const double needed = progress > 0 ? (T_ - t) / progress * kWindow : HUGE_VAL;
    const double left = max_attempts_ - static_cast<double>(attempts_);
    if (attempts_ >= kMinAttempts && needed > kCollapse * left) {
      fail(t, h, H,
           progress > 0 ? "the step size collapsed: at the rate of the last " +
                              std::to_string(kWindow) + " steps the run would need " + sci(needed) +
                              " more, beyond its budget of " + sci(max_attempts_)
                        : "the step size collapsed: no progress in the last " +
                              std::to_string(kWindow) + " steps");
    }
  }

 private:
  static constexpr long long kWindow = 1024;
  static constexpr long long kMinAttempts = 16 * kWindow;  // past any start-up transient
  static constexpr double kCollapse = 100;

  static std::string sci(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return buffer;
  }

  [[noreturn]] void fail(double t, double h, const double* H, const std::string& why) const {
    double mu_max = 0;
    for (int j = 0; j < m_.cells; ++j) {
      mu_max = std::max(mu_max, m_.softness.mu(H[j] - m_.softness_shift[j]));
    }
    std::ostringstream msg;
    msg.precision(3);
    msg << "quasi-static run stopped at t = " << t * m_.time_unit_s << " s of "
        << T_ * m_.time_unit_s << " s (step size " << h * m_.time_unit_s << " s after " << attempts_
        << " attempts): " << why << "; the H equation is too stiff (softness rate "
        << "mu up to " << mu_max / m_.time_unit_s
        << " /s at the road's present heights): check the softness law";
    throw SolverError(msg.str());
  }

  const Model& m_;
  double T_, cost_;
  double max_attempts_ = HUGE_VAL;
  long long attempts_ = 0;
  double window_t_ = 0;
};

// FFTW's planner is not thread-safe, and sweeps run cases in parallel; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

class SteadyResponse {
 public:
  explicit SteadyResponse(const Model& m) : n_(m.cells), modes_(m.cells / 2 + 1) {
    in_ = fftw_alloc_real(n_);
    spec_ = fftw_alloc_complex(modes_);
    out_ = fftw_alloc_real(n_);
    {
      std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      forward_ = fftw_plan_dft_r2c_1d(n_, in_, spec_, FFTW_ESTIMATE);
      backward_ = fftw_plan_dft_c2r_1d(n_, spec_, out_, FFTW_ESTIMATE);
    }
    tr_.resize(modes_);
    ti_.resize(modes_);
    for (int k = 0; k < modes_; ++k) {
      const double kk = 2.0 * std::numbers::pi * k / m.length;
      const std::complex<double> i2gk(0.0, 2.0 * m.gamma * kk);
      // 1/N: FFTW's transforms are unnormalised.
      const std::complex<double> t =
          (1.0 + i2gk) / (1.0 - kk * kk + i2gk) / static_cast<double>(n_);
      tr_[k] = t.real();
      ti_[k] = t.imag();
    }
  }
  ~SteadyResponse() {
    {
      std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      fftw_destroy_plan(forward_);
      fftw_destroy_plan(backward_);
    }
    fftw_free(in_);
    fftw_free(spec_);
    fftw_free(out_);
  }
  SteadyResponse(const SteadyResponse&) = delete;
  SteadyResponse& operator=(const SteadyResponse&) = delete;

  // Z of H; the returned buffer is overwritten by the next call.
  const double* operator()(const double* H) {
    std::copy(H, H + n_, in_);
    fftw_execute(forward_);
    // By hand: std::complex's operator* checks for inf/NaN and calls __muldc3.
    for (int k = 0; k < modes_; ++k) {
      const double re = spec_[k][0], im = spec_[k][1];
      spec_[k][0] = re * tr_[k] - im * ti_[k];
      spec_[k][1] = re * ti_[k] + im * tr_[k];
    }
    fftw_execute(backward_);
    return out_;
  }

 private:
  int n_, modes_;
  double* in_;
  fftw_complex* spec_;
  double* out_;
  fftw_plan forward_, backward_;
  std::vector<double> tr_, ti_;  // T(k) / N
};

}  // namespace

void run_quasi_static(const Model& model, const SolverOptions& options, const RunControl& control,
                      Recorder& recorder, RunStats& stats) {
  const int n = model.cells;
  SteadyResponse response(model);
  const Softness soft = model.softness;
  const double* shift = model.softness_shift.data();

  auto rhs = [&](const double* H, double* dH) {
    const double* __restrict Z = response(H);
    for (int j = 0; j < n; ++j) {
      const double F = 1.0 + H[j] - Z[j];
      dH[j] = -soft.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
    }
  };

  // Dormand-Prince 5(4) tableau; the last stage is the next step's first (FSAL).
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  std::vector<double> H(model.H0), Hn(n), tmp(n), k1(n), k2(n), k3(n), k4(n), k5(n), k6(n), k7(n);
  recorder.record_initial(H.data(), response(H.data()));
  rhs(H.data(), k1.data());
  if (!std::isfinite(max_abs_or_inf(k1.data(), n))) {
    throw_unstable("quasi-static", 0, 0, model,
                   "dH/dt is not finite at the start (the softness law's c overflows at the "
                   "road's heights): check the softness law");
  }

  const double rtol = options.rtol;
  auto max_abs = [n](const std::vector<double>& v) {
    double m = 0;
    for (int j = 0; j < n; ++j) m = std::max(m, std::fabs(v[j]));
    return m;
  };
  const double T = recorder.event_times().back();
  // A flat road (h0 = 0) has no height scale: without a floor the first step would be 0 and
  // every later one too (0 * growth), an endless loop. One vertical unit is the model's scale.
  const double height_scale = max_abs(H) > 0 ? max_abs(H) : 1.0;
  double h = std::min(T, 0.01 * height_scale / std::max(max_abs(k1), 1e-300));
  double t = 0;
  long long steps = 0;
  const std::vector<double>& events = recorder.event_times();
  WorkBudget budget(model, control, T);
  std::size_t e = 0;
  while (e < events.size()) {
    check_stop(control, "quasi-static", t, model);
    budget.attempt(t, h, H.data());
    const bool clipped = t + h >= events[e] * (1 - 1e-14);
    const double step = clipped ? events[e] - t : h;
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * a21 * k1[j];
    rhs(tmp.data(), k2.data());
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * (a31 * k1[j] + a32 * k2[j]);
    rhs(tmp.data(), k3.data());
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * (a41 * k1[j] + a42 * k2[j] + a43 * k3[j]);
    rhs(tmp.data(), k4.data());
    for (int j = 0; j < n; ++j) {
      tmp[j] = H[j] + step * (a51 * k1[j] + a52 * k2[j] + a53 * k3[j] + a54 * k4[j]);
    }
    rhs(tmp.data(), k5.data());
    for (int j = 0; j < n; ++j) {
      tmp[j] = H[j] + step * (a61 * k1[j] + a62 * k2[j] + a63 * k3[j] + a64 * k4[j] + a65 * k5[j]);
    }
    rhs(tmp.data(), k6.data());
    for (int j = 0; j < n; ++j) {
      Hn[j] = H[j] + step * (b1 * k1[j] + b3 * k3[j] + b4 * k4[j] + b5 * k5[j] + b6 * k6[j]);
    }
    rhs(Hn.data(), k7.data());
    double err = 0;
    for (int j = 0; j < n; ++j) {
      const double d =
          step * (e1 * k1[j] + e3 * k3[j] + e4 * k4[j] + e5 * k5[j] + e6 * k6[j] + e7 * k7[j]);
      const double a = std::fabs(d);
      err = a > err || a != a ? a : err;  // a NaN must reject the step, not vanish in max
    }
    err /= rtol * std::max({max_abs(H), max_abs(Hn), 1e-300});
    if (err <= 1.0) {
      // A clipped step may be as short as the gap left before an event; any other this
      // short would add nothing to t.
      if (!clipped && !(step >= 1e-12 * std::max(1.0, t))) {
        throw_unstable("quasi-static", t, steps, model, "step size underflow");
      }
      t = clipped ? events[e] : t + step;
      H.swap(Hn);
      k1.swap(k7);
      ++steps;
      if (clipped) {
        if (!(max_abs(H) <= kAbsurd)) {
          throw_unstable("quasi-static", t, steps, model, "non-finite or absurd heights");
        }
        recorder.record(e, H.data(), response(H.data()));
        ++e;
      } else if (recorder.watching()) {
        recorder.watch(t, H.data());
      }
      const double grow = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
      // A clipped step says nothing about the step the error allows: keep the proposal.
      h = clipped ? std::max(h, step * std::min(5.0, grow)) : step * std::min(5.0, grow);
    } else {
      const double shrink = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.2;
      h = step * shrink;
      if (h < 1e-12 * std::max(1.0, t)) {
        throw_unstable("quasi-static", t, steps, model,
                       std::isfinite(err) ? "step size underflow" : "non-finite heights");
      }
    }
  }
  stats.steps = steps;
  stats.cell_updates = steps * n;
}

}  // namespace washboard::sim::detail
