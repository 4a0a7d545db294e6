#pragma once
// Shared by the fit methods; not part of the public interface.

#include <atomic>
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
// covariance from the SVD of the Jacobian at the solution, as ceres::Covariance's DENSE_SVD
// does, but from its R factor built one residual block at a time (memory: the largest
// block, not all the readings). With stated_errors the residuals are already divided by
// their sigmas; otherwise the covariance is scaled by the residual variance. Throws
// core::Interrupted when *stop (nullable) is set during the solve.
Solved solve_and_cover(ceres::Problem& problem, double* block, int k, int n, bool stated_errors,
                       std::vector<std::string> names, int max_iterations,
                       const std::atomic<bool>* stop);

// Ceres options with every log line off: Ceres' messages reach the user through the
// statistics (status, message), never as glog lines on stderr.
ceres::Solver::Options quiet_solver_options(int max_iterations);

// Throws core::Interrupted when *stop (nullable) is set.
void check_stop(const std::atomic<bool>* stop);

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
// `paper` is a completed paper fit of the same data (its loads are reported again), `start`
// one whose P-laws are the starting point: the same, or the fit of thinned readings.
MethodResult fit_global_ode(const Dataset& data, const FitOptions& options,
                            const MethodResult& paper, const MethodResult& start);

// The readings a starting point is fitted to: successive readings at least a factor 1.25
// apart in time (about 10 per decade, the spacing of the standard reading times, which it
// leaves as they are). Dense data (a 1 Hz logger) give the paper method softness points
// from differences of readings that differ by a few resolution steps, i.e. noise; thinned,
// they give a start the global fit converges from.
Dataset thinned_for_start(const Dataset& data);
std::size_t reading_count(const Dataset& data);

bool is_excluded(double mass_kg, const FitOptions& options);
std::string kg(double mass_kg);  // "0.4 kg"

}  // namespace washboard::fit::detail
