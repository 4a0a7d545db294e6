#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/interrupt.h"
#include "fit/consolidation_data.h"
#include "fit/input_error.h"
#include "fit/synthetic.h"
#include "law/softness_law.h"

namespace washboard::fit {

inline constexpr const char* kMethodPaper = "paper";
// One fit of every reading of every included load: the settlement ODE
// d(dH)/dt = -c(dH, P) P is integrated with the four quadratic P-laws as the parameters.
inline constexpr const char* kMethodGlobalOde = "global-ode";

// What fit_consolidation() is asked to do. The configuration's [fit] table fills it
// (pipeline/fit.cpp); fit_consolidation() refuses (InputError) a value out of its range.
// A field added here that changes the result belongs in the report's cached-fit key
// (pipeline/fit.cpp, fit_key) and in the codec (fit/report_codec.cpp).
struct FitOptions {
  // Loads left out of the P-laws (kept in fit.json, marked excluded), matched to 1e-9
  // relative. Default: the paper's, the lightest load. At least 3 loads must remain.
  std::vector<double> exclude_masses_kg{0.4};
  // Paper method: the softness points per load through which the right line (alpha,
  // gamma_a; the largest dH) and the left line (beta, gamma_b; the smallest dH) are drawn.
  // Default: the paper's 10 and 6. At least 3 each (a line with a stated uncertainty needs a
  // residual degree of freedom), and a load needs right_points + left_points points.
  int right_points = 10, left_points = 6;
  // The pressure at which the P-laws are evaluated for the road model [Pa]: vehicle mass g /
  // contact area (law::contact_pressure_Pa; the program sets it from [vehicle]). Default: the
  // paper's vehicle, 1000 kg on 0.16 m2, 61291.5625 Pa. Must be > 0.
  double vehicle_pressure_Pa = law::paper_vehicle_pressure_Pa();
  // Monte-Carlo re-fits of noise realisations of the synthetic recipe (only when the truth
  // is known). Default 200; 0 skips the Monte Carlo; must be >= 0.
  int monte_carlo_realisations = 200;
  // Seed of the realisations (any value; realisation r gets a seed mixed from it and r).
  std::uint64_t monte_carlo_seed = 1;
  // Methods to run, from kMethodPaper and kMethodGlobalOde. The paper method always runs
  // (it is global-ode's starting point) and comes first.
  std::vector<std::string> methods{kMethodPaper, kMethodGlobalOde};
  // global-ode: width of the smooth minimum of the two lines, in log10 c (the same law the
  // synthetic truth uses, SynthRecipe::smooth_min_width_log10c). Fixed, not fitted: the readings
  // barely constrain it, and a free width trades off against the slopes. Default 0.05; must be > 0.
  double global_smooth_min_width_log10c = 0.05;
  // global-ode: relative tolerance of the settlement integrator (dimensionless). Default
  // 1e-9; in (0, 1e-3], since a looser one puts integration error into the residuals.
  double global_ode_rtol = 1e-9;
  // Polled between Monte-Carlo realisations and at every solver iteration; when it reads
  // true the fit stops and throws core::Interrupted. Default nullptr: never stopped. The flag is
  // the caller's (core::interrupt_flag(), set by SIGINT/SIGTERM) and must outlive the call.
  const std::atomic<bool>* stop = nullptr;
};

// The four softness parameters, always in this order.
enum Param { kAlpha = 0, kBeta = 1, kGammaA = 2, kGammaB = 3 };
inline constexpr std::array<const char*, 4> kParamNames{"alpha", "beta", "gamma_a", "gamma_b"};

using Matrix = std::vector<std::vector<double>>;  // row-major, square

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> sigma;  // absent when it cannot be stated (rank deficient, no dof, ...)
};

