#include "fit/law_samples.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/normal_deviates.h"

namespace washboard::fit {
namespace {

// Lower Cholesky factor of a 4 x 4 covariance; a zero variance (a fixed parameter) gives a
// zero column. Throws when the matrix is not positive semi-definite to rounding.
std::array<std::array<double, 4>, 4> cholesky(const Matrix& c, const std::string& method) {
  std::array<std::array<double, 4>, 4> L{};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = c[i][j];
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      if (i == j) {
        const double tolerance = 1e-12 * std::fabs(c[i][i]);
        if (!(s >= -tolerance)) {
          throw std::invalid_argument("the covariance of method " + method +
                                      "'s vehicle law is not positive semi-definite");
        }
        L[i][i] = s > 0 ? std::sqrt(s) : 0.0;
      } else {
        L[i][j] = L[j][j] > 0 ? s / L[j][j] : 0.0;
      }
    }
  }
  return L;
}

}  // namespace

std::vector<law::SoftnessLaw> sample_vehicle_laws(const MethodResult& method, int count,
                                                  std::uint64_t seed, LawSampling sampling) {
  std::vector<law::SoftnessLaw> out;
  if (sampling == LawSampling::kMonteCarlo) {
    const std::size_t have = method.monte_carlo ? method.monte_carlo->refits.size() : 0;
    if (have < static_cast<std::size_t>(count)) {
      throw std::invalid_argument(
          "method " + method.name + " has " + std::to_string(have) +
          " Monte-Carlo refits, fewer than the " + std::to_string(count) +
          " samples asked for (refits exist only for synthetic data of a known recipe, and "
          "fit.monte_carlo_realisations sets their number)");
    }
    for (int i = 0; i < count; ++i) {
      const auto& r = method.monte_carlo->refits[i];
      out.push_back({r[0], r[1], r[2], r[3]});
    }
    return out;
  }
  const VehicleEstimate& v = method.vehicle;
  if (!v.covariance || v.covariance->size() != 4) {
    throw std::invalid_argument("method " + method.name +
                                " has no covariance of its vehicle law to sample from");
  }
  const auto L = cholesky(*v.covariance, method.name);
  const std::array<double, 4> mean = v.law().parameters();
  core::NormalDeviates<std::mt19937_64> deviates(seed, core::UniformOffset::kHalf);
  for (int n = 0; n < count; ++n) {
    std::array<double, 4> z;
    for (int i = 0; i < 4; i += 2) deviates.pair(z[i], z[i + 1]);
    std::array<double, 4> law = mean;
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k <= i; ++k) law[i] += L[i][k] * z[k];
    }
    out.push_back(law::SoftnessLaw::from_parameters(law));
  }
  return out;
}

}  // namespace washboard::fit
