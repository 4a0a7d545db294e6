// Quasi-static solver (ours, docs/model.md §2.4 c): Z relaxes on 1/Gamma (10-100 units), H on
// 1/mu (hundreds or more), so Z is replaced by its exact periodic steady response to the
// current H. A steady profile moving under the vehicle has D/Dt = d/dx, so eq. (A2) gives,
// for H = H_k e^{ikx}, (1 - k^2 + 2i Gamma k) Z_k = (1 + 2i Gamma k) H_k. With FFTW's
// convention (inverse transform sums X_m e^{+2 pi i m j / N}) mode m has k = 2 pi m / L.
// Only H_t = -mu(H) max(0, 1 + H - Z[H]) is stepped, by Dormand-Prince 5(4) with error
// control (SolverOptions::rtol, relative to max |H|: H crosses zero, so a per-cell
// relative error would be meaningless). When a stiff softness law collapses that step size
// (WorkBudget), the rest of the run is stepped by backward Euler (integrate_implicit); the
// paper's cases never get there, so their results are the explicit integrator's.
#include <fftw3.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>

#include "core/fftw_planner.h"
#include "sim/detail/model.h"

namespace washboard::sim::detail {
namespace {

// The bound on one run's work (RunControl): attempted steps, and cells x evaluations of
// dH/dt (six per explicit attempt; an implicit one is costed by its LU factorisation too).
// Stiffness shows as a step size that shrinks until the run would need far more than its
// budget: the explicit integrator then hands over to the implicit one, and when that one
// collapses too, or at the latest when the budget is used up, the run stops with the time
// reached, the step size and the largest softness rate.
class WorkBudget {
 public:
  WorkBudget(const Model& m, const RunControl& control, double T) : m_(m), T_(T) {
    if (control.max_steps > 0) max_attempts_ = control.max_steps;
    if (control.max_cell_evaluations > 0) max_evaluations_ = control.max_cell_evaluations;
    cost_ = 6.0 * m.cells * std::max<std::size_t>(1, m.mixture.size());
  }

  // From now on an attempt costs this many cell evaluations; the collapse test restarts.
  void restart(double per_attempt, double t) {
    cost_ = per_attempt;
    since_restart_ = 0;
    window_t_ = t;
    progress_ = 0;
  }

  // Work beyond an attempt's fixed cost, in cell evaluations (checked at the next attempt).
  void charge(double evaluations) { evaluations_ += evaluations; }

  // Counts one attempted step (throws when the budget is used up); true when the step size
  // has collapsed.
  bool attempt(double t, double h, const double* H) {
    ++attempts_;
    ++since_restart_;
    evaluations_ += cost_;
    if (attempts_ > max_attempts_ || evaluations_ > max_evaluations_) {
      fail(t, h, H,
           "the run budget of " + sci(std::min(max_attempts_, max_evaluations_ / cost_)) +
               " attempted steps (" + sci(std::min(max_evaluations_, max_attempts_ * cost_)) +
               " cell evaluations) is used up");
    }
    if (since_restart_ % kWindow != 0) return false;
    // The progress of the last window, growing from window to window as it did from the one
    // before, would need this many more attempts; far beyond what is left, the step size has
    // collapsed: waiting out the budget is pointless. (Steps that grow geometrically, as
    // they do through the logarithmic settling a stiff law starts with, do not count.)
    const double previous = progress_;
    progress_ = t - window_t_;
    window_t_ = t;
    const double ratio = previous > 0 ? progress_ / previous : 1.0;
    if (!(progress_ > 0)) {
      needed_ = HUGE_VAL;
    } else if (ratio > 1.001) {
      const double windows =
          std::log1p((T_ - t) * (ratio - 1) / (progress_ * ratio)) / std::log(ratio);
      needed_ = windows * kWindow;
    } else {
      needed_ = (T_ - t) / progress_ * kWindow;
    }
    left_ = std::min({max_attempts_ - static_cast<double>(attempts_),
                      (max_evaluations_ - evaluations_) / cost_, kUnbudgeted});
    return needed_ > kCollapse * left_;
  }

  // Past any start-up transient of the present integrator.
  bool settled() const { return since_restart_ >= kMinAttempts; }

  [[noreturn]] void collapsed(double t, double h, const double* H) const {
    fail(t, h, H,
         progress_ > 0 ? "the step size collapsed: at the rate of the last " +
                             std::to_string(kWindow) + " steps the run would need " + sci(needed_) +
                             " more, beyond its budget of " + sci(left_)
                       : "the step size collapsed: no progress in the last " +
                             std::to_string(kWindow) + " steps");
  }

