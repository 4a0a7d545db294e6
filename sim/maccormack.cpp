// MacCormack for the full system (docs/model.md §2.2 and §2.4 c):
//   H_t = -mu F,  Z_t = -Z_x + Y,  Y_t = -Y_x - 2 Gamma Y + 2 Gamma H_t + 2 Gamma H_x - (Z - H)
// predictor with forward differences, corrector with backward differences, then the average.
// Second order, stable for Courant number <= 1 (advection speed 1 in these units). The step
// loop itself is in maccormack_kernel.inc.
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "sim/detail/contact_kernel.h"
#include "sim/detail/explicit_march.h"
#include "sim/detail/maccormack_kernel.h"
#include "sim/detail/model.h"

namespace washboard::sim::detail {

namespace {

// Mixed traffic (docs/model.md §2.9), the one-vehicle scheme for every class c:
//   Z_t = -u Z_x + Y,  Y_t = -u Y_x - 2 Gamma (Y - H_t - u H_x) - r2 (Z - H),
//   H_t = -sum_c mu_c(a) max(0, 1 + r2_c (H - Z_c)),
// predictor forward, corrector backward differences, then the average. Arrays with ghost
// cells as the one-vehicle kernel's (sim/detail/maccormack_kernel.h); per class Z, Y, Zs, Ys.
class MixtureState {
 public:
  explicit MixtureState(const Model& m)
      : m_(m),
        n_(m.cells),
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
  double* H() { return &H_[1]; }
  double* Z() { return &Z(0)[1]; }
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

  static const char* blown_up(bool finite) {
    return finite ? "values beyond 1e6 vertical units" : "non-finite values";
  }

