#include "fit/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include <glog/logging.h>

#include "core/interrupt.h"
#include "core/number_text.h"
#include "fit/detail/fit_internal.h"
#include "law/softness_law.h"

namespace washboard::fit {

namespace detail {

namespace {

// glog's threshold, raised once: Ceres logs some failures (an evaluation that failed, a
// rank-deficient covariance) through glog whatever logging_type says. Nothing below FATAL
// is written, and glog is not initialised, so it opens no log files either.
void silence_glog() {
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    FLAGS_logtostderr = false;
  });
}

// Stops the solver at the next iteration once the flag is set.
class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(const std::atomic<bool>* stop) : stop_(stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return stop_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* stop_;
};

// The R factor of the QR factorisation of the Jacobian at the current parameters (k
// columns, at most k rows), accumulated one residual block at a time: R is that of [R; J_b].
Eigen::MatrixXd jacobian_r(ceres::Problem& problem, int k) {
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  Eigen::MatrixXd R(0, k);
  ceres::Problem::EvaluateOptions eo;
  for (ceres::ResidualBlockId id : ids) {
    eo.residual_blocks = {id};
    ceres::CRSMatrix crs;
    problem.Evaluate(eo, nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(R.rows() + crs.num_rows, k);
    S.topRows(R.rows()) = R;
    for (int r = 0; r < crs.num_rows; ++r)
      for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i)
        S(R.rows() + r, crs.cols[i]) = crs.values[i];
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(S);
    const Eigen::Index m = std::min<Eigen::Index>(S.rows(), k);
    R = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  }
  return R;
}

}  // namespace

ceres::Solver::Options quiet_solver_options(int max_iterations) {
  silence_glog();
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  return o;
}

void check_stop(const std::atomic<bool>* stop) {
  core::throw_if_stopped(stop, "the fit");
}