 private:
  static constexpr long long kWindow = 1024;
  static constexpr long long kMinAttempts = 16 * kWindow;
  static constexpr double kCollapse = 100;
  // Without a budget (RunControl's limits 0), as if this many attempts were left: a run that
  // would need 100x more has collapsed all the same.
  static constexpr double kUnbudgeted = 1e7;

  static std::string sci(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return buffer;
  }

  [[noreturn]] void fail(double t, double h, const double* H, const std::string& why) const {
    double mu_max = 0;
    for (int j = 0; j < m_.cells; ++j) {
      const double a = H[j] - m_.softness_shift[j];
      double mu = m_.mixture.empty() ? m_.softness.mu(a) : 0.0;
      for (const ClassTerms& k : m_.mixture) mu += k.softness.mu(a);
      mu_max = std::max(mu_max, mu);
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
  double max_attempts_ = HUGE_VAL, max_evaluations_ = HUGE_VAL;
  long long attempts_ = 0, since_restart_ = 0;
  double evaluations_ = 0, window_t_ = 0;
  double progress_ = 0, needed_ = 0, left_ = 0;
};

// Z of H for the vehicle (operator()) or for every class of a mixture (all()). A class of
// speed u, frequency ratio squared r2 and damping 2 Gamma (in the first class's units) has
// (r2 - u^2 k^2 + 2i Gamma u k) Z_k = (r2 + 2i Gamma u k) H_k; the first class's response,
// which snapshots record, is the one-vehicle formula.
class SteadyResponse {
 public:
  explicit SteadyResponse(const Model& m) : n_(m.cells), modes_(m.cells / 2 + 1) {
    in_ = fftw_alloc_real(n_);
    spec_ = fftw_alloc_complex(modes_);
    product_ = fftw_alloc_complex(modes_);
    out_ = fftw_alloc_real(n_);
    {
      std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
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
    for (const ClassTerms& c : m.mixture) {
      std::vector<double> re(modes_), im(modes_);
      for (int k = 0; k < modes_; ++k) {
        const double kk = 2.0 * std::numbers::pi * k / m.length;
        const std::complex<double> damp(0.0, c.two_gamma * c.u * kk);
        const std::complex<double> t =
            (c.r2 + damp) / (c.r2 - c.u * c.u * kk * kk + damp) / static_cast<double>(n_);
        re[k] = t.real();
        im[k] = t.imag();
      }
      class_tr_.push_back(std::move(re));
      class_ti_.push_back(std::move(im));
    }
  }
  ~SteadyResponse() {
    {
      std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
      fftw_destroy_plan(forward_);
      fftw_destroy_plan(backward_);
    }
    fftw_free(in_);
    fftw_free(spec_);
    fftw_free(product_);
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

  // Z of every class of the mixture into Z[c] (fftw_alloc'ed): one forward transform.
  void all(const double* H, double* const* Z) {
    std::copy(H, H + n_, in_);
    fftw_execute(forward_);
    for (std::size_t c = 0; c < class_tr_.size(); ++c) {
      const double* tr = class_tr_[c].data();
      const double* ti = class_ti_[c].data();
      for (int k = 0; k < modes_; ++k) {
        const double re = spec_[k][0], im = spec_[k][1];
        product_[k][0] = re * tr[k] - im * ti[k];
        product_[k][1] = re * ti[k] + im * tr[k];
      }
      // The same sizes and alignment as the plan's arrays (fftw_alloc): new-array execute.
      fftw_execute_dft_c2r(backward_, product_, Z[c]);
    }
  }

 private:
  int n_, modes_;
  double* in_;
  fftw_complex* spec_;
  fftw_complex* product_;
  double* out_;
  fftw_plan forward_, backward_;
  std::vector<double> tr_, ti_;  // T(k) / N
  std::vector<std::vector<double>> class_tr_, class_ti_;
};

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// A step both integrators accepted: its length, how much longer the next may be (before
// the cap of 5x), whether it was clipped to meet the next event, and what to say if it is
// too short to advance t.
struct Accepted {
  double step, grow;
  bool clipped;
  const char* underflow;
};

// The bookkeeping of an accepted step, the same for both integrators: t advances (onto the
// event exactly when clipped to it), `next` becomes H, the event's output is recorded (or a
// watched change noted), and h becomes the next proposal; a clipped step, shortened only to
// meet the event, says nothing about the step the error allows, so it keeps a longer h.
void accept_step(const Model& model, Recorder& recorder, SteadyResponse& response,
                 const Accepted& a, std::vector<double>& H, std::vector<double>& next, double& t,
                 double& h, std::size_t& e, long long& steps) {
  // A clipped step may be as short as the gap left before an event; any other this short
  // would add nothing to t.
  if (!a.clipped && !(a.step >= 1e-12 * std::max(1.0, t))) {
    throw_unstable("quasi-static", t, steps, model, a.underflow);
  }
  t = a.clipped ? recorder.event_times()[e] : t + a.step;
  H.swap(next);
  ++steps;
  if (a.clipped) {
    if (!(max_abs(H) <= kAbsurd)) {
      throw_unstable("quasi-static", t, steps, model, "non-finite or absurd heights");
    }
    recorder.record(e, H.data(), response(H.data()));
    ++e;
  } else if (recorder.watching()) {
    recorder.watch(t, H.data());
  }
  const double longer = a.step * std::min(5.0, a.grow);
  h = a.clipped ? std::max(h, longer) : longer;
}

// Above this many cells (the paper's grid) the implicit integrator is not used: on 128 cells
// its Newton iteration, crossing the kink of max(0, F) at many crest cells, was measured
// 50x slower per unit of road time, and its dense LU grows as n^3. A run whose explicit
// step collapses on a finer grid stops (WorkBudget) instead.
constexpr int kMaxImplicitCells = 64;

// The rest of a stiff run, from time t with the heights H, next event e and proposed step h,
// by backward Euler: X = H + step f(X), f(H) = -mu(a) max(0, 1 + H - Z[H]), solved by Newton's
// method with the exact Jacobian (Z[H] the circulant steady response, so
// J = -diag(mu' F+ + mu [F > 0]) + diag(mu [F > 0]) C) and a backtracking line search. A stiff
// law makes mu huge where the tyre presses: there H settles until the contact force F is
// nearly 0 and stays on the kink of max(0, F), which an explicit or Rosenbrock step must
// resolve at the rate mu for ever after; the implicit equation lands on it instead. Local
// error step / 2 |f(X) - f(H)| (first order), relative to max |H| as the explicit one.
void integrate_implicit(const Model& model, const SolverOptions& options, const RunControl& control,
                        Recorder& recorder, SteadyResponse& response, WorkBudget& budget,
                        std::vector<double>& H, double t, double h, std::size_t e,
                        long long& steps) {
  const int n = model.cells;
  std::vector<double> unit(n, 0.0);
  unit[0] = 1.0;
  const double* z0 = response(unit.data());
  const std::vector<double> kernel(z0, z0 + n);  // Z_j = sum_i kernel[(j - i) mod n] H_i
  const Softness soft = model.softness;
  const double* shift = model.softness_shift.data();
  std::vector<double> f(n), f0(n), diag(n), coupling(n), scale(n), X(n), trial(n), r(n);
  auto evaluate = [&](const double* Hp, std::vector<double>& out, bool jacobian) {
    const double* Z = response(Hp);
    for (int j = 0; j < n; ++j) {
      const double a = Hp[j] - shift[j];
      const double mu = soft.mu(a), F = 1.0 + Hp[j] - Z[j];
      const bool touching = F > 0.0;
      out[j] = touching ? -mu * F : 0.0;
      if (jacobian) {
        const double slope = a > soft.a_cross ? soft.slope_a : soft.slope_b;
        coupling[j] = touching ? mu : 0.0;
        diag[j] = touching ? mu * (slope * F + 1.0) : 0.0;
      }
    }
  };
  // The residual of X = H + step f(X), each row divided by 1 + step |d f_j / d X_j| at H.
  auto residual = [&](const std::vector<double>& Xp, double step, std::vector<double>& out) {
    evaluate(Xp.data(), f, false);
    double worst = 0;
    for (int j = 0; j < n; ++j) {
      out[j] = (Xp[j] - H[j] - step * f[j]) * scale[j];
      const double a = std::fabs(out[j]);
      worst = a > worst || a != a ? a : worst;
    }
    return worst;
  };

  Eigen::MatrixXd W(n, n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  Eigen::VectorXd rhs(n), delta(n);
  const std::vector<double>& events = recorder.event_times();
  constexpr int kNewtonIterations = 10;
  // Costs in cell evaluations of dH/dt (about 20 ns each): a residual is one per cell, an LU
  // factorisation about n^3 / 100.
  const double lu_cost = std::pow(static_cast<double>(n), 3) / 100.0;
  budget.restart(2.0 * n, t);
  while (e < events.size()) {
    check_stop(control, "quasi-static", t, model);
    if (budget.attempt(t, h, H.data()) && budget.settled()) budget.collapsed(t, h, H.data());
    const bool clipped = t + h >= events[e] * (1 - 1e-14);
    const double step = clipped ? events[e] - t : h;
    const double tol = options.rtol * std::max(max_abs(H), 1e-300);
    evaluate(H.data(), f0, true);
    for (int j = 0; j < n; ++j) scale[j] = 1.0 / (1.0 + step * diag[j]);
    X = H;
    double res = residual(X, step, r);
    bool converged = false;
    // The Jacobian is factorised again only when an iteration fell short of a fourfold
    // reduction of the residual: the factorisation is the cost of a step.
    bool refresh = true;
    for (int it = 0; it < kNewtonIterations && std::isfinite(res); ++it) {
      if (refresh) {
        evaluate(X.data(), f, true);
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            W(j, i) = -step * coupling[j] * kernel[(j - i + n) % n] * scale[j];
          }
        }
        for (int j = 0; j < n; ++j) W(j, j) += (1.0 + step * diag[j]) * scale[j];
        lu.compute(W);
        budget.charge(lu_cost + n);
      }
      residual(X, step, r);
      for (int j = 0; j < n; ++j) rhs[j] = -r[j];
      delta = lu.solve(rhs);
      double lambda = 1.0, next = HUGE_VAL;
      for (int halving = 0; halving < 8; ++halving, lambda *= 0.5) {
        for (int j = 0; j < n; ++j) trial[j] = X[j] + lambda * delta[j];
        next = residual(trial, step, r);
        budget.charge(n);
        if (next <= (1.0 - 1e-4 * lambda) * res) break;
      }
      X.swap(trial);
      refresh = !(next <= 0.25 * res);
      res = next;
      if (lambda * delta.cwiseAbs().maxCoeff() <= 1e-3 * tol && res <= 1e-2 * tol) {
        converged = true;
        break;
      }
    }
    double err = HUGE_VAL;
    if (converged) {
      evaluate(X.data(), f, false);
      err = 0;
      for (int j = 0; j < n; ++j) {
        const double a = 0.5 * step * std::fabs(f[j] - f0[j]);
        err = a > err || a != a ? a : err;
      }
      err /= options.rtol * std::max({max_abs(H), max_abs(X), 1e-300});
    }
    if (err <= 1.0) {
      const double grow = err > 0 ? 0.9 / std::sqrt(err) : 5.0;
      accept_step(model, recorder, response,
                  {step, grow, clipped, "step size underflow (implicit)"}, H, X, t, h, e, steps);
    } else {
      h = step * (std::isfinite(err) ? std::max(0.2, 0.9 / std::sqrt(err)) : 0.25);
      if (h < 1e-12 * std::max(1.0, t)) {
        throw_unstable("quasi-static", t, steps, model,
                       converged ? "step size underflow (implicit)"
                                 : "the implicit step's Newton iteration did not converge");
      }
    }
  }
}

}  // namespace

void run_quasi_static(const Model& model, const SolverOptions& options, const RunControl& control,
                      Recorder& recorder, RunStats& stats, bool implicit_from_start) {
  const int n = model.cells;
  SteadyResponse response(model);
  const Softness soft = model.softness;
  const double* shift = model.softness_shift.data();

  // A mixture's Z of every class, each buffer from fftw_alloc: FFTW's new-array execute
  // needs the alignment of the plan's arrays, which an offset into one buffer would not keep
  // for every cell count.
  const std::size_t classes = model.mixture.size();
  struct FftwFree {
    void operator()(double* p) const { fftw_free(p); }
  };
  std::vector<std::unique_ptr<double, FftwFree>> mixture_Z;
  std::vector<double*> mixture_out;
  for (std::size_t c = 0; c < classes; ++c) {
    mixture_Z.emplace_back(fftw_alloc_real(n));
    mixture_out.push_back(mixture_Z.back().get());
  }
  auto rhs = [&](const double* H, double* dH) {
    if (classes == 0) {
      const double* __restrict Z = response(H);
      for (int j = 0; j < n; ++j) {
        const double F = 1.0 + H[j] - Z[j];
        dH[j] = -soft.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
      }
      return;
    }
    response.all(H, mixture_out.data());
    std::fill(dH, dH + n, 0.0);
    for (std::size_t c = 0; c < classes; ++c) {
      const ClassTerms& k = model.mixture[c];
      const double* __restrict Z = mixture_out[c];
      for (int j = 0; j < n; ++j) {
        const double F = 1.0 + k.r2 * (H[j] - Z[j]);
        dH[j] -= k.softness.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
      }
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
  if (implicit_from_start) {
    assert(classes == 0);
    integrate_implicit(model, options, control, recorder, response, budget, H, t, h, e, steps);
    e = events.size();
  }
  while (e < events.size()) {
    check_stop(control, "quasi-static", t, model);
    if (budget.attempt(t, h, H.data())) {
      if (n <= kMaxImplicitCells && classes == 0) {
        integrate_implicit(model, options, control, recorder, response, budget, H, t, h, e, steps);
        break;
      }
      if (budget.settled()) budget.collapsed(t, h, H.data());
    }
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
      const double grow = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
      accept_step(model, recorder, response, {step, grow, clipped, "step size underflow"}, H, Hn, t,
                  h, e, steps);
      k1.swap(k7);  // first same as last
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
