#include "fit/synthetic.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "core/interrupt.h"
#include "core/normal_deviates.h"
#include "core/number_text.h"
#include "fit/detail/softness_model.h"
#include "fit/input_error.h"
#include "law/softness_law.h"

namespace washboard::fit {

namespace {

using core::shortest;  // the same on every machine

std::string fixed_from_steps(long long steps, int decimals) {
  const bool neg = steps < 0;
  unsigned long long a = neg ? static_cast<unsigned long long>(-steps) : steps;
  std::string digits = std::to_string(a);
  if (static_cast<int>(digits.size()) <= decimals)
    digits.insert(0, decimals + 1 - digits.size(), '0');
  std::string out = digits.substr(0, digits.size() - decimals);
  if (decimals > 0) out += "." + digits.substr(digits.size() - decimals);
  return (neg && a != 0 ? "-" : "") + out;
}

int decimals_of(double resolution) {
  for (int d = 0; d <= 9; ++d) {
    const double scaled = resolution * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-9 * std::max(1.0, scaled)) return d;
  }
  return 9;
}

}  // namespace

double eval_quadratic(const QuadraticHighFirst& q, double p) {
  return (q[0] * p + q[1]) * p + q[2];
}

law::SoftnessLaw truth_at(const SynthRecipe& r, double P) {
  const double p = P / r.pressure_scale_Pa;
  return {eval_quadratic(r.alpha_per_mm, p), eval_quadratic(r.beta_per_mm, p),
          eval_quadratic(r.gamma_a, p), eval_quadratic(r.gamma_b, p)};
}

std::vector<double> truth_settlement_mm(const SynthRecipe& r, double mass_kg) {
  const double P = pressure_Pa(mass_kg, r.specimen_diameter_m, r.gravity_m_s2);
  const law::SoftnessLaw q = truth_at(r, P);
  const double s = r.smooth_min_width_log10c;
  auto rate = [&](double, double y) {
    return detail::settlement_rate_mm_s(y, q.alpha_per_mm, q.gamma_a, q.beta_per_mm, q.gamma_b, P,
                                        s);
  };
  std::vector<double> y;
  try {
    // atol far below the tolerance's relative share of any reading (>= 0.06 mm here).
    y = detail::integrate_dp45<double>(rate, r.times_s, 0.0, r.ode_rtol, 1e-14);
  } catch (const std::exception& e) {
    throw FitError("synthetic truth for " + shortest(mass_kg) + " kg: " + e.what());
  }
  for (double v : y)
    if (!std::isfinite(v))
      throw FitError("synthetic truth for " + shortest(mass_kg) + " kg is not finite");
  return y;
}

Dataset synthesize_truth(const SynthRecipe& r) {
  for (std::size_t i = 0; i < r.times_s.size(); ++i)
    if (!(r.times_s[i] > 0) || (i > 0 && !(r.times_s[i] > r.times_s[i - 1])))
      throw FitError("synthetic recipe: reading times must be positive and increasing");
  Dataset ds;
  ds.source = "<synthetic truth>";
  ds.specimen_diameter_m = r.specimen_diameter_m;
  ds.specimen_height_m = r.specimen_height_m;
  ds.synthetic = true;
  for (double m : r.masses_kg) {
    core::throw_if_interrupted();  // a recipe of many loads runs for as long as it has loads
    if (!(m > 0)) throw FitError("synthetic recipe: masses must be positive");
    Load l;
    l.mass_kg = m;
    l.pressure_Pa = pressure_Pa(m, r.specimen_diameter_m, r.gravity_m_s2);
    const auto y = truth_settlement_mm(r, m);
    for (std::size_t i = 0; i < y.size(); ++i) l.readings.push_back({r.times_s[i], y[i], 0});
    ds.loads.push_back(std::move(l));
  }
  return ds;
}

Dataset synthesize_noisy(const SynthRecipe& r, const Dataset& truth, std::uint64_t seed) {
  core::NormalDeviates<core::Xoshiro256ss> rng(seed, core::UniformOffset::kHalf);
  Dataset ds = truth;
  ds.source = "<synthetic seed " + std::to_string(seed) + ">";
  for (Load& l : ds.loads)
    for (Reading& rd : l.readings) {
      const double noisy = rd.settlement_mm + r.noise_sigma_mm * rng.one();
      const double steps = std::round(noisy / r.resolution_mm);
      rd.settlement_mm = steps * r.resolution_mm;
      if (steps > 0)
        throw FitError("synthetic recipe gives a positive settlement reading (" +
                       shortest(rd.settlement_mm) + " mm at " + shortest(rd.time_s) + " s, " +
                       shortest(l.mass_kg) +
                       " kg): the noise exceeds the true settlement; use fewer early readings "
                       "or less noise");
    }
  return ds;
}

std::string synthesize_csv(const SynthRecipe& r) {
  const Dataset truth = synthesize_truth(r);
  core::NormalDeviates<core::Xoshiro256ss> rng(r.seed, core::UniformOffset::kHalf);
  const int dec = decimals_of(r.resolution_mm);
  std::string out;
  out += "# synthetic: true\n";
  out +=
      "# recipe: docs/model.md section 4 (truth: d(dH)/dt = -c(dH,P) P by adaptive Dormand-Prince, "
      "rtol " +
      shortest(r.ode_rtol) +
      "; log10 c = smooth minimum (s = " + shortest(r.smooth_min_width_log10c) +
      ") of two lines with quadratic P-laws through the anchors; Gaussian noise " +
      shortest(r.noise_sigma_mm) + " mm from xoshiro256** + Box-Muller; rounded to " +
      shortest(r.resolution_mm) + " mm)\n";
  out += "# seed: " + std::to_string(r.seed) + "\n";
  out += "# soil: " + r.soil + "\n";
  out += "# specimen_diameter_m: " + shortest(r.specimen_diameter_m) + "\n";
  out += "# specimen_height_m: " + shortest(r.specimen_height_m) + "\n";
  out += "# noise_sigma_mm: " + shortest(r.noise_sigma_mm) + "\n";
  out += "# resolution_mm: " + shortest(r.resolution_mm) + "\n";
  out += "mass_kg,time_s,settlement_mm\n";
  for (const Load& l : truth.loads)
    for (const Reading& rd : l.readings) {
      const double noisy = rd.settlement_mm + r.noise_sigma_mm * rng.one();
      const long long steps = std::llround(noisy / r.resolution_mm);
      if (steps > 0)
        throw FitError("synthetic recipe gives a positive settlement reading at " +
                       shortest(rd.time_s) + " s, " + shortest(l.mass_kg) +
                       " kg: the noise exceeds the true settlement");
      out += shortest(l.mass_kg) + "," + shortest(rd.time_s) + "," + fixed_from_steps(steps, dec) +
             "\n";
    }
  return out;
}

}  // namespace washboard::fit