  void steps(double dt, long long count) {
    const Model& m = m_;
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
  // f = H_t of the heights `h` against every class's Z (starred: the predictor's Zs), by the
  // contact loop the quasi-static solver uses (its AVX2 build where the CPU has it).
  void settling(const Model& m, const double* h, bool starred) {
    double* f = f_.data();
    // The interior by the vector's own ends (f + n_ + 1 with the int n_ made g++ 14 warn,
    // -Wstringop-overflow, of a fill of negative length).
    std::fill(f_.begin() + 1, f_.end() - 1, 0.0);
    for (std::size_t c = 0; c < classes_; ++c) {
      const ClassTerms& k = m.mixture[c];
      const double* z = starred ? Zs(c) : Z(c);
      contact_.add_class(n_, h + 1, z + 1, shift_.data() + 1, k.softness, k.r2, f + 1);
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

  const Model& m_;
  const ContactKernels contact_ = contact_kernels();
  int n_;
  std::size_t classes_;
  std::vector<double> H_, Hs_, f_, shift_, vertical_;
};

void run_maccormack_mixture(const Model& model, const SolverOptions& /*options*/,
                            const RunControl& control, Recorder& recorder, RunStats& stats) {
  MixtureState state(model);
  recorder.record_initial(state.H(), state.Z());
  const double dt_max = model.dt_max;  // the fastest class's Courant step (sim/run_plan.h)
  explicit_steps_within_budget("maccormack", recorder.event_times(), model, control);
  const long long per_step = static_cast<long long>(model.cells) * model.mixture.size();
  stats.steps = march_explicit("maccormack", model, control, recorder, dt_max,
                               check_interval(per_step), state);
  stats.cell_updates = stats.steps * per_step;
}

// The unilateral run's check of the model's energy bound (docs/model.md §2.11, "The guard"):
// in flight a vehicle's energy E = Y^2/2 + Z is constant along its characteristic, and it
// took off from the road at F = 0, where E is the contact energy E = Y^2/2 + Z + F^2/2 of
// that moment; so no airborne vehicle can hold more energy than the most any vehicle has
// held on the road. Checked every kEvery steps: between two checks a vehicle in contact can
// gain at most dtau (F |DH| + Gamma DH^2/2) (dE/dtau = F DH + 2 Gamma s (DH - s), s = DH - Y),
// taken twice over with the largest F and road slope of the check, and a switch errs by
// dt 2 Gamma |Y - DH| |Y| / 2 (the first-order error of §2.11's numerics), taken twice.
// A vehicle above that bound has energy the road did not give it: the run stops (exit 1).
class UnilateralGuard {
 public:
  static constexpr long long kEvery = 8;

  UnilateralGuard(const Model& m, const double* H, const double* Z, const double* Y, int n)
      : m_(m) {
    see(H, Z, Y, n, 0.0, 0.0);
  }

  // H, Z, Y: the n cells after `steps` steps, t the dimensionless time, dtau the time since
  // the last check.
  void check(const double* H, const double* Z, const double* Y, int n, double t, long long steps,
             double dt, double dtau) {
    int worst = -1;
    double excess = 0;
    for (int j = 0; j < n; ++j) {
      const double F = 1.0 + H[j] - Z[j];
      const double e = 0.5 * Y[j] * Y[j] + Z[j];
      if (!(F > 0.0) && e - allowed_ > excess) {
        excess = e - allowed_;
        worst = j;
      }
    }
    if (worst >= 0) fail(H, Z, Y, worst, t, steps);
    see(H, Z, Y, n, dt, dtau);
  }

 private:
  void see(const double* H, const double* Z, const double* Y, int n, double dt, double dtau) {
    double contact = -HUGE_VAL, f_max = 0, slope = 0, y_max = 0;
    for (int j = 0; j < n; ++j) {
      const double F = 1.0 + H[j] - Z[j];
      const double fp = F > 0.0 ? F : 0.0;
      if (F > 0.0) contact = std::max(contact, 0.5 * Y[j] * Y[j] + Z[j] + 0.5 * fp * fp);
      f_max = std::max(f_max, fp);
      slope = std::max(slope, std::fabs(H[j == n - 1 ? 0 : j + 1] - H[j]) / m_.dx);
      y_max = std::max(y_max, std::fabs(Y[j]));
    }
    const double gap = 2.0 * dtau * (f_max * slope + 0.5 * m_.gamma * slope * slope);
    const double switch_error = 2.0 * dt * m_.gamma * (y_max + slope) * y_max;
    allowed_ = std::max(allowed_, contact + gap + switch_error);
  }

  [[noreturn]] void fail(const double* H, const double* Z, const double* Y, int j, double t,
                         long long steps) const {
    const double unit_m = m_.height_unit_m;
    std::ostringstream msg;
    msg.precision(4);
    msg << "unilateral contact: at t = " << t * m_.time_unit_s << " s (step " << steps
        << "), x = " << j * m_.dx * m_.length_unit_m << " m, the vehicle rose to "
        << (Z[j] - H[j]) * unit_m << " m above the road where the exact model allows at most "
        << (allowed_ - 0.5 * Y[j] * Y[j] - H[j]) * unit_m
        << " m (its energy exceeds the most any vehicle held on the road: the field scheme "
           "cannot follow vehicles that hop at neighbouring phases; docs/model.md §2.11)";
    throw SolverError(msg.str());
  }

  const Model& m_;
  double allowed_ = -HUGE_VAL;  // the most energy an airborne vehicle may hold
};

// The one-vehicle state and its kernel (maccormack_kernel.inc, AVX2 where the CPU has it).
class VehicleState {
 public:
  explicit VehicleState(const Model& m)
      : m_(m),
        n_(m.cells),
        H_(n_ + 2),
        Z_(n_ + 2),
        Y_(n_ + 2),
        Hs_(n_ + 2),
        Zs_(n_ + 2),
        Ys_(n_ + 2),
        shift_(n_ + 2),
        arrays_{n_,         H_.data(),  Z_.data(),  Y_.data(),
                Hs_.data(), Zs_.data(), Ys_.data(), shift_.data()},
        kernel_(m.unilateral ? maccormack_unilateral_kernel() : maccormack_kernel()) {
    for (int j = 0; j < n_; ++j) {
      H_[j + 1] = Z_[j + 1] = m.H0[j];
      shift_[j + 1] = m.softness_shift[j];
    }
    if (m.unilateral) guard_.emplace(m, &H_[1], &Z_[1], &Y_[1], n_);
  }
  const double* H() const { return &H_[1]; }
  const double* Z() const { return &Z_[1]; }
  static const char* blown_up(bool finite) { return MixtureState::blown_up(finite); }

  double worst() const {
    return std::max(
        {max_abs_or_inf(&H_[1], n_), max_abs_or_inf(&Z_[1], n_), max_abs_or_inf(&Y_[1], n_)});
  }

  void steps(double dt, long long count) {
    if (dt != dt_) {  // equal steps between two events: the constants change per event only
      dt_ = dt;
      k_ = {dt, dt / m_.dx, 2.0 * m_.gamma, 2.0 * m_.gamma * dt / m_.dx, m_.softness};
    }
    if (!guard_) {
      kernel_(arrays_, k_, count);
      return;
    }
    // Unilateral: the same steps in chunks of the guard's, each followed by its check (the
    // kernel's steps do not depend on the chunks, so the bits do not either).
    for (long long done = 0; done < count;) {
      const long long chunk = std::min(UnilateralGuard::kEvery, count - done);
      kernel_(arrays_, k_, chunk);
      done += chunk;
      steps_ += chunk;
      t_ += chunk * dt;
      guard_->check(&H_[1], &Z_[1], &Y_[1], n_, t_, steps_, dt, chunk * dt);
    }
  }

 private:
  const Model& m_;
  int n_;
  std::vector<double> H_, Z_, Y_, Hs_, Zs_, Ys_, shift_;
  MacCormackArrays arrays_;
  MacCormackKernel kernel_;
  double dt_ = -1;
  MacCormackConstants k_{};
  std::optional<UnilateralGuard> guard_;
  double t_ = 0;  // the unilateral guard's clock and step count, for its message
  long long steps_ = 0;
};

}  // namespace

void run_maccormack(const Model& model, const SolverOptions& options, const RunControl& control,
                    Recorder& recorder, RunStats& stats) {
  if (!model.mixture.empty()) {
    run_maccormack_mixture(model, options, control, recorder, stats);
    return;
  }
  VehicleState state(model);
  recorder.record_initial(state.H(), state.Z());
  const double dt_max = model.dt_max;
  explicit_steps_within_budget("maccormack", recorder.event_times(), model, control);
  stats.steps = march_explicit("maccormack", model, control, recorder, dt_max,
                               check_interval(model.cells), state);
  stats.cell_updates = stats.steps * model.cells;
}

}  // namespace washboard::sim::detail
