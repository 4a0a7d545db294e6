// Quasi-static solver (ours, docs/model.md §2.4 c): Z relaxes on 1/Gamma (10-100 units), H on
// 1/mu (hundreds or more), so Z is replaced by its exact periodic steady response to the
// current H. A steady profile moving under the vehicle has D/Dt = d/dx, so eq. (A2) gives,
// for H = H_k e^{ikx}, (1 - k^2 + 2i Gamma k) Z_k = (1 + 2i Gamma k) H_k. With FFTW's
// convention (inverse transform sums X_m e^{+2 pi i m j / N}) mode m has k = 2 pi m / L.
// Only H_t = -mu(H) max(0, 1 + H - Z[H]) is stepped, with error control (SolverOptions::rtol,
// relative to max |H|: H crosses zero, so a per-cell relative error would be meaningless).
// Two regimes need two integrators. The start-up transient (cells leaving and regaining
// contact, the kink of max(0, F) crossed again and again) is limited by accuracy, and there
// Dormand-Prince 5(4), of high order, takes the fewest evaluations. After it the road is
// slow but stiff: where the tyre presses F has settled to nearly 0 and H follows it at the
// rate mu, so an explicit step is held to 3.3 / (largest rate) however slowly G changes (the
// paper's 1 h case, 128 cells: 950 of 1142 DP5 attempts). Once DP5 detects that (DOPRI5's
// stiffness test), the linearly implicit Rosenbrock-W method ROS34PW2 takes over
// (integrate_rosenbrock): L-stable, its steps are bounded by its error only, the outputs they
// pass interpolated. When a stiff softness law collapses even that step size (WorkBudget), the
// rest of the run is stepped by backward Euler (integrate_implicit).
#include <fftw3.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>

#include "core/dormand_prince.h"
#include "core/fftw_planner.h"
#include "core/number_text.h"
#include "sim/cost.h"
#include "sim/detail/avx2_clone.h"
#include "sim/detail/contact_kernel.h"
#include "sim/detail/dense_lu.h"
#include "sim/detail/model.h"

namespace washboard::sim::detail {
namespace {

// The bound on one run's work (RunControl): attempted steps, and cells x evaluations of
// dH/dt (six per DP5 attempt, four per Rosenbrock attempt; a Rosenbrock or implicit one is
// costed by its LU factorisation too). Stiffness shows as a step size that shrinks until the
// run would need far more than its budget: the explicit or Rosenbrock integrator then hands
// over to the implicit one, and when that one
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