Matrix to_matrix(const Eigen::MatrixXd& m) {
  Matrix out(m.rows(), std::vector<double>(m.cols()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) out[i][j] = m(i, j);
  return out;
}

Matrix correlation_of(const Eigen::MatrixXd& cov) {
  Eigen::MatrixXd r = cov;
  for (int i = 0; i < cov.rows(); ++i)
    for (int j = 0; j < cov.cols(); ++j) r(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
  return to_matrix(r);
}

Solved solve_and_cover(ceres::Problem& problem, double* block, int k, int n, bool stated_errors,
                       std::vector<std::string> names, int max_iterations,
                       const std::atomic<bool>* stop) {
  Solved out;
  FitStatistics& st = out.statistics;
  st.points = n;
  st.parameters = k;
  st.parameter_names = std::move(names);
  st.covariance_scaling = stated_errors ? "stated_errors" : "scaled_by_residual_variance";

  ceres::Solver::Options options = quiet_solver_options(max_iterations);
  StopCallback stop_callback(stop);
  if (stop) options.callbacks.push_back(&stop_callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  check_stop(stop);
  out.params.assign(block, block + k);
  // iterations[0] is the evaluation at the start, not an iteration.
  st.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  st.message = summary.message;
  // A failed solve leaves a final_cost of -1: no statistics then, rather than chi2 = -2.
  if (!summary.IsSolutionUsable() || !(summary.final_cost >= 0)) {
    st.status = "not_converged";
    return out;
  }
  const double chi2 = 2.0 * summary.final_cost;  // Ceres' cost is half the sum of squares
  st.chi2 = chi2;
  const int dof = n - k;
  if (dof > 0) st.reduced_chi2 = chi2 / dof;
  if (stated_errors) {
    st.aic = chi2 + 2.0 * k;
    st.bic = chi2 + k * std::log(static_cast<double>(n));
  } else if (chi2 > 0) {
    // Gaussian likelihood with the unknown sigma profiled out.
    st.aic = n * std::log(chi2 / n) + 2.0 * k;
    st.bic = n * std::log(chi2 / n) + k * std::log(static_cast<double>(n));
  }
  if (summary.termination_type != ceres::CONVERGENCE) {
    st.status = "not_converged";
    return out;
  }
  for (double v : out.params)
    if (!std::isfinite(v)) {
      st.status = "not_converged";
      st.message += " (a parameter is not finite)";
      return out;
    }
  if (!stated_errors && dof <= 0) {
    st.status = "no_dof";
    return out;
  }

  // J = Q R and R = U S V', so the covariance (J'J)^-1 is V S^-2 V'. The rank test is Ceres'
  // (DENSE_SVD): the eigenvalues of J'J, i.e. squared singular values, against
  // min_reciprocal_condition_number = 1e-14.
  const Eigen::MatrixXd R = jacobian_r(problem, k);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double smax = sv.size() ? sv(0) : 0, smin = sv.size() ? sv(sv.size() - 1) : 0;
  if (sv.size() < k || !(smax > 0) || (smin / smax) * (smin / smax) < 1e-14) {
    st.status = "rank_deficient";
    return out;
  }
  const Eigen::VectorXd inv_s2 = sv.array().square().inverse();
  Eigen::MatrixXd cm = svd.matrixV() * inv_s2.asDiagonal() * svd.matrixV().transpose();
  if (!stated_errors) cm *= chi2 / dof;
  for (int i = 0; i < k; ++i)
    if (!(cm(i, i) > 0) || !std::isfinite(cm(i, i))) {
      st.status = "rank_deficient";
      return out;
    }
  st.status = "ok";
  st.correlation = correlation_of(cm);
  out.covariance = cm;
  return out;
}

VehicleEstimate vehicle_estimate(const LawSet& laws, double pressure_Pa) {
  VehicleEstimate v;
  v.pressure_Pa = pressure_Pa;
  Estimate e[4];
  evaluate_laws(laws, pressure_Pa, e, v.dHc_mm, &v.covariance);
  v.alpha = e[kAlpha];
  v.beta = e[kBeta];
  v.gamma_a = e[kGammaA];
  v.gamma_b = e[kGammaB];
  return v;
}

void evaluate_laws(const LawSet& laws, double P, Estimate out[4], Estimate& dHc,
                   std::optional<Matrix>* cov4) {
  const double p = P / laws.pressure_scale_Pa;
  Eigen::Matrix<double, 4, 12> G = Eigen::Matrix<double, 4, 12>::Zero();
  Eigen::Vector4d v;
  for (int q = 0; q < 4; ++q) {
    G(q, 3 * q) = 1;
    G(q, 3 * q + 1) = p;
    G(q, 3 * q + 2) = p * p;
  }
  v = G * laws.theta;
  for (int q = 0; q < 4; ++q) out[q] = Estimate{v[q], std::nullopt};
  const law::SoftnessLaw at{v[kAlpha], v[kBeta], v[kGammaA], v[kGammaB]};
  dHc = Estimate{at.crossover_mm(), std::nullopt};
  if (cov4) cov4->reset();
  if (!laws.covariance) return;
  const Eigen::Matrix4d C = G * (*laws.covariance) * G.transpose();
  for (int q = 0; q < 4; ++q)
    if (C(q, q) > 0 && std::isfinite(C(q, q))) out[q].sigma = std::sqrt(C(q, q));
  const law::CrossoverGradient g = law::crossover_gradient(at);
  Eigen::Vector4d grad;
  grad[kAlpha] = g.alpha;
  grad[kBeta] = g.beta;
  grad[kGammaA] = g.gamma_a;
  grad[kGammaB] = g.gamma_b;
  const double var = grad.dot(C * grad);
  if (var > 0 && std::isfinite(var)) dHc.sigma = std::sqrt(var);
  if (cov4) *cov4 = to_matrix(C);
}

std::vector<PressureLaw> laws_to_plaws(const LawSet& laws, const std::vector<double>& masses,
                                       const std::vector<FitStatistics>& stats) {
  std::vector<PressureLaw> out;
  const double s = laws.pressure_scale_Pa;
  for (int q = 0; q < 4; ++q) {
    PressureLaw pl;
    pl.parameter = kParamNames[q];
    pl.pressure_scale_Pa = s;
    pl.masses_kg = masses;
    for (int i = 0; i < 3; ++i) {
      pl.coefficients_p[i] = laws.theta[3 * q + i];
      pl.coefficients_P[i] = laws.theta[3 * q + i] / std::pow(s, i);
    }
    if (laws.covariance) {
      const Eigen::Matrix3d cp = laws.covariance->block<3, 3>(3 * q, 3 * q);
      Eigen::Matrix3d cP;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) cP(i, j) = cp(i, j) / std::pow(s, i + j);
      pl.covariance_p = to_matrix(cp);
      pl.covariance_P = to_matrix(cP);
    }
    if (q < static_cast<int>(stats.size())) pl.statistics = stats[q];
    out.push_back(std::move(pl));
  }
  return out;
}

std::string kg(double mass_kg) {
  return core::formatted("%g kg", mass_kg);
}

bool is_excluded(double mass_kg, const FitOptions& options) {
  for (double m : options.exclude_masses_kg)
    if (std::abs(m - mass_kg) <= 1e-9 * std::max(1.0, std::abs(m))) return true;
  return false;
}

namespace {

struct LineResidual {
  double x, y;
  template <typename T>
  bool operator()(const T* ab, T* r) const {
    r[0] = T(y) - (ab[0] * x + ab[1]);
    return true;
  }
};

LineFit fit_line(const std::vector<SoftnessPoint>& pts, const std::vector<int>& idx,
                 const std::atomic<bool>* stop) {
  LineFit lf;
  double block[2] = {0, 0};
  double ymean = 0;
  lf.dH_min_mm = std::numeric_limits<double>::infinity();
  lf.dH_max_mm = -std::numeric_limits<double>::infinity();
  for (int i : idx) {
    ymean += pts[i].log10_c / idx.size();
    lf.dH_min_mm = std::min(lf.dH_min_mm, pts[i].dH_mid_mm);
    lf.dH_max_mm = std::max(lf.dH_max_mm, pts[i].dH_mid_mm);
  }
  block[1] = ymean;
  ceres::Problem problem;
  for (int i : idx)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(
                                 new LineResidual{pts[i].dH_mid_mm, pts[i].log10_c}),
                             nullptr, block);
  Solved s = solve_and_cover(problem, block, 2, static_cast<int>(idx.size()), false,
                             {"slope", "intercept"}, 100, stop);
  lf.slope = s.params[0];
  lf.intercept = s.params[1];
  if (s.covariance) {
    const auto& c = *s.covariance;
    lf.covariance = std::array<double, 4>{c(0, 0), c(0, 1), c(1, 0), c(1, 1)};
  }
  lf.statistics = std::move(s.statistics);
  return lf;
}

struct QuadResidual {
  double p, y, sigma;
  template <typename T>
  bool operator()(const T* c, T* r) const {
    r[0] = (T(y) - (c[0] + c[1] * p + c[2] * p * p)) / sigma;
    return true;
  }
};

}  // namespace

MethodResult fit_paper(const Dataset& data, const FitOptions& options) {
  MethodResult m;
  m.name = kMethodPaper;
  m.description =
      "Paper section II: per load, straight lines in (dH, log10 c) through the " +
      std::to_string(options.right_points) + " rightmost and " +
      std::to_string(options.left_points) +
      " leftmost softness points; each parameter then a weighted quadratic in P over the "
      "included loads, evaluated at the vehicle pressure.";
  const double scale = 1e4;

  // Per-load lines.
  for (const Load& load : data.loads) {
    LoadResult lr;
    lr.mass_kg = load.mass_kg;
    lr.pressure_Pa = load.pressure_Pa;
    lr.first_line = load.first_line;
    lr.excluded = is_excluded(load.mass_kg, options);
    lr.readings = load.readings;
    lr.points = softness_points(load, &lr.dropped);
    const int np = static_cast<int>(lr.points.size());
    if (np < options.right_points + options.left_points)
      throw InputError(data.source, load.first_line,
                       "load " + kg(load.mass_kg) + " gives " + count_noun(np, "softness point") +
                           " (" + count_noun(lr.dropped, "interval") +
                           " did not settle); the paper method needs " +
                           std::to_string(options.right_points + options.left_points));
    std::vector<int> order(np);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return lr.points[a].dH_mid_mm > lr.points[b].dH_mid_mm; });
    std::vector<int> right(order.begin(), order.begin() + options.right_points);
    std::vector<int> left(order.end() - options.left_points, order.end());
    for (int i : right) lr.points[i].right = true;
    for (int i : left) lr.points[i].left = true;
    lr.right = fit_line(lr.points, right, options.stop);
    lr.left = fit_line(lr.points, left, options.stop);
    for (const auto& [side, line] : {std::pair{"right", &lr.right}, std::pair{"left", &lr.left}})
      if (m.failure.empty() && !lr.excluded && line->statistics.status == "not_converged")
        m.failure = "load " + kg(load.mass_kg) + ": the " + side +
                    " line did not converge (Ceres: " + line->statistics.message + ")";
    lr.alpha.value = lr.right.slope;
    lr.gamma_a.value = lr.right.intercept;
    lr.beta.value = lr.left.slope;
    lr.gamma_b.value = lr.left.intercept;
    const law::SoftnessLaw lines{lr.alpha.value, lr.beta.value, lr.gamma_a.value, lr.gamma_b.value};
    lr.dHc_mm.value = lines.crossover_mm();
    if (lr.right.covariance) {
      lr.alpha.sigma = std::sqrt((*lr.right.covariance)[0]);
      lr.gamma_a.sigma = std::sqrt((*lr.right.covariance)[3]);
    }
    if (lr.left.covariance) {
      lr.beta.sigma = std::sqrt((*lr.left.covariance)[0]);
      lr.gamma_b.sigma = std::sqrt((*lr.left.covariance)[3]);
    }
    if (lr.right.covariance && lr.left.covariance) {
      // The two lines use disjoint points: block-diagonal covariance.
      const auto& R = *lr.right.covariance;
      const auto& L = *lr.left.covariance;
      const law::CrossoverGradient g = law::crossover_gradient(lines);
      const double g_a = g.alpha, g_b = g.beta, g_ga = g.gamma_a, g_gb = g.gamma_b;
      const double var = g_a * g_a * R[0] + 2 * g_a * g_ga * R[1] + g_ga * g_ga * R[3] +
                         g_b * g_b * L[0] + 2 * g_b * g_gb * L[1] + g_gb * g_gb * L[3];
      if (var > 0 && std::isfinite(var)) lr.dHc_mm.sigma = std::sqrt(var);
    }
    m.loads.push_back(std::move(lr));
  }

  // P-laws: for each parameter a quadratic in p weighted by the per-load sigmas.
  LawSet laws;
  laws.pressure_scale_Pa = scale;
  laws.theta.setZero();
  std::vector<FitStatistics> law_stats(4);
  std::vector<double> used_masses;
  std::vector<int> used;  // load indices with all four sigmas
  for (std::size_t j = 0; j < m.loads.size(); ++j) {
    const LoadResult& lr = m.loads[j];
    if (lr.excluded) continue;
    if (lr.right.covariance && lr.left.covariance) {
      used.push_back(static_cast<int>(j));
      used_masses.push_back(lr.mass_kg);
    }
  }
  const int nl = static_cast<int>(used.size());
  auto value_of = [&](const LoadResult& lr, int q) -> const Estimate& {
    switch (q) {
      case kAlpha:
        return lr.alpha;
      case kBeta:
        return lr.beta;
      case kGammaA:
        return lr.gamma_a;
      default:
        return lr.gamma_b;
    }
  };
  if (nl < 3) {
    m.status = "insufficient_loads: " + count_noun(nl, "included load") +
               (nl == 1 ? " has" : " have") + " determinable line fits; a quadratic P-law needs 3";
    if (m.failure.empty())
      m.failure = "only " + count_noun(nl, "included load") + (nl == 1 ? " has" : " have") +
                  " line fits with an uncertainty (the others are rank deficient or did not "
                  "converge); the quadratic P-laws need 3";
    for (auto& s : law_stats) s.status = "insufficient_loads";
    m.plaws = laws_to_plaws(laws, used_masses, law_stats);
    for (auto& pl : m.plaws) {
      // Both forms: global-ode starts from coefficients_p, and zeros are not a start.
      for (auto& c : pl.coefficients_P) c = std::numeric_limits<double>::quiet_NaN();
      for (auto& c : pl.coefficients_p) c = std::numeric_limits<double>::quiet_NaN();
    }
    m.vehicle.pressure_Pa = options.vehicle_pressure_Pa;
    return m;
  }
  bool all_cov = true;
  std::vector<Eigen::MatrixXd> Lmat(4);  // coefficient = L * y (linear weighted least squares)
  for (int q = 0; q < 4; ++q) {
    double c[3] = {0, 0, 0};
    ceres::Problem problem;
    for (int j : used) {
      const LoadResult& lr = m.loads[j];
      const Estimate& e = value_of(lr, q);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<QuadResidual, 1, 3>(
                                   new QuadResidual{lr.pressure_Pa / scale, e.value, *e.sigma}),
                               nullptr, c);
    }
    Solved s = solve_and_cover(problem, c, 3, nl, true, {"c0", "c1", "c2"}, 100, options.stop);
    for (int i = 0; i < 3; ++i) laws.theta[3 * q + i] = s.params[i];
    law_stats[q] = s.statistics;
    if (!s.covariance) {
      all_cov = false;
      continue;
    }
    Eigen::MatrixXd X(nl, 3), W = Eigen::MatrixXd::Zero(nl, nl);
    for (int r = 0; r < nl; ++r) {
      const LoadResult& lr = m.loads[used[r]];
      const double p = lr.pressure_Pa / scale;
      X(r, 0) = 1;
      X(r, 1) = p;
      X(r, 2) = p * p;
      const double sg = *value_of(lr, q).sigma;
      W(r, r) = 1 / (sg * sg);
    }
    Lmat[q] = (*s.covariance) * X.transpose() * W;
  }
  if (all_cov) {
    // Full 12x12: alpha and gamma_a of a load come from the same line (correlated), as do beta
    // and gamma_b; the right and left lines share no point.
    Eigen::Matrix<double, 12, 12> C = Eigen::Matrix<double, 12, 12>::Zero();
    for (int q = 0; q < 4; ++q)
      for (int r = 0; r < 4; ++r) {
        Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nl, nl);
        const bool right_q = (q == kAlpha || q == kGammaA), right_r = (r == kAlpha || r == kGammaA);
        if (right_q != right_r) continue;
        for (int k = 0; k < nl; ++k) {
          const LoadResult& lr = m.loads[used[k]];
          const auto& cv = right_q ? *lr.right.covariance : *lr.left.covariance;
          const int iq = (q == kAlpha || q == kBeta) ? 0 : 1;
          const int ir = (r == kAlpha || r == kBeta) ? 0 : 1;
          D(k, k) = cv[2 * iq + ir];
        }
        C.block<3, 3>(3 * q, 3 * r) = Lmat[q] * D * Lmat[r].transpose();
      }
    laws.covariance = C;
  }
  m.plaws = laws_to_plaws(laws, used_masses, law_stats);
  for (int q = 0; q < 4; ++q) {
    if (law_stats[q].status != "ok")
      m.status = std::string(kParamNames[q]) + " P-law: " + law_stats[q].status;
    if (m.failure.empty() && law_stats[q].status == "not_converged")
      m.failure = std::string("the ") + kParamNames[q] +
                  " P-law did not converge (Ceres: " + law_stats[q].message + ")";
  }

  m.vehicle = vehicle_estimate(laws, options.vehicle_pressure_Pa);

  // Method-level statistics: the per-load line fits of the included loads, summed.
  FitStatistics& st = m.statistics;
  st.status = m.status == "ok" ? "ok" : m.status;
  st.covariance_scaling = "scaled_by_residual_variance";
  st.chi2 = 0;
  st.aic = 0;
  st.bic = 0;
  for (const LoadResult& lr : m.loads) {
    if (lr.excluded) continue;
    for (const LineFit* lf : {&lr.right, &lr.left}) {
      st.points += lf->statistics.points;
      st.parameters += lf->statistics.parameters;
      st.iterations += lf->statistics.iterations;
      st.chi2 += lf->statistics.chi2;
      st.aic += lf->statistics.aic;
      st.bic += lf->statistics.bic;
    }
  }
  if (st.points > st.parameters) st.reduced_chi2 = st.chi2 / (st.points - st.parameters);
  return m;
}

}  // namespace detail

