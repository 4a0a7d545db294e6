#include "sim/traffic.h"

#include <Eigen/Dense>

#include <cassert>
#include <cmath>

namespace washboard::sim {

SpeedClasses gauss_hermite_speeds(double mean_m_s, double sd_m_s, int count) {
  assert(mean_m_s > 0 && sd_m_s > 0 && count >= 1 && count <= 64);
  // Golub-Welsch: the physicists' Hermite recurrence as a symmetric tridiagonal (Jacobi)
  // matrix with off-diagonal sqrt(k / 2); its eigenvalues are the nodes, and the squared
  // first components of its unit eigenvectors times sqrt(pi) the weights.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(count, count);
  for (int k = 1; k < count; ++k) J(k, k - 1) = J(k - 1, k) = std::sqrt(0.5 * k);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(J);
  SpeedClasses out;
  double total = 0;
  for (int k = 0; k < count; ++k) {  // eigenvalues come in increasing order
    const double v = mean_m_s + std::sqrt(2.0) * sd_m_s * eigen.eigenvalues()(k);
    const double first = eigen.eigenvectors()(0, k);
    if (!(v > 0)) {
      ++out.dropped;
      out.dropped_weight += first * first;
      continue;
    }
    if (first * first < kNegligibleSpeedWeight) {
      ++out.negligible;
      out.negligible_weight += first * first;
      continue;
    }
    out.nodes.push_back({v, first * first});  // w_k / sqrt(pi)
    total += first * first;
  }
  for (SpeedNode& n : out.nodes) n.weight /= total;
  return out;
}

}  // namespace washboard::sim
