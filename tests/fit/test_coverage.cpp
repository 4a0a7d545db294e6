// The uncertainties the report trusts, bounded from both sides: over repeated synthetic
// realisations the truth lies within one delta-method sigma of the global-ode estimate about
// 68 % of the time. Too small a sigma (overconfident) or too large (useless) both fail.
#include "catch.h"

#include <cmath>

#include "fit/fit.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

TEST_CASE("coverage: the global-ode vehicle sigma covers the truth 68 % of the time", "[fit]") {
  const SynthRecipe recipe;
  const Dataset truth = synthesize_truth(recipe);
  FitOptions options;
  options.monte_carlo_realisations = 0;
  const washboard::law::SoftnessLaw t = truth_at(recipe, options.vehicle_pressure_Pa);
  const double truth_values[4] = {t.alpha_per_mm, t.beta_per_mm, t.gamma_a, t.gamma_b};

  constexpr int kRealisations = 200;
  int covered[4] = {0, 0, 0, 0}, fitted = 0;
  for (int r = 0; r < kRealisations; ++r) {
    const Dataset noisy = synthesize_noisy(recipe, truth, 1000 + static_cast<std::uint64_t>(r));
    const FitReport report = fit_consolidation(noisy, options, nullptr);
    const MethodResult& m = report.method(kMethodGlobalOde);
    if (m.status != "ok") continue;
    ++fitted;
    const Estimate* e[4] = {&m.vehicle.alpha, &m.vehicle.beta, &m.vehicle.gamma_a,
                            &m.vehicle.gamma_b};
    for (int k = 0; k < 4; ++k) {
      REQUIRE(e[k]->sigma);
      covered[k] += std::fabs(e[k]->value - truth_values[k]) <= *e[k]->sigma;
    }
  }
  REQUIRE(fitted >= kRealisations - 2);
  // 68.27 % within the binomial error: 3 standard errors either side.
  const double p = 0.6827;
  const double band = 3 * std::sqrt(p * (1 - p) / fitted);
  for (int k = 0; k < 4; ++k) {
    const double fraction = static_cast<double>(covered[k]) / fitted;
    INFO(kParamNames[k] << ": truth within 1 sigma in " << covered[k] << " of " << fitted);
    CHECK(fraction > p - band);
    CHECK(fraction < p + band);
  }
}