std::vector<SoftnessPoint> softness_points(const Load& load, int* dropped) {
  std::vector<SoftnessPoint> out;
  int drop = 0;
  double t0 = 0, y0 = 0;
  for (std::size_t i = 0; i < load.readings.size(); ++i) {
    const double t1 = load.readings[i].time_s, y1 = load.readings[i].settlement_mm;
    const double dy = y1 - y0;
    if (dy < 0) {
      const double c = -(dy * 1e-3) / ((t1 - t0) * load.pressure_Pa);
      out.push_back({0.5 * (y0 + y1), c, std::log10(c), static_cast<int>(i)});
    } else {
      ++drop;
    }
    t0 = t1;
    y0 = y1;
  }
  if (dropped) *dropped = drop;
  return out;
}

namespace detail {

Dataset thinned_for_start(const Dataset& data) {
  Dataset thin;
  thin.source = data.source;
  thin.specimen_diameter_m = data.specimen_diameter_m;
  thin.specimen_height_m = data.specimen_height_m;
  thin.synthetic = data.synthetic;
  for (const Load& load : data.loads) {
    Load kept{load.mass_kg, load.pressure_Pa, {}, load.first_line};
    for (const Reading& r : load.readings)
      if (kept.readings.empty() || r.time_s >= 1.25 * kept.readings.back().time_s)
        kept.readings.push_back(r);
    thin.loads.push_back(std::move(kept));
  }
  return thin;
}

std::size_t reading_count(const Dataset& data) {
  std::size_t n = 0;
  for (const Load& load : data.loads) n += load.readings.size();
  return n;
}

}  // namespace detail