// The statistics of one least-squares fit (a line, a P-law, a whole method). A statistic
// that does not exist (no solution, no residual degree of freedom) is NaN here and null in
// fit.json, never a stand-in number.
struct FitStatistics {
  // "ok"; "not_converged" (Ceres stopped without converging, or no usable solution: see
  // message); "rank_deficient" (converged, but the covariance does not exist: sigmas null);
  // "no_dof" (as many parameters as points); "not_run"; for a method, what failed first.
  std::string status = "not_run";
  // Ceres' termination message (Solver::Summary::message); empty when Ceres did not run.
  std::string message;
  // "scaled_by_residual_variance" (unit weights; covariance times chi2 / (points -
  // parameters)) or "stated_errors" (residuals divided by their sigmas; covariance as is).
  std::string covariance_scaling;
  // Residuals, free parameters, and Ceres iterations (0 when it failed before the first).
  int points = 0, parameters = 0, iterations = 0;
  // Sum of squared residuals, weighted where the errors are stated (unit: that of the
  // residual squared, e.g. mm2 for global-ode; dimensionless with stated errors).
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  // chi2 / (points - parameters); NaN without a residual degree of freedom.
  double reduced_chi2 = std::numeric_limits<double>::quiet_NaN();
  // Akaike and Bayesian information criteria (dimensionless; with unit weights the
  // Gaussian likelihood with sigma profiled out); NaN when chi2 is.
  double aic = std::numeric_limits<double>::quiet_NaN();
  double bic = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> parameter_names;  // in parameter order
  Matrix correlation;  // parameters x parameters; empty when the covariance is not available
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

// The P-law at pressure `pressure_Pa`: its value (law::quadratic_at of coefficients_P) and,
// when the law has a covariance, the delta-method sigma (the law is linear in its coefficients, so
// that sigma is exact for Gaussian coefficients). For drawing a law with its band; the vehicle's
// four laws with their joint covariance are VehicleEstimate.
Estimate evaluate(const PressureLaw& law, double pressure_Pa);

struct VehicleEstimate {
  double pressure_Pa = 0;
  Estimate alpha, beta, gamma_a, gamma_b, dHc_mm;
  std::optional<Matrix> covariance;  // 4x4 of alpha, beta, gamma_a, gamma_b
  // The estimate's values as the law the road model runs with.
  law::SoftnessLaw law() const { return {alpha.value, beta.value, gamma_a.value, gamma_b.value}; }
};

struct MonteCarloSummary {
  int realisations = 0, failed = 0;
  std::uint64_t seed = 0;
  std::array<double, 5> mean{}, sigma{};  // alpha, beta, gamma_a, gamma_b, dHc_mm
  // Half the 15.9 %-84.1 % range: equals sigma for a Gaussian spread, but is not ruled by the
  // few realisations where alpha - beta nearly vanishes and dHc flies off.
  std::array<double, 5> sigma_robust{};
  // Each realisation's vehicle estimates (as mean), in realisation order, those that fitted:
  // the refits a sampled vehicle law can be drawn from (fit/law_samples.h).
  std::vector<std::array<double, 5>> refits;
  double wall_s = 0;
};

struct MethodResult {
  std::string name, description;
  std::string status = "ok";  // "ok" or what failed
  // Why the method gave no usable estimate, one sentence naming the step and Ceres'
  // termination message; empty when it did. (A rank-deficient fit is usable: its sigmas are
  // null.) `washboard fit` exits 1 when a method has a failure.
  std::string failure;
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
    law::SoftnessLaw parameters;  // the recipe's law at the load's pressure (truth_at)
  };
  std::vector<LoadTruth> loads;
  law::SoftnessLaw vehicle;
  double vehicle_pressure_Pa = 0;
  std::uint64_t seed = 0;
};

// Every field is kept by fit/report_codec.h (the report's cached fit): a field added here is
// added there, and to its test's list (tests/fit/test_report_codec.cpp).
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

// Softness points of one load (docs/model.md §1.2); `dropped` counts intervals without settlement.
std::vector<SoftnessPoint> softness_points(const Load& load, int* dropped);

// Throws InputError for data the methods cannot use (too few loads or points) or options out
// of range, FitError for a failed computation, core::Interrupted when options.stop was set. A
// method that does not converge is not an exception: its MethodResult says so (failure).
// truth_recipe (nullable) enables the truth columns and the Monte Carlo.
FitReport fit_consolidation(const Dataset& data, const FitOptions& options,
                            const SynthRecipe* truth_recipe);

// Throws FitError naming the first method with a failure and why.
void require_success(const FitReport& report);

nlohmann::json to_json(const FitReport& report);
// fit.json's text: to_json() indented, with each flat array of numbers on one line (a
// per-point column on a line per element would take most of the file).
std::string to_json_text(const FitReport& report);
// That reformatting alone, for any JSON text nlohmann::json::dump(indent) wrote.
std::string compact_number_arrays(const std::string& json_text);

// A method's vehicle law from a fit.json (methods.<method>.vehicle's values), for the
// simulation's softness law. InputError (naming `source_name`) when the method or a value is
// missing or not finite.
law::SoftnessLaw vehicle_law_from_json(const nlohmann::json& fit_json, const std::string& method,
                                       const std::string& source_name = "fit.json");

// A method's vehicle law with its 4 x 4 covariance (alpha, beta, gamma_a, gamma_b) from a
// fit.json, for drawing sampled laws (fit/law_samples.h); the covariance is absent when the
// file has none (null). InputError when the method's law is missing or the matrix malformed.
VehicleEstimate vehicle_estimate_from_json(const nlohmann::json& fit_json,
                                           const std::string& method,
                                           const std::string& source_name = "fit.json");

// A method's softness law at any pressure (law::PressureLaws), for each vehicle at its own
// M g / S (mixed traffic, a sweep's cells): the four P-laws' coefficients_P; the fitted range,
// the pressures of the loads listed in the P-laws' masses_kg (those they were fitted to: an
// excluded load is not, nor one without line-fit uncertainties in the paper method); the
// anchor, the method's vehicle estimate at its vehicle pressure. The one place a method
// becomes a law of pressure: pressure_laws_from_json reads a fit.json's fields into a
// MethodResult and comes here. std::invalid_argument when the method has not 4 P-laws.
law::PressureLaws pressure_laws(const MethodResult& method);
// The same from a fit.json. InputError (naming `source_name`) when the method, a law, the
// vehicle pressure or the fitted loads are missing.
law::PressureLaws pressure_laws_from_json(const nlohmann::json& fit_json, const std::string& method,
                                          const std::string& source_name = "fit.json");

}  // namespace washboard::fit
