#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fit/consolidation_data.h"
#include "law/softness_law.h"

namespace washboard::fit {

// A quadratic in p = P / pressure_scale_Pa, highest power first as docs/model.md §4 lists it:
// q(p) = q[0] p^2 + q[1] p + q[2].
using QuadraticHighFirst = std::array<double, 3>;
double eval_quadratic(const QuadraticHighFirst& q, double p);

// docs/model.md §4 (samples/synthetic.toml), every number with its value there as the default.
// Every field is in the report's cached-fit key when the recipe is the truth (pipeline/fit.cpp).
struct SynthRecipe {
  std::vector<double> masses_kg{0.4, 0.8, 1.6, 3.2, 6.4};
  // JIS A 1217 reading times: 6 s ... 6 h (t = 0, dH = 0 is implied and not written).
  std::vector<double> times_s{6,   9,    15,   30,   60,   90,   120,  180,   300,  420,
                              600, 1200, 1800, 2400, 3600, 5400, 7200, 10800, 21600};
  double specimen_diameter_m = 0.06;
  double specimen_height_m = 0.02;
  double gravity_m_s2 = core::kStandardGravity_m_s2;
  double smooth_min_width_log10c = 0.05;  // width of the smooth minimum, in log10 c
  double pressure_scale_Pa = 1e4;
  QuadraticHighFirst alpha_per_mm{-0.00138472, -0.00634474, 0.18090689};
  QuadraticHighFirst beta_per_mm{-0.10717888, 0.92552408, 2.27365969};
  QuadraticHighFirst gamma_a{0.04881609, -0.37942456, -8.14829985};
  QuadraticHighFirst gamma_b{-1.13017662, 11.24395027, 0.25181568};
  double noise_sigma_mm = 0.002;
  double resolution_mm = 0.001;
  std::uint64_t seed = 20240501;
  double ode_rtol = 1e-10;
  std::string soil = "synthetic (docs/model.md section 4 truth; not a measurement)";
};

// The truth's softness law at `pressure_Pa` [Pa]: the recipe's four quadratics in
// p = P / pressure_scale_Pa (highest power first, eval_quadratic). The recipe is the truth a
// synthetic data set was generated from, not a fitted law (law::PressureLaws): it has no
// fitted range and no anchor, its quadratics are in p, and their arithmetic is the data's.
law::SoftnessLaw truth_at(const SynthRecipe& r, double pressure_Pa);

// Noise-free settlement at the recipe's reading times for one mass (adaptive Dormand–Prince,
// relative tolerance r.ode_rtol).
std::vector<double> truth_settlement_mm(const SynthRecipe& r, double mass_kg);

// The truth readings as a Dataset (source "<synthetic truth>", readings unrounded).
Dataset synthesize_truth(const SynthRecipe& r);

// Truth + Gaussian noise (portable generator: xoshiro256** seeded by splitmix64, Box–Muller;
// core/normal_deviates.h)
// rounded to r.resolution_mm; `seed` overrides r.seed (for Monte Carlo). Throws FitError if a
// noisy reading would be positive (it cannot be with the default recipe: the smallest true
// settlement, 0.4 kg at 6 s, is about 26 sigma below zero).
Dataset synthesize_noisy(const SynthRecipe& r, const Dataset& truth, std::uint64_t seed);

// The whole CSV file, byte-for-byte the same on every machine for the same recipe.
std::string synthesize_csv(const SynthRecipe& r);

}  // namespace washboard::fit