void require_success(const FitReport& report) {
  for (const MethodResult& m : report.methods)
    if (!m.failure.empty())
      throw FitError(report.source + ": fit method " + m.name + ": " + m.failure);
}

const MethodResult& FitReport::method(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return m;
  throw std::out_of_range("no fit method '" + name + "' in the report");
}

namespace {

std::uint64_t realisation_seed(std::uint64_t base, int r) {
  // Distinct well-mixed seeds per realisation (splitmix64 finaliser of base, r).
  std::uint64_t z = base * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(r) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::array<double, 5> vehicle_values(const MethodResult& m) {
  return {m.vehicle.alpha.value, m.vehicle.beta.value, m.vehicle.gamma_a.value,
          m.vehicle.gamma_b.value, m.vehicle.dHc_mm.value};
}

}  // namespace

FitReport fit_consolidation(const Dataset& data, const FitOptions& options,
                            const SynthRecipe* truth_recipe) {
  if (options.right_points < 3 || options.left_points < 3)
    throw InputError(data.source, 0,
                     "fit.right_points and fit.left_points must be at least 3 (a line with a "
                     "stated uncertainty needs a residual degree of freedom)");
  if (!(options.vehicle_pressure_Pa > 0))
    throw InputError(data.source, 0, "vehicle pressure must be positive");
  int included = 0;
  for (const Load& l : data.loads)
    if (!detail::is_excluded(l.mass_kg, options)) ++included;
  if (included < 3)
    throw InputError(data.source, 0,
                     "the data have " + count_noun(static_cast<long>(data.loads.size()), "load") +
                         ", " + std::to_string(included) +
                         " of them not excluded by "
                         "fit.exclude_masses_kg; the quadratic P-laws need at least 3");
  if (!(options.global_smooth_min_width_log10c > 0))
    throw InputError(data.source, 0, "the global-ode smooth-minimum width must be > 0 (log10 c)");
  if (!(options.global_ode_rtol > 0 && options.global_ode_rtol <= 1e-3))
    throw InputError(data.source, 0, "the global-ode integrator tolerance must be in (0, 1e-3]");
  if (options.monte_carlo_realisations < 0)
    throw InputError(data.source, 0, "fit.monte_carlo_realisations must be >= 0");
  bool has_paper = false;
  for (const auto& name : options.methods) {
    if (name == kMethodPaper)
      has_paper = true;
    else if (name != kMethodGlobalOde)
      throw InputError(data.source, 0,
                       "unknown fit method '" + name + "' (known: paper, global-ode)");
  }

  FitReport rep;
  rep.source = data.source;
  rep.synthetic = data.synthetic;
  rep.metadata = data.metadata;
  rep.specimen_diameter_m = data.specimen_diameter_m;
  rep.specimen_height_m = data.specimen_height_m;
  rep.options = options;
  if (!has_paper) rep.options.methods.insert(rep.options.methods.begin(), kMethodPaper);

  using clock = std::chrono::steady_clock;
  auto run_all = [&](const Dataset& d, std::vector<MethodResult>& out) {
    auto t0 = clock::now();
    out.push_back(detail::fit_paper(d, rep.options));
    out.back().wall_s = std::chrono::duration<double>(clock::now() - t0).count();
    for (const auto& name : rep.options.methods) {
      if (name != kMethodGlobalOde) continue;
      t0 = clock::now();
      const MethodResult& paper = out.front();
      const Dataset thin = detail::thinned_for_start(d);
      std::optional<MethodResult> start;
      if (detail::reading_count(thin) < detail::reading_count(d)) {
        try {
          start = detail::fit_paper(thin, rep.options);
        } catch (const InputError&) {
          // Too few points once thinned: start from the fit of all readings.
        }
      }
      MethodResult g = detail::fit_global_ode(d, rep.options, paper, start ? *start : paper);
      g.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
      out.push_back(std::move(g));
    }
  };
  run_all(data, rep.methods);

  if (truth_recipe) {
    TruthSummary ts;
    ts.seed = truth_recipe->seed;
    for (const Load& l : data.loads)
      ts.loads.push_back({l.mass_kg, l.pressure_Pa, truth_at(*truth_recipe, l.pressure_Pa)});
    ts.vehicle_pressure_Pa = options.vehicle_pressure_Pa;
    ts.vehicle = truth_at(*truth_recipe, options.vehicle_pressure_Pa);
    rep.truth = ts;

    const int R = options.monte_carlo_realisations;
    if (R > 0) {
      const Dataset truth = synthesize_truth(*truth_recipe);
      const std::size_t nm = rep.methods.size();
      std::vector<std::vector<std::array<double, 5>>> samples(nm);
      std::vector<int> failed(nm, 0);
      std::vector<double> wall(nm, 0);
      for (int r = 0; r < R; ++r) {
        detail::check_stop(options.stop);
        Dataset noisy =
            synthesize_noisy(*truth_recipe, truth, realisation_seed(options.monte_carlo_seed, r));
        noisy.source = data.source + " (Monte Carlo realisation " + std::to_string(r) + ")";
        std::vector<MethodResult> res;
        try {
          run_all(noisy, res);
        } catch (const core::Interrupted&) {
          throw;
        } catch (const std::exception&) {
          // A realisation whose data a method cannot use counts as failed for every method.
          for (auto& f : failed) ++f;
          continue;
        }
        for (std::size_t k = 0; k < nm && k < res.size(); ++k) {
          wall[k] += res[k].wall_s;
          const auto v = vehicle_values(res[k]);
          bool finite = res[k].status == "ok";
          for (double x : v) finite = finite && std::isfinite(x);
          if (finite)
            samples[k].push_back(v);
          else
            ++failed[k];
        }
      }
      for (std::size_t k = 0; k < nm; ++k) {
        MonteCarloSummary mc;
        mc.realisations = R;
        mc.failed = failed[k];
        mc.seed = options.monte_carlo_seed;
        mc.wall_s = wall[k];
        mc.refits = samples[k];
        const auto& s = samples[k];
        const double n = static_cast<double>(s.size());
        for (int i = 0; i < 5; ++i) {
          double mean = 0;
          for (const auto& v : s) mean += v[i] / n;
          double var = 0;
          for (const auto& v : s) var += (v[i] - mean) * (v[i] - mean);
          mc.mean[i] = s.empty() ? std::numeric_limits<double>::quiet_NaN() : mean;
          mc.sigma[i] =
              s.size() > 1 ? std::sqrt(var / (n - 1)) : std::numeric_limits<double>::quiet_NaN();
          std::vector<double> xs;
          for (const auto& v : s) xs.push_back(v[i]);
          std::sort(xs.begin(), xs.end());
          auto quantile = [&](double f) {
            const double pos = f * (xs.size() - 1);
            const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
            const std::size_t hi = std::min(lo + 1, xs.size() - 1);
            return xs[lo] + (pos - lo) * (xs[hi] - xs[lo]);
          };
          mc.sigma_robust[i] = xs.size() > 1 ? 0.5 * (quantile(0.841344746) - quantile(0.158655254))
                                             : std::numeric_limits<double>::quiet_NaN();
        }
        rep.methods[k].monte_carlo = mc;
      }
    }
  }
  return rep;
}

Estimate evaluate(const PressureLaw& law, double pressure_Pa) {
  Estimate e{law::quadratic_at(law.coefficients_P, pressure_Pa), std::nullopt};
  if (!law.covariance_P) return e;
  const double g[3] = {1.0, pressure_Pa, pressure_Pa * pressure_Pa};
  double var = 0;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) var += g[a] * (*law.covariance_P)[a][b] * g[b];
  }
  e.sigma = std::sqrt(std::max(0.0, var));
  return e;
}

law::PressureLaws pressure_laws(const MethodResult& method) {
  if (method.plaws.size() != 4) {
    throw std::invalid_argument("the " + method.name + " fit has no P-laws");
  }
  law::PressureLaws out;
  std::vector<double> masses;  // the loads the P-laws were fitted to, as each lists them
  for (std::size_t q = 0; q < 4; ++q) {
    out.coefficients_P[q] = method.plaws[q].coefficients_P;
    masses.insert(masses.end(), method.plaws[q].masses_kg.begin(), method.plaws[q].masses_kg.end());
  }
  std::vector<double> pressures;
  for (const LoadResult& load : method.loads) {
    if (std::find(masses.begin(), masses.end(), load.mass_kg) != masses.end())
      pressures.push_back(load.pressure_Pa);
  }
  out.fitted = law::PressureRange::of(pressures);
  out.anchor_pressure_Pa = method.vehicle.pressure_Pa;
  out.anchor = method.vehicle.law();
  return out;
}

}  // namespace washboard::fit
