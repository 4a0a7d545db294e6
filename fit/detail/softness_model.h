#pragma once
// The smooth two-asymptote softness law and an adaptive Dormand–Prince integrator for the
// settlement ODE, written once for double (the synthetic truth) and for ceres::Jet (the
// global fit), so that the fit differentiates exactly the model that generated the data.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "core/dormand_prince.h"

namespace washboard::fit::detail {

inline double scalar_value(double x) {
  return x;
}
template <typename T, int N>
double scalar_value(const ceres::Jet<T, N>& x) {
  return x.a;
}

// log10 c of the smooth minimum -s log10(10^(-la/s) + 10^(-lb/s)), written as
// min - s log10(1 + 10^(-|la-lb|/s)) so that neither power overflows.
template <typename T>
T smooth_min_log10c(const T& la, const T& lb, double s) {
  using std::abs;
  using std::exp;
  using std::log1p;
  const T lo = la < lb ? la : lb;
  const T gap = abs(la - lb);
  return lo - (s / M_LN10) * log1p(exp(-gap * (M_LN10 / s)));
}

// d(dH)/dt in mm/s for c in m/(Pa s), dH in mm.
template <typename T>
T settlement_rate_mm_s(const T& dH_mm, const T& alpha, const T& gamma_a, const T& beta,
                       const T& gamma_b, double pressure_Pa, double s) {
  using std::exp;
  const T lc = smooth_min_log10c(T(alpha * dH_mm + gamma_a), T(beta * dH_mm + gamma_b), s);
  return -1000.0 * pressure_Pa * exp(lc * M_LN10);
}

struct OdeStats {
  long steps = 0;
  long rejected = 0;
};

// Dormand–Prince 5(4) with the standard PI-free controller, landing exactly on every output
// time. The step is chosen from the scalar part only, so for a Jet the derivatives are those
// of the discrete solution, which differs from the exact one by less than the tolerance.
// The step budget is max_steps plus one step per output time: landing on each output costs
// a step, so a fixed cap would refuse dense data (a 1 Hz logger: 21 600 readings in 6 h)
// however smooth the solution is.
template <typename T, typename F>
std::vector<T> integrate_dp45(F&& f, const std::vector<double>& times, T y0, double rtol,
                              double atol, OdeStats* stats = nullptr, long max_steps = 200000) {
  using namespace core::dormand_prince;  // the tableau: c, a, b, e

  std::vector<T> out;
  out.reserve(times.size());
  double t = 0;
  T y = y0;
  T k1 = f(t, y);
  double h = 0;
  {
    // Initial step from the rate scale: a small fraction of the time to change by atol+rtol|y|.
    const double r = std::abs(scalar_value(k1));
    const double tol = atol + rtol * std::abs(scalar_value(y));
    h = r > 0 ? 0.01 * std::pow(tol / r, 0.2) * std::pow(1.0 / std::max(r, 1e-300), 0.8) : 1e-3;
    h = std::min({h, times.empty() ? 1.0 : times.front(), 1e-2});
    if (!(h > 0)) h = 1e-6;
  }
  long steps = 0, rejected = 0;
  const long budget = max_steps + static_cast<long>(times.size());
  for (double t_out : times) {
    while (t < t_out) {
      if (++steps > budget)
        throw std::runtime_error("ODE integrator exceeded " + std::to_string(budget) +
                                 " steps at t = " + std::to_string(t) + " s");
      bool last = false;
      double hs = h;
      if (t + hs >= t_out) {
        hs = t_out - t;
        last = true;
      }
      const T k2 = f(t + c2 * hs, T(y + hs * (a21 * k1)));
      const T k3 = f(t + c3 * hs, T(y + hs * (a31 * k1 + a32 * k2)));
      const T k4 = f(t + c4 * hs, T(y + hs * (a41 * k1 + a42 * k2 + a43 * k3)));
      const T k5 = f(t + c5 * hs, T(y + hs * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
      const T k6 = f(t + hs, T(y + hs * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
      const T y_new = y + hs * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
      const T k7 = f(t + hs, y_new);
      const double err =
          std::abs(scalar_value(hs * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7)));
      const double sc =
          atol + rtol * std::max(std::abs(scalar_value(y)), std::abs(scalar_value(y_new)));
      const double ratio = err / sc;
      if (!std::isfinite(ratio)) {
        ++rejected;
        h = 0.1 * hs;
        if (h < 1e-12) throw std::runtime_error("ODE integrator: non-finite rate");
        continue;
      }
      const double factor = ratio == 0 ? 5.0 : std::clamp(0.9 * std::pow(ratio, -0.2), 0.2, 5.0);
      if (ratio <= 1) {
        t = last ? t_out : t + hs;
        y = y_new;
        k1 = k7;  // first-same-as-last
        // Keep the controller's step when the step was only cut to land on an output time.
        h = last ? std::max(h, hs * factor) : hs * factor;
      } else {
        ++rejected;
        h = hs * std::max(factor, 0.1);
      }
    }
    out.push_back(y);
  }
  if (stats) {
    stats->steps += steps;
    stats->rejected += rejected;
  }
  return out;
}

}  // namespace washboard::fit::detail
