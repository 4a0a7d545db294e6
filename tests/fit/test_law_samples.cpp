// Vehicle laws drawn from a fit's uncertainty (fit/law_samples.h).
#include "catch.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include "fit/law_samples.h"
#include "law/softness_law.h"

using namespace washboard::fit;
using washboard::law::SoftnessLaw;

namespace {

MethodResult method_with(const Matrix& covariance) {
  MethodResult m;
  m.name = "test";
  m.vehicle.alpha.value = 0.1;
  m.vehicle.beta.value = 4.0;
  m.vehicle.gamma_a.value = -8.6;
  m.vehicle.gamma_b.value = 25.0;
  m.vehicle.covariance = covariance;
  return m;
}

}  // namespace

TEST_CASE("law samples: a law without uncertainty is drawn as itself", "[law_samples]") {
  const Matrix zero(4, std::vector<double>(4, 0.0));
  const std::vector<SoftnessLaw> laws =
      sample_vehicle_laws(method_with(zero), 10, 3, LawSampling::kCovariance);
  REQUIRE(laws.size() == 10);
  for (const SoftnessLaw& l : laws) {
    CHECK(l.alpha_per_mm == 0.1);
    CHECK(l.beta_per_mm == 4.0);
    CHECK(l.gamma_a == -8.6);
    CHECK(l.gamma_b == 25.0);
  }
}

TEST_CASE("law samples: the covariance's normal, seeded", "[law_samples]") {
  // Correlated alpha and gamma_a (as one line's slope and intercept are), beta and gamma_b.
  const Matrix c = {
      {0.0025, 0, 0.003, 0}, {0, 4.0, 0, 18.0}, {0.003, 0, 0.01, 0}, {0, 18.0, 0, 100.0}};
  const MethodResult m = method_with(c);
  const int n = 20000;
  const std::vector<SoftnessLaw> laws = sample_vehicle_laws(m, n, 7, LawSampling::kCovariance);
  CHECK(laws == sample_vehicle_laws(m, n, 7, LawSampling::kCovariance));
  CHECK(laws != sample_vehicle_laws(m, n, 8, LawSampling::kCovariance));
  const std::array<double, 4> mean = {0.1, 4.0, -8.6, 25.0};
  for (int i = 0; i < 4; ++i) {
    double sum = 0;
    for (const SoftnessLaw& l : laws) sum += l.parameters()[i];
    const double sample_mean = sum / n;
    // Within 4 standard errors of the mean, and the variance within 4 of its own (the
    // variance of a sample variance is 2 sigma^4 / (n - 1)).
    CHECK(std::fabs(sample_mean - mean[i]) < 4 * std::sqrt(c[i][i] / n));
    for (int j = 0; j <= i; ++j) {
      double cov = 0;
      for (const SoftnessLaw& l : laws)
        cov += (l.parameters()[i] - mean[i]) * (l.parameters()[j] - mean[j]);
      cov /= n;
      const double se = std::sqrt((c[i][i] * c[j][j] + c[i][j] * c[i][j]) / n);
      INFO("covariance " << i << "," << j << ": " << cov << " against " << c[i][j]);
      CHECK(std::fabs(cov - c[i][j]) < 4 * se);
    }
  }
}

TEST_CASE("law samples: refusals say why", "[law_samples]") {
  const Matrix not_psd = {{1, 2, 0, 0}, {2, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  CHECK_THROWS_WITH(sample_vehicle_laws(method_with(not_psd), 3, 1, LawSampling::kCovariance),
                    Catch::Contains("not positive semi-definite"));
  MethodResult none = method_with({});
  none.vehicle.covariance.reset();
  CHECK_THROWS_WITH(sample_vehicle_laws(none, 3, 1, LawSampling::kCovariance),
                    Catch::Contains("no covariance"));
  // Monte Carlo: the first refits, in order; fewer than asked for is refused.
  MethodResult mc = method_with({});
  mc.monte_carlo = MonteCarloSummary{};
  mc.monte_carlo->refits = {{1, 2, 3, 4, 5}, {6, 7, 8, 9, 10}, {11, 12, 13, 14, 15}};
  const std::vector<SoftnessLaw> two = sample_vehicle_laws(mc, 2, 99, LawSampling::kMonteCarlo);
  REQUIRE(two.size() == 2);
  CHECK(two[1] == SoftnessLaw{6, 7, 8, 9});
  CHECK_THROWS_WITH(sample_vehicle_laws(mc, 4, 1, LawSampling::kMonteCarlo),
                    Catch::Contains("3 Monte-Carlo refits, fewer than the 4"));
}