  static std::string sci(double v) { return core::formatted("%.3g", v); }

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
  WASHBOARD_AVX2_CLONE const double* operator()(const double* H) {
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
  WASHBOARD_AVX2_CLONE void all(const double* H, double* const* Z) {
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

// A step an integrator accepted: its length, how much longer the next may be (before
// the cap of 5x), whether it was clipped to meet the next event, and what to say if it is
// too short to advance t.
struct Accepted {
  double step, grow;
  bool clipped;
  const char* underflow;
};

// The bookkeeping of an accepted step, the same for every integrator: t advances (onto the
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

// dH/dt of the vehicle or of the mixture, and for the Rosenbrock integrator its Jacobian
// J_ji = diag_j [i = j] + sum_c coupling_cj kernel_c[(j - i) mod n] [i != j]: the softness
// terms are local, the contact force couples the cells through each class's circulant steady
// response (kernel_c, its response to a unit height in cell 0).
class Rates {
 public:
  Rates(const Model& m, SteadyResponse& response)
      : m_(m), response_(response), n_(m.cells), classes_(m.mixture.size()) {
    // Each buffer from fftw_alloc: FFTW's new-array execute needs the alignment of the
    // plan's arrays, which an offset into one buffer would not keep for every cell count.
    for (std::size_t c = 0; c < classes_; ++c) {
      buffers_.emplace_back(fftw_alloc_real(n_));
      Z_.push_back(buffers_.back().get());
    }
    std::vector<double> unit(n_, 0.0);
    unit[0] = 1.0;
    if (classes_ == 0) {
      const double* z = response(unit.data());
      kernel_.assign(z, z + n_);
    } else {
      response.all(unit.data(), Z_.data());
      for (double* z : Z_) kernel_.insert(kernel_.end(), z, z + n_);
    }
  }

  // Classes (one for one vehicle): the rows of coupling.
  int terms() const { return std::max<int>(1, static_cast<int>(classes_)); }
  const double* kernel(int c) const { return kernel_.data() + static_cast<std::size_t>(c) * n_; }

  void operator()(const double* H, double* dH) {
    const double* shift = m_.softness_shift.data();
    if (classes_ == 0) {
      kernels_.vehicle(n_, H, response_(H), shift, m_.softness, dH);
      return;
    }
    response_.all(H, Z_.data());
    std::fill(dH, dH + n_, 0.0);
    for (std::size_t c = 0; c < classes_; ++c) {
      const ClassTerms& k = m_.mixture[c];
      kernels_.add_class(n_, H, Z_[c], shift, k.softness, k.r2, dH);
    }
  }

  // dH/dt and the Jacobian at H: diag (n values) and coupling (terms() x n).
  void linearised(const double* H, double* dH, double* diag, double* coupling) {
    const double* shift = m_.softness_shift.data();
    if (classes_ == 0) {
      kernels_.vehicle_linearised(n_, H, response_(H), shift, m_.softness, kernel_[0], dH, diag,
                                  coupling);
      return;
    }
    response_.all(H, Z_.data());
    std::fill(dH, dH + n_, 0.0);
    std::fill(diag, diag + n_, 0.0);
    for (std::size_t c = 0; c < classes_; ++c) {
      const ClassTerms& k = m_.mixture[c];
      kernels_.add_class_linearised(n_, H, Z_[c], shift, k.softness, k.r2, kernel_[c * n_], dH,
                                    diag, coupling + c * n_);
    }
  }

  // Each class's kernel applied to x: terms() buffers of n values, overwritten by the next
  // call (the contact force's coupling of the cells).
  const double* const* respond(const double* x) {
    if (classes_ == 0) {
      single_[0] = response_(x);
      return single_;
    }
    response_.all(x, Z_.data());
    return Z_.data();
  }

 private:
  struct FftwFree {
    void operator()(double* p) const { fftw_free(p); }
  };
  const Model& m_;
  SteadyResponse& response_;
  const ContactKernels kernels_ = contact_kernels();  // the CPU's build of the hot loop
  int n_;
  std::size_t classes_;
  std::vector<std::unique_ptr<double, FftwFree>> buffers_;
  std::vector<double*> Z_;
  const double* single_[1] = {nullptr};
  std::vector<double> kernel_;
};

// The rest of a stiff run, from time t with the heights H, next event e and proposed step h,
// by backward Euler: X = H + step f(X), f(H) = -mu(a) max(0, 1 + H - Z[H]) (for a mixture the
// sum over its classes), solved by Newton's method with the exact Jacobian (Rates: Z[H] the
// circulant steady response, so J = -diag(mu' F+ + mu [F > 0]) + diag(mu [F > 0]) C, per
// class with its own C) and a backtracking line search. A stiff
// law makes mu huge where the tyre presses: there H settles until the contact force F is
// nearly 0 and stays on the kink of max(0, F), which an explicit or Rosenbrock step must
// resolve at the rate mu for ever after; the implicit equation lands on it instead. Local
// error step / 2 |f(X) - f(H)| (first order), relative to max |H| as the explicit one.
void integrate_implicit(const Model& model, const SolverOptions& options, const RunControl& control,
                        Recorder& recorder, SteadyResponse& response, Rates& rates,
                        WorkBudget& budget, std::vector<double>& H, double t, double h,
                        std::size_t e, long long& steps) {
  const int n = model.cells;
  const int terms = rates.terms();
  std::vector<double> f(n), f0(n), diag(n), coupling(static_cast<std::size_t>(terms) * n), scale(n),
      X(n), trial(n), r(n);
  // The local rate of row j: the softness terms and the contact force's own cell,
  // -J_jj + (each class's coupling of the cell to itself), as large as the row's stiffness.
  auto local_rates = [&] {
    for (int j = 0; j < n; ++j) {
      double rate = -diag[j];
      for (int c = 0; c < terms; ++c) rate += coupling[c * n + j] * rates.kernel(c)[0];
      scale[j] = rate;
    }
  };
  // The residual of X = H + step f(X), each row divided by 1 + step |d f_j / d X_j| at H.
  auto residual = [&](const std::vector<double>& Xp, double step, std::vector<double>& out) {
    rates(Xp.data(), f.data());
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
  budget.restart(2.0 * n * terms, t);
  while (e < events.size()) {
    check_stop(control, "quasi-static", t, model);
    if (budget.attempt(t, h, H.data()) && budget.settled()) budget.collapsed(t, h, H.data());
    const bool clipped = t + h >= events[e] * (1 - 1e-14);
    const double step = clipped ? events[e] - t : h;
    const double tol = options.rtol * std::max(max_abs(H), 1e-300);
    rates.linearised(H.data(), f0.data(), diag.data(), coupling.data());
    local_rates();
    for (int j = 0; j < n; ++j) scale[j] = 1.0 / (1.0 + step * scale[j]);
    X = H;
    double res = residual(X, step, r);
    bool converged = false;
    // The Jacobian is factorised again only when an iteration fell short of a fourfold
    // reduction of the residual: the factorisation is the cost of a step.
    bool refresh = true;
    for (int it = 0; it < kNewtonIterations && std::isfinite(res); ++it) {
      if (refresh) {
        // W = I - step J, J_jj = diag_j and J_ji = sum_c coupling_cj kernel_c[(j - i) mod n].
        rates.linearised(X.data(), f.data(), diag.data(), coupling.data());
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            double sum = 0;
            for (int c = 0; c < terms; ++c) {
              sum += coupling[c * n + j] * rates.kernel(c)[(j - i + n) % n];
            }
            W(j, i) = i == j ? (1.0 - step * diag[j]) * scale[j] : -step * sum * scale[j];
          }
        }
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
      rates(X.data(), f.data());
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

// The head of an attempt of DP5 or ROS34PW2: the stop flag, the budget, and when the step has
// collapsed, the rest of the run by backward Euler (true: the run is finished) where the grid
// allows it, or the run's end (SolverError).
bool handed_to_implicit(const Model& model, const SolverOptions& options, const RunControl& control,
                        Recorder& recorder, SteadyResponse& response, Rates& rates,
                        WorkBudget& budget, std::vector<double>& H, double t, double h,
                        std::size_t e, long long& steps) {
  check_stop(control, "quasi-static", t, model);
  if (!budget.attempt(t, h, H.data())) return false;
  if (model.cells <= kMaxImplicitCells) {
    integrate_implicit(model, options, control, recorder, response, rates, budget, H, t, h, e,
                       steps);
    return true;
  }
  if (budget.settled()) budget.collapsed(t, h, H.data());
  return false;
}

// The diagonal of ROS34PW2's stage matrix (below), gamma: W is 1 / (h gamma) - J.
constexpr double kRosenbrockGamma = 4.3586652150845900e-01;
// Rows of the Rosenbrock matrix kept whole (the stiff cells, below): their dense LU costs
// m^3 / 3, a few microseconds at the paper's grid, where about 30 cells are stiff.
constexpr int kMaxDenseRows = 96;
// A cell is stiff when h gamma times its contact coupling exceeds this: below, the coupling
// is left to the W-method's approximate Jacobian (its order holds for any matrix; only the
// error constant grows with h |J - W|).
constexpr double kStiffCoupling = 0.05;

// The sum over classes of cell j's contact coupling (coupling: terms rows of n).
double coupling_strength(const double* coupling, int n, int terms, int j) {
  double s = 0;
  for (int c = 0; c < terms; ++c) s += coupling[c * n + j];
  return s;
}

// The cells whose contact coupling is stiff at the step h (h gamma times its strength above
// kStiffCoupling, gamma the Rosenbrock method's diagonal), into stiff; their count.
int stiff_cells(const double* coupling, int n, int terms, double h, int* stiff = nullptr) {
  int m = 0;
  for (int j = 0; j < n; ++j) {
    if (kRosenbrockGamma * h * coupling_strength(coupling, n, terms, j) > kStiffCoupling) {
      if (stiff != nullptr) stiff[m] = j;
      ++m;
    }
  }
  return m;
}

// The arrays of N values the integrators work in: DP5's stages, and the Jacobian at the
// handover; the Rosenbrock integrator takes them over, so the run needs no more memory.
struct WorkArrays {
  explicit WorkArrays(int n, int terms)
      : Hn(n),
        tmp(n),
        k1(n),
        k2(n),
        k3(n),
        k4(n),
        k5(n),
        k6(n),
        k7(n),
        diag(n),
        coupling(static_cast<std::size_t>(terms) * n),
        f1(n),
        dense(n) {}
  std::vector<double> Hn, tmp, k1, k2, k3, k4, k5, k6, k7, diag, coupling;
  std::vector<double> f1, dense;  // Rosenbrock: dH/dt at a step's end; H between its ends
};

// An accepted step from t of length `step`: H and dH/dt at its two ends.
struct StepEnds {
  double t, step;
  const std::vector<double>*H0, *f0, *H1, *f1;
};

// The events a step passes (not the run's end, which cuts it), recorded from the cubic
// Hermite interpolant of its ends, of the Rosenbrock method's order (3): cutting its steps
// at the outputs, as the explicit integrator does, held the paper's 1 h case (128 cells) to
// a fifth of the step its error allows: 96 attempts instead of 64, 1.89 ms instead of 1.53.
WASHBOARD_AVX2_CLONE void record_passed_events(const Model& model, Recorder& recorder,
                                               SteadyResponse& response, const StepEnds& s,
                                               long long steps, std::vector<double>& dense,
                                               std::size_t& e) {
  const std::vector<double>& events = recorder.event_times();
  const std::vector<double>&H0 = *s.H0, &f0 = *s.f0, &H1 = *s.H1, &f1 = *s.f1;
  while (e + 1 < events.size() && events[e] < s.t + s.step) {
    const double x = (events[e] - s.t) / s.step, x2 = x * x, x3 = x2 * x;
    const double a0 = 2 * x3 - 3 * x2 + 1, b0 = s.step * (x3 - 2 * x2 + x);
    const double a1 = 3 * x2 - 2 * x3, b1 = s.step * (x3 - x2);
    for (int j = 0; j < model.cells; ++j)
      dense[j] = a0 * H0[j] + b0 * f0[j] + a1 * H1[j] + b1 * f1[j];
    if (!(max_abs(dense) <= kAbsurd)) {
      throw_unstable("quasi-static", events[e], steps, model, "non-finite or absurd heights");
    }
    recorder.record(e, dense.data(), response(dense.data()));
    ++e;
  }
}

// The rest of a run whose explicit steps have become bound by stability, from time t with
// the heights H, next event e and proposed step h, by the Rosenbrock-W method ROS34PW2 (Rang
// & Angermann 2005; in the transformed variables U_i = sum_j gamma_ij k_j of Hairer & Wanner
// IV.7): (1 / (h gamma) - W) U_i = f(H + sum_j a_ij U_j) + sum_j c_ij U_j / h, H_new = H +
// sum_i m_i U_i. Stiffly accurate and L-stable, of order 3 for ANY W, with an embedded
// solution of order 2. After its start-up transient the run settles to where, in the cells
// the tyre presses, F is nearly 0 and H follows it at the rate mu: an explicit step is held
// to 3.3 / (largest rate) however slowly the road changes, while this one is bounded by its
// error only. W is the Jacobian at the step's start (Rates), whole in the rows of the stiff
// cells (h gamma coupling above kStiffCoupling; at most kMaxDenseRows, the most strongly
// coupled) and diagonal in the others, where the coupling is weak: the stiff rows' dense LU
// and the weak rows' division are an exact solve of W. Cheaper matrices cost more steps: in
// the cells near F = 0 the coupling is as large as the diagonal, and on the paper's 1 h case
// ROS34PW2 run throughout took 1896 steps with the diagonal alone and 1664 with a circulant W
// (the coefficients frozen at their means; mu varies 1000x along the road) against 473 with
// the whole Jacobian. An attempt costs four evaluations of dH/dt plus the LU.
WASHBOARD_AVX2_CLONE void integrate_rosenbrock(const Model& model, const SolverOptions& options,
                                               const RunControl& control, Recorder& recorder,
                                               SteadyResponse& response, Rates& rates,
                                               WorkBudget& budget, WorkArrays& work,
                                               std::vector<double>& H, double t, double h,
                                               std::size_t e, long long& steps) {
  constexpr double gamma = kRosenbrockGamma;
  constexpr double a21 = 2.0;
  constexpr double a31 = 1.4192173174557647, a32 = -0.2592322116729697;
  constexpr double a41 = 4.18476048231916, a42 = -0.28519201735549593, a43 = 2.294280360279042;
  constexpr double c21 = -4.588560720558084;
  constexpr double c31 = -4.18476048231916, c32 = 0.28519201735549593;
  constexpr double c41 = -6.368179200128358, c42 = -6.795620944466837, c43 = 2.870098604331056;
  // H_new - (the embedded solution) = sum_i e_i U_i; m_i = a_4i and m_4 = 1 (stiffly accurate).
  constexpr double e1 = 0.27774994764796723, e2 = -1.4032398951759988, e3 = 1.7726301276675507,
                   e4 = 0.5;

  const int n = model.cells;
  const int terms = rates.terms();
  // DP5's arrays: the stages U_i where its stages were, f(H) in its first.
  std::vector<double>& Hn = work.Hn;
  std::vector<double>& Y = work.tmp;
  std::vector<double>& f0 = work.k1;
  std::vector<double>& r = work.k2;
  std::vector<double>& U1 = work.k3;
  std::vector<double>& U2 = work.k4;
  std::vector<double>& U3 = work.k5;
  std::vector<double>& U4 = work.k6;
  std::vector<double>& weak = work.k7;  // 1 / W_jj in the weak rows
  std::vector<double>& diag = work.diag;
  std::vector<double>& coupling = work.coupling;
  std::vector<double>& f1 = work.f1;
  std::vector<double>& dense = work.dense;
  std::vector<int> stiff(n), pivots(kMaxDenseRows);
  std::vector<double> block(static_cast<std::size_t>(kMaxDenseRows) * kMaxDenseRows),
      rhs_block(kMaxDenseRows);
  int m = 0;
  const std::vector<double>& events = recorder.event_times();
  const double rtol = options.rtol;

  // x = W^-1 r: the weak rows by division, then the stiff block with the weak cells' part
  // of its coupling moved to the right-hand side.
  auto solve = [&](const double* rp, double* x) {
    for (int j = 0; j < n; ++j) x[j] = rp[j] * weak[j];
    if (m == 0) return;
    for (int p = 0; p < m; ++p) x[stiff[p]] = 0.0;
    const double* const* coupled = rates.respond(x);
    for (int p = 0; p < m; ++p) {
      const int j = stiff[p];
      double sum = rp[j];
      for (int c = 0; c < terms; ++c) sum += coupling[c * n + j] * coupled[c][j];
      rhs_block[p] = sum;
    }
    lu_solve(block.data(), m, pivots.data(), rhs_block.data());
    for (int p = 0; p < m; ++p) x[stiff[p]] = rhs_block[p];
  };

  rates.linearised(H.data(), f0.data(), diag.data(), coupling.data());
  budget.restart(4.0 * n * terms, t);
  double H_max = max_abs(H);  // max |H|, carried from step to step
  while (e < events.size()) {
    if (handed_to_implicit(model, options, control, recorder, response, rates, budget, H, t, h, e,
                           steps)) {
      return;
    }
    // Only the run's end cuts a step: the outputs it passes are interpolated.
    const bool clipped = t + h >= events.back() * (1 - 1e-14);
    const double step = clipped ? events.back() - t : h;
    const double inv = 1.0 / (gamma * step), per = 1.0 / step;
    // W for this step; a positive diagonal (a softness law falling with height) is left out
    // of the weak rows, so that their 1 / (h gamma) - W never vanishes.
    for (int j = 0; j < n; ++j) weak[j] = 1.0 / (inv - std::min(diag[j], 0.0));
    m = stiff_cells(coupling.data(), n, terms, step, stiff.data());
    if (m > kMaxDenseRows) {
      std::nth_element(stiff.begin(), stiff.begin() + kMaxDenseRows, stiff.begin() + m,
                       [&](int i, int j) {
                         return coupling_strength(coupling.data(), n, terms, i) >
                                coupling_strength(coupling.data(), n, terms, j);
                       });
      m = kMaxDenseRows;
      std::sort(stiff.begin(), stiff.begin() + m);
    }
    for (int p = 0; p < m; ++p) {
      const int j = stiff[p];
      double* row = block.data() + static_cast<std::size_t>(p) * m;
      std::fill(row, row + m, 0.0);
      for (int c = 0; c < terms; ++c) {
        const double strength = coupling[c * n + j];
        const double* kernel = rates.kernel(c);
        for (int q = 0; q < m; ++q) {
          const int i = stiff[q];
          row[q] -= strength * kernel[j >= i ? j - i : j - i + n];
        }
      }
      row[p] = inv - diag[j];
    }
    lu_factor(block.data(), m, pivots.data());
    budget.charge(std::pow(static_cast<double>(m), 3) / 100.0);
    solve(f0.data(), U1.data());
    for (int j = 0; j < n; ++j) Y[j] = H[j] + a21 * U1[j];
    rates(Y.data(), r.data());
    for (int j = 0; j < n; ++j) r[j] += per * c21 * U1[j];
    solve(r.data(), U2.data());
    for (int j = 0; j < n; ++j) Y[j] = H[j] + a31 * U1[j] + a32 * U2[j];
    rates(Y.data(), r.data());
    for (int j = 0; j < n; ++j) r[j] += per * (c31 * U1[j] + c32 * U2[j]);
    solve(r.data(), U3.data());
    for (int j = 0; j < n; ++j) Y[j] = H[j] + a41 * U1[j] + a42 * U2[j] + a43 * U3[j];
    rates(Y.data(), r.data());
    for (int j = 0; j < n; ++j) r[j] += per * (c41 * U1[j] + c42 * U2[j] + c43 * U3[j]);
    solve(r.data(), U4.data());
    double err = 0, Hn_max = 0;
    for (int j = 0; j < n; ++j) {
      Hn[j] = Y[j] + U4[j];
      Hn_max = std::max(Hn_max, std::fabs(Hn[j]));
      const double a = std::fabs(e1 * U1[j] + e2 * U2[j] + e3 * U3[j] + e4 * U4[j]);
      err = a > err || a != a ? a : err;  // a NaN must reject the step, not vanish in max
    }
    err /= rtol * std::max({H_max, Hn_max, 1e-300});
    if (err <= 1.0) {
      const double grow = err > 0 ? 0.9 / std::cbrt(err) : 5.0;
      rates.linearised(Hn.data(), f1.data(), diag.data(), coupling.data());
      record_passed_events(model, recorder, response, {t, step, &H, &f0, &Hn, &f1}, steps, dense,
                           e);
      accept_step(model, recorder, response,
                  {step, grow, clipped, "step size underflow (Rosenbrock)"}, H, Hn, t, h, e, steps);
      f0.swap(f1);
      H_max = Hn_max;
    } else {
      h = step * (std::isfinite(err) ? std::max(0.2, 0.9 / std::cbrt(err)) : 0.2);
      if (h < 1e-12 * std::max(1.0, t)) {
        throw_unstable(
            "quasi-static", t, steps, model,
            std::isfinite(err) ? "step size underflow (Rosenbrock)" : "non-finite heights");
      }
    }
  }
}

}  // namespace

WASHBOARD_AVX2_CLONE void run_quasi_static(const Model& model, const SolverOptions& options,
                                           const RunControl& control, Recorder& recorder,
                                           RunStats& stats, bool implicit_from_start) {
  const int n = model.cells;
  SteadyResponse response(model);
  Rates rates(model, response);

  // Dormand-Prince 5(4); the last stage is the next step's first (FSAL).
  using namespace core::dormand_prince;
  // The step size controller's exponents (Hairer & Wanner, II.4; DOPRI5's defaults).
  constexpr double kPiBeta = 0.04, kPiExponent = 0.2 - 0.75 * kPiBeta;

  WorkArrays work(n, rates.terms());
  std::vector<double> H(model.H0);
  std::vector<double>& Hn = work.Hn;
  std::vector<double>& tmp = work.tmp;
  std::vector<double>& k1 = work.k1;
  std::vector<double>& k2 = work.k2;
  std::vector<double>& k3 = work.k3;
  std::vector<double>& k4 = work.k4;
  std::vector<double>& k5 = work.k5;
  std::vector<double>& k6 = work.k6;
  std::vector<double>& k7 = work.k7;
  recorder.record_initial(H.data(), response(H.data()));
  rates(H.data(), k1.data());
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
  // Stiffness as DOPRI5 detects it (Hairer & Wanner, II.10): h |k7 - k6| / |y7 - y6| estimates
  // h times the largest rate; past DP5's stability boundary (3.3 on the real axis) for 15
  // accepted steps, not interrupted by 6 below it, the step is bound by stability. The
  // Rosenbrock integrator takes over at the next event: the same run on a road of n
  // wavelengths, whose FFTs round differently, hands over at the same time (the transient's
  // step sequence, crossing the kink of max(0, F), amplifies rounding differences).
  // It does so only where the cells it must couple exactly, at the longest step the events
  // allow, fit its dense block; on a longer road (more contact patches) DP5 goes on.
  int stiff_steps = 0, nonstiff_steps = 0;
  double H_max = max_abs(H);  // max |H|, carried from step to step
  double err_old = 1e-4;      // the last accepted error (DOPRI5's floor)
  bool rejected_last = false;
  double longest_gap = events[0];
  for (std::size_t k = 1; k < events.size(); ++k) {
    longest_gap = std::max(longest_gap, events[k] - events[k - 1]);
  }
  if (implicit_from_start) {
    integrate_implicit(model, options, control, recorder, response, rates, budget, H, t, h, e,
                       steps);
    e = events.size();
  }
  while (e < events.size()) {
    if (handed_to_implicit(model, options, control, recorder, response, rates, budget, H, t, h, e,
                           steps)) {
      break;
    }
    const bool clipped = t + h >= events[e] * (1 - 1e-14);
    const double step = clipped ? events[e] - t : h;
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * a21 * k1[j];
    rates(tmp.data(), k2.data());
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * (a31 * k1[j] + a32 * k2[j]);
    rates(tmp.data(), k3.data());
    for (int j = 0; j < n; ++j) tmp[j] = H[j] + step * (a41 * k1[j] + a42 * k2[j] + a43 * k3[j]);
    rates(tmp.data(), k4.data());
    for (int j = 0; j < n; ++j) {
      tmp[j] = H[j] + step * (a51 * k1[j] + a52 * k2[j] + a53 * k3[j] + a54 * k4[j]);
    }
    rates(tmp.data(), k5.data());
    for (int j = 0; j < n; ++j) {
      tmp[j] = H[j] + step * (a61 * k1[j] + a62 * k2[j] + a63 * k3[j] + a64 * k4[j] + a65 * k5[j]);
    }
    rates(tmp.data(), k6.data());
    for (int j = 0; j < n; ++j) {
      Hn[j] = H[j] + step * (b1 * k1[j] + b3 * k3[j] + b4 * k4[j] + b5 * k5[j] + b6 * k6[j]);
    }
    rates(Hn.data(), k7.data());
    double err = 0, Hn_max = 0;
    for (int j = 0; j < n; ++j) {
      const double d =
          step * (e1 * k1[j] + e3 * k3[j] + e4 * k4[j] + e5 * k5[j] + e6 * k6[j] + e7 * k7[j]);
      const double a = std::fabs(d);
      err = a > err || a != a ? a : err;  // a NaN must reject the step, not vanish in max
      Hn_max = std::max(Hn_max, std::fabs(Hn[j]));
    }
    err /= rtol * std::max({H_max, Hn_max, 1e-300});
    if (err <= 1.0) {
      // Gustafsson's PI controller, as DOPRI5 has it: the last accepted error damps the
      // next step's growth, and no step grows right after a rejection. On the transient's
      // kinks the plain controller (err^-0.2) grew into rejection again and again: 66 of
      // 184 attempts rejected on the paper's 1 h case, 34 of 159 with this one.
      double grow = err > 0 ? 0.9 * std::pow(err, -kPiExponent) * std::pow(err_old, kPiBeta) : 5.0;
      if (rejected_last) grow = std::min(grow, 1.0);
      err_old = std::max(err, 1e-4);
      rejected_last = false;
      double rate = 0, distance = 0;
      for (int j = 0; j < n; ++j) {
        rate = std::max(rate, std::fabs(k7[j] - k6[j]));
        distance = std::max(distance, std::fabs(Hn[j] - tmp[j]));
      }
      accept_step(model, recorder, response, {step, grow, clipped, "step size underflow"}, H, Hn, t,
                  h, e, steps);
      k1.swap(k7);  // first same as last
      H_max = Hn_max;
      if (!clipped) {
        if (step * rate > 3.25 * distance) {
          ++stiff_steps;
          nonstiff_steps = 0;
        } else if (++nonstiff_steps >= 6) {
          stiff_steps = 0;
        }
      }
      if (stiff_steps >= 15 && e < events.size()) {
        stiff_steps = 0;
        rates.linearised(H.data(), k6.data(), work.diag.data(), work.coupling.data());
        if (stiff_cells(work.coupling.data(), n, rates.terms(), longest_gap) <= kMaxDenseRows) {
          integrate_rosenbrock(model, options, control, recorder, response, rates, budget, work, H,
                               t, h, e, steps);
          break;
        }
      }
    } else {
      rejected_last = true;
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

namespace washboard::sim {

QuasiStaticStart quasi_static_start(const std::vector<VehicleClass>& traffic, const Road& road,
                                    const SolverOptions& options, const Case& c) {
  using namespace detail;
  const Model model = make_model(traffic, road, options, c);
  SteadyResponse response(model);
  Rates rates(model, response);
  const int n = model.cells;
  const int terms = rates.terms();
  std::vector<double> dH(n), diag(n), coupling(static_cast<std::size_t>(terms) * n);
  rates.linearised(model.H0.data(), dH.data(), diag.data(), coupling.data());
  QuasiStaticStart s;
  s.cells = n;
  s.time_unit_s = model.time_unit_s;
  s.height_unit_m = model.height_unit_m;
  s.implicit_available = n <= kMaxImplicitCells;
  // The cells the Rosenbrock integrator would couple exactly at the longest step the events
  // allow (as run_quasi_static decides the handover): few enough, and a stiff run is
  // handed over to it.
  Recorder recorder(model, options, c);
  const std::vector<double>& events = recorder.event_times();
  double longest_gap = events[0];
  for (std::size_t k = 1; k < events.size(); ++k) {
    longest_gap = std::max(longest_gap, events[k] - events[k - 1]);
  }
  s.rosenbrock_available = stiff_cells(coupling.data(), n, terms, longest_gap) <= kMaxDenseRows;
  const double cell_m = model.road_length_m / n;
  for (int j = 0; j < n; ++j) {
    // The row's own rate, as the implicit integrator scales it (integrate_implicit): the
    // softness terms and the contact force's coupling of the cell to itself.
    double rate = -diag[j];
    for (int k = 0; k < terms; ++k) rate += coupling[k * n + j] * rates.kernel(k)[0];
    s.stiffness_per_s = std::max(s.stiffness_per_s, std::fabs(rate) / model.time_unit_s);
    s.settlement_rate_m_s =
        std::max(s.settlement_rate_m_s, std::fabs(dH[j]) * model.height_unit_m / model.time_unit_s);
    s.max_height_m = std::max(s.max_height_m, std::fabs(model.H0[j]) * model.height_unit_m);
    const double rise = model.H0[(j + 1) % n] - model.H0[j];
    s.max_slope = std::max(s.max_slope, std::fabs(rise) * model.height_unit_m / cell_m);
  }
  // In units of the largest height: a relief of 1e-300 m must not underflow to a flat road.
  const double top = s.max_height_m / model.height_unit_m;
  double sum = 0, squares = 0;
  for (double h : model.H0) sum += top > 0 ? h / top : 0;
  for (double h : model.H0) {
    const double d = top > 0 ? h / top - sum / n : 0;
    squares += d * d;
  }
  s.rms_m = std::sqrt(squares / n) * s.max_height_m;
  return s;
}

}  // namespace washboard::sim
