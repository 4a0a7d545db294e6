// Method "global-ode": one least-squares fit of every reading of every included load. The
// model integrates d(dH)/dt = -c(dH, P) P from dH = 0 with log10 c the smooth minimum of the
// two lines, whose four parameters are quadratics in p = P / 1e4 Pa: twelve parameters in all.
// Better posed than the paper's recipe because it fits the readings themselves (whose errors
// are independent) instead of differences of adjacent readings (which share errors and
// amplify them where the settlement is slow), it uses every reading, including those the
// paper's 10 + 6 points leave out, and the continuity of the two lines at dHc is built in.

#include <cmath>
#include <memory>

#include "fit/detail/fit_internal.h"
#include "fit/detail/softness_model.h"

namespace washboard::fit::detail {

namespace {

struct LoadOdeResidual {
  double pressure_Pa, p, s, rtol;
  std::vector<double> times, readings;

  template <typename T>
  bool operator()(const T* th, T* res) const {
    T q[4];
    for (int k = 0; k < 4; ++k) q[k] = th[3 * k] + th[3 * k + 1] * p + th[3 * k + 2] * (p * p);
    const double P = pressure_Pa, sw = s;
    auto rate = [&](double, const T& y) {
      return settlement_rate_mm_s<T>(y, q[kAlpha], q[kGammaA], q[kBeta], q[kGammaB], P, sw);
    };
    try {
      // The budget is steps between readings; integrate_dp45 adds one per reading.
      const std::vector<T> y = integrate_dp45<T>(rate, times, T(0.0), rtol, 1e-12, nullptr, 20000);
      for (std::size_t i = 0; i < y.size(); ++i) res[i] = y[i] - readings[i];
    } catch (const std::exception&) {
      return false;  // Ceres rejects the step and shrinks the trust region
    }
    return true;
  }
};

}  // namespace

MethodResult fit_global_ode(const Dataset& data, const FitOptions& options,
                            const MethodResult& paper, const MethodResult& start) {
  MethodResult m;
  m.name = kMethodGlobalOde;
  m.description =
      "One fit of all readings of the included loads: d(dH)/dt = -c(dH,P) P integrated "
      "(adaptive Dormand-Prince), log10 c the smooth minimum (s = " +
      std::to_string(options.global_smooth_min_width_log10c) +
      ") of the two lines, the four parameters quadratics in P (12 parameters); unit weights, "
      "covariance scaled by the residual variance.";
  m.vehicle.pressure_Pa = options.vehicle_pressure_Pa;
  const double scale = 1e4;

  LawSet laws;
  laws.pressure_scale_Pa = scale;
  bool start_ok = start.plaws.size() == 4;
  for (int q = 0; q < 4 && start_ok; ++q)
    for (int i = 0; i < 3; ++i) {
      laws.theta[3 * q + i] = start.plaws[q].coefficients_p[i];
      start_ok = start_ok && std::isfinite(laws.theta[3 * q + i]);
    }
  // Loads for the per-load report; only included ones enter the fit.
  for (const LoadResult& sl : paper.loads) {
    LoadResult lr;
    lr.mass_kg = sl.mass_kg;
    lr.pressure_Pa = sl.pressure_Pa;
    lr.excluded = sl.excluded;
    lr.first_line = sl.first_line;
    lr.readings = sl.readings;
    lr.points = sl.points;
    for (auto& pt : lr.points) pt.right = pt.left = false;
    lr.dropped = sl.dropped;
    m.loads.push_back(std::move(lr));
  }
  if (!start_ok) {
    m.status = "no_starting_point: the paper method's P-laws are not available";
    m.statistics.status = m.status;
    m.failure = "no starting point: the paper method's P-laws are not available";
    return m;
  }

  double theta[12];
  for (int i = 0; i < 12; ++i) theta[i] = laws.theta[i];
  ceres::Problem problem;
  int n = 0;
  std::vector<double> used_masses;
  for (const Load& load : data.loads) {
    if (is_excluded(load.mass_kg, options)) continue;
    auto* f = new LoadOdeResidual{load.pressure_Pa,
                                  load.pressure_Pa / scale,
                                  options.global_smooth_min_width_log10c,
                                  options.global_ode_rtol,
                                  {},
                                  {}};
    for (const Reading& r : load.readings) {
      f->times.push_back(r.time_s);
      f->readings.push_back(r.settlement_mm);
    }
    const int nr = static_cast<int>(load.readings.size());
    n += nr;
    used_masses.push_back(load.mass_kg);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LoadOdeResidual, ceres::DYNAMIC, 12>(f, nr), nullptr,
        theta);
  }
  std::vector<std::string> names;
  for (int q = 0; q < 4; ++q)
    for (int i = 0; i < 3; ++i)
      names.push_back(std::string(kParamNames[q]) + "_c" + std::to_string(i));
  Solved s = solve_and_cover(problem, theta, 12, n, false, names, 200, options.stop);
  for (int i = 0; i < 12; ++i) laws.theta[i] = s.params[i];
  if (s.covariance) laws.covariance = s.covariance->block<12, 12>(0, 0);
  m.statistics = s.statistics;
  if (s.statistics.status != "ok") m.status = s.statistics.status;
  if (s.statistics.status == "not_converged")
    m.failure = "did not converge in " + count_noun(s.statistics.iterations, "iteration") +
                " (Ceres: " + s.statistics.message + ")";

  m.plaws = laws_to_plaws(laws, used_masses, std::vector<FitStatistics>(4, s.statistics));
  for (auto& pl : m.plaws) pl.statistics.correlation.clear();  // the joint one is at method level

  for (LoadResult& lr : m.loads) {
    Estimate v[4];
    evaluate_laws(laws, lr.pressure_Pa, v, lr.dHc_mm, nullptr);
    lr.alpha = v[kAlpha];
    lr.beta = v[kBeta];
    lr.gamma_a = v[kGammaA];
    lr.gamma_b = v[kGammaB];
    // The fitted curve, for the consolidation figure.
    std::vector<double> times;
    for (const Reading& r : lr.readings) times.push_back(r.time_s);
    const double P = lr.pressure_Pa, sw = options.global_smooth_min_width_log10c;
    auto rate = [&](double, double y) {
      return settlement_rate_mm_s<double>(y, v[kAlpha].value, v[kGammaA].value, v[kBeta].value,
                                          v[kGammaB].value, P, sw);
    };
    try {
      lr.model_settlement_mm = integrate_dp45<double>(rate, times, 0.0, 1e-10, 1e-14);
    } catch (const std::exception&) {
      lr.model_settlement_mm.clear();
    }
  }

  m.vehicle = vehicle_estimate(laws, options.vehicle_pressure_Pa);
  return m;
}

}  // namespace washboard::fit::detail
