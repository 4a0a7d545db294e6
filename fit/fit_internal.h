#pragma once
// Shared by the fit methods; not part of the public interface.

#include <optional>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "fit/fit.h"

namespace washboard::fit::detail {

struct Solved {
  std::vector<double> params;
  std::optional<Eigen::MatrixXd> covariance;
  FitStatistics statistics;
};

// Solves `problem` (one parameter block `block` of size k, n residuals) and computes the
// covariance with ceres::Covariance (DENSE_SVD). With stated_errors the residuals are already
// divided by their sigmas; otherwise the covariance is scaled by the residual variance.
Solved solve_and_cover(ceres::Problem& problem, double* block, int k, int n, bool stated_errors,
                       std::vector<std::string> names, int max_iterations = 100);

ceres::Solver::Options quiet_solver_options(int max_iterations);

Matrix to_matrix(const Eigen::MatrixXd& m);
Matrix correlation_of(const Eigen::MatrixXd& cov);

// The four laws as one 12-vector (per parameter, lowest power first, in p) with a 12x12
// covariance, evaluated at P: values and the 4x4 covariance of alpha, beta, gamma_a, gamma_b.
struct LawSet {
  double pressure_scale_Pa = 1e4;
  Eigen::Matrix<double, 12, 1> theta;
  std::optional<Eigen::Matrix<double, 12, 12>> covariance;
};
void evaluate_laws(const LawSet& laws, double pressure_Pa, Estimate out[4], Estimate& dHc,
                   std::optional<Matrix>* cov4);
// The four laws and dHc at the vehicle pressure, with their covariance.
VehicleEstimate vehicle_estimate(const LawSet& laws, double pressure_Pa);
std::vector<PressureLaw> laws_to_plaws(const LawSet& laws, const std::vector<double>& masses,
                                       const std::vector<FitStatistics>& stats);

MethodResult fit_paper(const Dataset& data, const FitOptions& options);
// `start` is a completed paper fit of the same data (its laws are the starting point).
MethodResult fit_global_ode(const Dataset& data, const FitOptions& options,
                            const MethodResult& start);

bool is_excluded(double mass_kg, const FitOptions& options);

}  // namespace washboard::fit::detail
