#include "law/softness_law.h"

#include <algorithm>
#include <limits>

#include "core/physical_constants.h"

namespace washboard::law {

double contact_pressure_Pa(double mass_kg, double contact_area_m2) {
  return mass_kg * core::kStandardGravity_m_s2 / contact_area_m2;
}

double paper_vehicle_pressure_Pa() {
  return contact_pressure_Pa(kPaperVehicleMass_kg, kPaperContactArea_m2);
}

double SoftnessLaw::crossover_mm() const {
  return (gamma_b - gamma_a) / (alpha_per_mm - beta_per_mm);
}

double SoftnessLaw::primary_above_mm() const {
  return alpha_per_mm != beta_per_mm ? crossover_mm() : -std::numeric_limits<double>::infinity();
}

double SoftnessLaw::log10_c(double dH_mm) const {
  return dH_mm > primary_above_mm() ? alpha_per_mm * dH_mm + gamma_a
                                    : beta_per_mm * dH_mm + gamma_b;
}

std::array<double, 4> SoftnessLaw::parameters() const {
  return {alpha_per_mm, beta_per_mm, gamma_a, gamma_b};
}

SoftnessLaw SoftnessLaw::from_parameters(const std::array<double, 4>& p) {
  return {p[0], p[1], p[2], p[3]};
}

CrossoverGradient crossover_gradient(const SoftnessLaw& law) {
  const double den = law.alpha_per_mm - law.beta_per_mm;
  const double dHc = law.crossover_mm();
  return {-dHc / den, dHc / den, -1 / den, 1 / den};
}

double quadratic_at(const Quadratic& q, double pressure_Pa) {
  // Summed from zero, lowest power first, P^2 as P * P: fit::evaluate's order, so that a law
  // read back from fit.json is the law in memory bit for bit.
  double value = 0.0;
  value += q[0];
  value += q[1] * pressure_Pa;
  value += q[2] * (pressure_Pa * pressure_Pa);
  return value;
}

PressureRange PressureRange::of(const std::vector<double>& pressures_Pa) {
  if (pressures_Pa.empty()) return {};
  const auto [min, max] = std::minmax_element(pressures_Pa.begin(), pressures_Pa.end());
  return {*min, *max};
}

bool PressureRange::empty() const {
  return !(max_Pa > 0);
}

double PressureRange::outside_factor(double pressure_Pa) const {
  return std::max({1.0, pressure_Pa / max_Pa, min_Pa / pressure_Pa});
}

SoftnessLaw PressureLaws::at(double pressure_Pa) const {
  if (pressure_Pa == anchor_pressure_Pa) return anchor;
  return {
      quadratic_at(coefficients_P[0], pressure_Pa), quadratic_at(coefficients_P[1], pressure_Pa),
      quadratic_at(coefficients_P[2], pressure_Pa), quadratic_at(coefficients_P[3], pressure_Pa)};
}

}  // namespace washboard::law
