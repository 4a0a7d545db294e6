#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/consolidation_data.h"
#include "fit/input_error.h"
#include "fit/synthetic.h"

namespace washboard::fit {

inline constexpr const char* kMethodPaper = "paper";
// One fit of every reading of every included load: the settlement ODE
// d(dH)/dt = -c(dH, P) P is integrated with the four quadratic P-laws as the parameters.
inline constexpr const char* kMethodGlobalOde = "global-ode";

struct FitOptions {
  std::vector<double> exclude_masses_kg{0.4};
  int right_points = 10, left_points = 6;
  double vehicle_pressure_Pa = 61291.6;
  int monte_carlo_realisations = 200;
  std::uint64_t monte_carlo_seed = 1;
  std::vector<std::string> methods{kMethodPaper, kMethodGlobalOde};
  // The global fit's smooth-minimum width (log10 c). Fixed, not fitted: the readings barely
  // constrain it, and a free width trades off against the slopes.
  double global_smooth_min_s = 0.05;
  double global_ode_rtol = 1e-9;
};

// The four softness parameters, always in this order.
enum Param { kAlpha = 0, kBeta = 1, kGammaA = 2, kGammaB = 3 };
inline constexpr std::array<const char*, 4> kParamNames{"alpha", "beta", "gamma_a", "gamma_b"};

using Matrix = std::vector<std::vector<double>>;  // row-major, square

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> sigma;  // absent when it cannot be stated (rank deficient, no dof, ...)
};

struct FitStatistics {
  std::string status = "not_run";  // "ok", "not_converged", "rank_deficient", "no_dof", ...
  std::string covariance_scaling;  // "scaled_by_residual_variance" or "stated_errors"
  int points = 0, parameters = 0, iterations = 0;
  double chi2 = std::numeric_limits<double>::quiet_NaN();  // sum of squared (weighted) residuals
  double reduced_chi2 = std::numeric_limits<double>::quiet_NaN();
  double aic = std::numeric_limits<double>::quiet_NaN();
  double bic = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> parameter_names;
  Matrix correlation;  // empty when the covariance is not available
};

struct SoftnessPoint {
  double dH_mid_mm, c_m_per_Pa_s, log10_c;
  int interval;        // 0 is the interval from t = 0 to the first reading
  bool right = false;  // used for alpha, gamma_a
  bool left = false;   // used for beta, gamma_b
};

struct LineFit {  // log10 c = slope dH + intercept
  double slope = std::numeric_limits<double>::quiet_NaN();
  double intercept = std::numeric_limits<double>::quiet_NaN();
  std::optional<std::array<double, 4>> covariance;  // row-major 2x2 (slope, intercept)
  double dH_min_mm = 0, dH_max_mm = 0;              // the span of the points used
  FitStatistics statistics;
};

struct LoadResult {
  double mass_kg = 0, pressure_Pa = 0;
  bool excluded = false;
  int first_line = 0;
  std::vector<Reading> readings;
  std::vector<SoftnessPoint> points;
  int dropped = 0;                          // intervals that did not settle
  LineFit right, left;                      // paper method only
  std::vector<double> model_settlement_mm;  // global-ode only: the fitted curve at the readings
  Estimate alpha, beta, gamma_a, gamma_b, dHc_mm;
};

struct PressureLaw {
  std::string parameter;
  double pressure_scale_Pa = 1e4;
  std::array<double, 3> coefficients_P{};  // lowest power first, P in Pa
  std::array<double, 3> coefficients_p{};  // lowest power first, p = P / pressure_scale_Pa
  std::optional<Matrix> covariance_P, covariance_p;
  std::vector<double> masses_kg;  // the loads it was fitted to
  FitStatistics statistics;
};

struct VehicleEstimate {
  double pressure_Pa = 0;
  Estimate alpha, beta, gamma_a, gamma_b, dHc_mm;
  std::optional<Matrix> covariance;  // 4x4 of alpha, beta, gamma_a, gamma_b
};

struct MonteCarloSummary {
  int realisations = 0, failed = 0;
  std::uint64_t seed = 0;
  std::array<double, 5> mean{}, sigma{};  // alpha, beta, gamma_a, gamma_b, dHc_mm
  // Half the 15.9 %-84.1 % range: equals sigma for a Gaussian spread, but is not ruled by the
  // few realisations where alpha - beta nearly vanishes and dHc flies off.
  std::array<double, 5> sigma_robust{};
  double wall_s = 0;
};

struct MethodResult {
  std::string name, description;
  std::string status = "ok";  // "ok" or what failed
  std::vector<LoadResult> loads;
  std::vector<PressureLaw> plaws;  // alpha, beta, gamma_a, gamma_b
  VehicleEstimate vehicle;
  FitStatistics statistics;
  std::optional<MonteCarloSummary> monte_carlo;
  double wall_s = 0;
};

struct TruthSummary {
  struct LoadTruth {
    double mass_kg, pressure_Pa;
    TruthParameters parameters;
  };
  std::vector<LoadTruth> loads;
  TruthParameters vehicle{};
  double vehicle_pressure_Pa = 0;
  std::uint64_t seed = 0;
};

struct FitReport {
  std::string source;
  bool synthetic = false;
  std::map<std::string, std::string> metadata;
  double specimen_diameter_m = 0.06, specimen_height_m = 0.02;
  FitOptions options;
  std::vector<MethodResult> methods;  // in options.methods order; "paper" first
  std::optional<TruthSummary> truth;

  const MethodResult& method(const std::string& name) const;  // throws std::out_of_range
};

// Softness points of one load (MODEL.md section 1); `dropped` counts intervals without settlement.
std::vector<SoftnessPoint> softness_points(const Load& load, int* dropped);

// Throws InputError for data the methods cannot use (too few loads or points), FitError for a
// failed computation. truth_recipe (nullable) enables the truth columns and the Monte Carlo.
FitReport fit_consolidation(const Dataset& data, const FitOptions& options,
                            const SynthRecipe* truth_recipe);

nlohmann::json to_json(const FitReport& report);

// A method's vehicle law from a fit.json, for the simulation's softness law.
struct VehicleLaw {
  double alpha_per_mm, beta_per_mm, gamma_a, gamma_b;
};
VehicleLaw vehicle_law_from_json(const nlohmann::json& fit_json, const std::string& method,
                                 const std::string& source_name = "fit.json");

}  // namespace washboard::fit
