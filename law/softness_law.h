// The paper's softness law, eq. (2), in the pieces every stage shares: where its two lines
// cross (δH_c), how that moves with the four parameters, and the vehicle pressure P_v = M g / S
// it is evaluated at. Header only, below fit and sim (both include it; neither includes the
// other), above core (standard gravity). docs/model.md §1.
//
//   log10 c = alpha dH + gamma_a  for dH > dHc,   beta dH + gamma_b  for dH < dHc  (dH in mm)
#pragma once

#include "core/physical_constants.h"

namespace washboard::law {

// The paper's vehicle (section III.A): 1000 kg on four 20 cm x 20 cm tyre patches.
inline constexpr double kPaperVehicleMass_kg = 1000.0;
inline constexpr double kPaperContactArea_m2 = 0.16;

// The static pressure a vehicle puts on the road, M g / S [Pa]: the one expression for the
// fit's vehicle pressure, each traffic class's and the case files', so that a class at the
// fit's own vehicle pressure compares equal to it bit for bit (fit::PressureLaws::at).
inline double contact_pressure_Pa(double mass_kg, double contact_area_m2) {
  return mass_kg * core::kStandardGravity_m_s2 / contact_area_m2;
}

// The paper's vehicle pressure, 61291.5625 Pa (the paper rounds it to 61.3 kPa).
inline double paper_vehicle_pressure_Pa() {
  return contact_pressure_Pa(kPaperVehicleMass_kg, kPaperContactArea_m2);
}

// δH_c [mm], where the two lines meet: (gamma_b - gamma_a) / (alpha - beta). Parallel lines
// (alpha = beta) have none: ±inf or NaN, for the caller to refuse or skip.
inline double crossover_mm(double alpha_per_mm, double beta_per_mm, double gamma_a,
                           double gamma_b) {
  return (gamma_b - gamma_a) / (alpha_per_mm - beta_per_mm);
}

// ∂δH_c / ∂(alpha, beta, gamma_a, gamma_b) at δH_c = dHc_mm: for the delta method.
struct CrossoverGradient {
  double alpha, beta, gamma_a, gamma_b;
};
inline CrossoverGradient crossover_gradient(double alpha_per_mm, double beta_per_mm,
                                            double dHc_mm) {
  const double den = alpha_per_mm - beta_per_mm;
  return {-dHc_mm / den, dHc_mm / den, -1 / den, 1 / den};
}

}  // namespace washboard::law
