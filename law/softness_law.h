// The paper's softness law, eq. (2), as one type for every stage (docs/model.md §1).
//
// The soil's softness c [m/(Pa s)], its settlement rate per unit pressure, is on a log scale two
// straight lines in the settlement dH [mm] (negative: the soil goes down), crossing at δH_c:
//
//   log10 c = alpha dH + gamma_a   for dH > δH_c   (primary consolidation)
//             beta  dH + gamma_b   for dH < δH_c   (secondary consolidation)
//
// Its four parameters depend on the pressure P the soil is loaded with. This header holds
//
//   SoftnessLaw          the law at one pressure (Table 1 by default): δH_c, log10 c;
//   PressureRange        the pressures a law was fitted over, and how far a pressure lies outside;
//   PressureLaws         the law as a function of pressure, from a fit: four quadratic P-laws
//                        anchored at the fit's own vehicle estimate; at(P) is "the law at P";
//   contact_pressure_Pa  the pressure M g / S a vehicle puts on the road (P_v for the paper's).
//
// fit produces PressureLaws (fit::pressure_laws, fit::pressure_laws_from_json, fit/fit.h), sim
// runs a SoftnessLaw (sim::SoftnessLaw is this type), the report states both. The library
// depends on core only; fit, sim and report may all include it.
#pragma once

#include <array>
#include <vector>

namespace washboard::law {

// ---------------------------------------------------------------------------------------------
// The vehicle.

// The paper's vehicle (section III.A): 1000 kg on four 20 cm x 20 cm tyre patches. The
// defaults of sim::Vehicle.
inline constexpr double kPaperVehicleMass_kg = 1000.0;
inline constexpr double kPaperContactArea_m2 = 0.16;

// The static pressure a vehicle of mass `mass_kg` [kg] puts on the road through its contact
// area `contact_area_m2` [m^2], M g / S [Pa] with standard gravity. The one expression for the
// fit's vehicle pressure, each traffic class's and the case files', so that a class at the
// fit's own vehicle pressure compares equal to it bit for bit (PressureLaws::at).
double contact_pressure_Pa(double mass_kg, double contact_area_m2);

// The paper's vehicle pressure P_v, contact_pressure_Pa of the paper's vehicle: 61291.5625 Pa
// (the paper rounds it to 61.3 kPa).
double paper_vehicle_pressure_Pa();

// ---------------------------------------------------------------------------------------------
// The law at one pressure.

// The four parameters of eq. (2) at one pressure. Any finite values are a law (the road model
// and the report take them as they are; the configuration's [softness] table, config/vehicle_road.cpp,
// refuses what is not a number). Default: the paper's Table 1, its vehicle law at P_v.
struct SoftnessLaw {
  // Slope of the primary line, d log10 c / d dH [1/mm]. Default 0.0900.
  double alpha_per_mm = 0.0900;
  // Slope of the secondary line [1/mm]. Default 3.92.
  double beta_per_mm = 3.92;
  // Intercept of the primary line: log10 c at dH = 0, c in m/(Pa s). Default -8.64.
  double gamma_a = -8.64;
  // Intercept of the secondary line, as gamma_a. Default 26.7.
  double gamma_b = 26.7;

  // δH_c [mm], where the two lines meet: (gamma_b - gamma_a) / (alpha - beta); Table 1's is
  // -9.227 (the paper prints -9.23). Parallel lines (alpha == beta) have none: ±inf or NaN.
  double crossover_mm() const;

  // The settlement [mm] above which the primary line holds: δH_c, or -inf when the lines are
  // parallel (the primary line then holds everywhere). The road model's rule (sim).
  double primary_above_mm() const;

  // log10 c at settlement (or, in the height reading, height) `dH_mm` [mm], c in m/(Pa s): on
  // the primary line above primary_above_mm(), on the secondary at and below it.
  double log10_c(double dH_mm) const;

  // The parameters in the order alpha, beta, gamma_a, gamma_b (fit::Param's order).
  std::array<double, 4> parameters() const;
  static SoftnessLaw from_parameters(const std::array<double, 4>& p);

  bool operator==(const SoftnessLaw&) const = default;
};

// ∂δH_c / ∂(alpha, beta, gamma_a, gamma_b) at δH_c = law.crossover_mm(): for the delta method's
// uncertainty of δH_c from the parameters' covariance. Undefined (inf, NaN) for parallel lines.
struct CrossoverGradient {
  double alpha, beta, gamma_a, gamma_b;
};
CrossoverGradient crossover_gradient(const SoftnessLaw& law);

// ---------------------------------------------------------------------------------------------
// The law as a function of pressure.

// A P-law: one parameter as a quadratic in the pressure P [Pa], lowest power first,
// q(P) = q[0] + q[1] P + q[2] P^2.
using Quadratic = std::array<double, 3>;
// q(P), summed in that order (the fit's fit::evaluate gives the same bits).
double quadratic_at(const Quadratic& q, double pressure_Pa);

// The pressures [Pa] a law was fitted over: its loads' smallest and largest. Default: empty
// (0, 0), no fit.
struct PressureRange {
  double min_Pa = 0;
  double max_Pa = 0;

  // The range of `pressures_Pa` (positive); empty for none.
  static PressureRange of(const std::vector<double>& pressures_Pa);
  // No fitted pressure (max_Pa not > 0).
  bool empty() const;
  // How far `pressure_Pa` (> 0) lies outside the range, as a factor >= 1: P / max_Pa above it,
  // min_Pa / P below it, 1 inside (the ends included). The paper's own vehicle lies 2.76 times
  // above its heaviest load. Meaningless for an empty range.
  double outside_factor(double pressure_Pa) const;
};

// A fit's law at any pressure (paper §III.B): each of the four parameters a quadratic P-law
// through the per-load estimates, and the fit's own estimate at its vehicle pressure. Built by
// fit (fit::pressure_laws from a fit method, fit::pressure_laws_from_json from a fit.json),
// evaluated by the report's mixed traffic and by each traffic class of sim and sweep.
struct PressureLaws {
  // The P-laws of alpha [1/mm], beta [1/mm], gamma_a, gamma_b, in that order: the fit's
  // coefficients_P. Default: zero.
  std::array<Quadratic, 4> coefficients_P{};
  // The pressures of the loads the P-laws were fitted to. Default: empty.
  PressureRange fitted;
  // The pressure [Pa] at which the fit stated its own estimate (its vehicle pressure: M g / S
  // of the configuration's [vehicle]), and that estimate. The fit evaluates its P-laws in
  // p = P / 1e4 together with their covariance, which rounds differently from
  // coefficients_P: at() returns the anchor there, so that the law the report's cases run and
  // a traffic class at the same pressure are the same law. Default: 0 and Table 1 (no fit).
  double anchor_pressure_Pa = 0;
  SoftnessLaw anchor;

  // The law at pressure `pressure_Pa` [Pa]: `anchor` at exactly anchor_pressure_Pa, elsewhere
  // the four P-laws (quadratic_at). Extrapolates beyond `fitted` without saying so: how far is
  // fitted.outside_factor(pressure_Pa), and what to say about it the caller's policy.
  SoftnessLaw at(double pressure_Pa) const;
};

}  // namespace washboard::law
