// The run configuration: TOML in, validated plain structs out.
//
// A configuration starts from built-in defaults (the paper's values and cases, spelled out
// in samples/paper.toml), then a file (--config), then each --set KEY=VALUE in order.
// Every key is checked: unknown keys are refused with the nearest valid key suggested,
// values of the wrong type or outside their range are refused, and the error names the
// file and line (or the --set argument) it came from. Nothing is clamped.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "fit/synthetic.h"
#include "sim/grid.h"
#include "sim/parameters.h"
#include "sim/sweep_parameters.h"
#include "sim/traffic_clock.h"

namespace washboard::app {

// Bad configuration: the program prints "washboard: error: <what()>" and exits with 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the vehicle softness law comes from.
enum class SoftnessSource { kTable1, kFit, kCustom };

struct SoftnessConfig {
  SoftnessSource source = SoftnessSource::kTable1;
  sim::SoftnessLaw custom;           // used when source = custom (defaults: Table 1)
  std::string fit_file;              // fit.json to read when source = fit (sim, sweep); absolute
  std::string fit_method = "paper";  // which method's vehicle law to take from a fit
};

struct SweepConfig {
  std::vector<sim::SweepAxis> axes;  // the grid is their product, first axis slowest
  std::vector<std::string> spacing;  // per axis: "linear", "log" or "values" (as the page says)
  sim::Method method = sim::Method::kQuasiStatic;
  // The report's convergence checks of its phase maps (docs/model.md §2.4 d): every
  // `refine_every`-th point of each axis (and the last) again on the grid refined by 2, and
  // `solver_check_points` points per axis (centred in the grid) again with maccormack.
  int refine_every = 4;
  int solver_check_points = 1;
  // And the `solver_check_low_damping` lowest dampings of the row nearest the resonance's
  // second harmonic 2 x 2 pi v / omega0 (a λ–b map only), where the quasi-static solver is
  // least trusted (docs/model.md §2.4 c): again with maccormack.
  int solver_check_low_damping = 2;
};

// What the report fits when no fit.data is given: the data set the built-in recipe makes,
// generated in memory (the same bytes as samples/consolidation_synthetic.csv), so that the
// default job runs from any directory.
inline constexpr const char* kBuiltinDataName = "built-in synthetic data";

struct FitConfig {
  std::string data_file;  // consolidation CSV; absolute; empty: the built-in synthetic data
  // methods, exclude_masses_kg, right_points, left_points, monte_carlo_realisations and
  // monte_carlo_seed as [fit] sets them; the vehicle pressure is set from [vehicle] when the
  // fit runs. Their defaults are fit::FitOptions' (a test checks the built-in TOML agrees).
  fit::FitOptions options;
  // The recipe synthetic data came from (Monte-Carlo re-fit, truth columns); empty: the
  // built-in recipe, which samples/synthetic.toml spells out.
  std::string synth_recipe_file;
};

// How figures are drawn; not in the built-in defaults, so that a configuration without a
// [render] table keeps its SHA-256.
struct RenderConfig {
  std::string backend = "auto";  // GL backend: "auto", "osmesa" or "egl"
};

// The report's wavelength selection (docs/model.md §2.8): a loop from ISO 8608 roughness,
// run quasi-static over solver.duration_s with the configuration's vehicle law, reading and
// grid and its first case's damping, at the vehicle's speed and at each of `speeds_m_s`.
// Not in the built-in defaults, so that a configuration without the table keeps its SHA-256.
struct WavelengthSelectionConfig {
  bool enabled = true;
  double length_m = 20.0;       // the loop; harmonics 1 / length apart
  std::string iso_class = "D";  // A .. H: an unpaved road (docs/model.md §2.8)
  double n_min_cycles_per_m = 0.2, n_max_cycles_per_m = 5.0;  // wavelengths 0.2 .. 5 m
  std::uint64_t seed = 1;
  std::vector<double> speeds_m_s = {4, 6, 8, 10, 12, 14, 16, 18, 20};  // 14 .. 72 km/h
  int snapshots = 31;  // profiles kept at the vehicle's speed, for the space-time figure
};

// The report's test of the phase map's flattened stripes (docs/model.md §3.3): for every
// speed and omega0, a quasi-static map over the wavelength (log-spaced by `step`, from 0.8
// to harmonics + 0.4 resonance wavelengths 2 pi v / omega0) and the low `dampings_kg_s`,
// each stripe located and held against n 2 pi v / omega0. Not in the built-in defaults.
struct StripesConfig {
  bool enabled = true;
  std::vector<double> speeds_m_s = {8, 10, 12};
  std::vector<double> omega0s_rad_s = {80, 100, 125};
  std::vector<double> dampings_kg_s = {5e3, 1e4};
  double step = 0.03;  // relative: each wavelength 1.03 times the one below
  int harmonics = 3;   // n = 1 .. harmonics
};

// The paper's two cases at other initial amplitudes and road times (docs/model.md §3.4),
// both readings, quasi-static on the paper's grid. Not in the built-in defaults.
struct SensitivityConfig {
  bool enabled = true;
  std::vector<double> amplitudes_m = {1e-3, 3e-3, 1e-2};  // h0
  std::vector<double> durations_s = {1800, 3600, 7200};   // T, increasing
};

// The report's onset speed (docs/model.md §3.5): a quasi-static map over the vehicle speed
// (`speeds` values, linear) and the damping (`dampings` values, log, over the range of
// [sweep]'s damping axis, else 5·10³ … 2·10⁵ kg/s) at one sine wavelength, both readings;
// per damping row the lowest and highest speed at which the road corrugates. `refined_rows`
// rows (evenly spread, the lowest and the highest among them) and the row nearest
// `damping_ratio` (the one the finding quotes) run again on the grid refined by 2. Not in the
// built-in defaults, so that a configuration without the table keeps its SHA-256.
struct OnsetConfig {
  bool enabled = true;
  double wavelength_m = 1.0;  // the paper's
  double speed_from_m_s = 2.0, speed_to_m_s = 25.0;
  int speeds = 32, dampings = 32;
  int refined_rows = 3;
  double damping_ratio = 0.1;  // ζ = b / (2 M ω0) of the row the finding quotes
};

// The report's tyres that leave the road (docs/model.md §2.12): the paper's two cases and
// `dampings` cells (evenly spread, the first and the last among them) of the phase map's
// column at the λ nearest `wavelength_m`, each run twice on the characteristics solver
// (sim/characteristics.cpp), with bilateral and with unilateral contact: `duration_s` of
// road time on `cells` cells per wavelength, `outputs` outputs. Short and coarse by design
// (its runs are the characteristics' cost): the report states them. Not in the built-in
// defaults, so that a configuration without the table keeps its SHA-256.
struct ContactConfig {
  bool enabled = true;
  double wavelength_m = 1.0;  // the map's column nearest it
  double duration_s = 300;    // road time of each run [s]
  int cells = 64;             // cells per wavelength (the paper's grid)
  int outputs = 60;           // output times after t = 0
  int dampings = 8;           // cells of the column run
};

// Measured road profiles the report sets beside the model's selected wavelength
// ([profiles]; docs/model.md §2.8): each file read as `washboard profile` reads it, with the
// speed of the traffic that drove it. Not in the built-in defaults.
struct ProfilesConfig {
  std::vector<std::string> files;  // absolute
  std::vector<double> speeds_m_s;  // one per file
  std::string x_unit = "m", z_unit = "mm";
  bool periodic = false;  // loop tracks (analysed whole) or open stretches (Welch)
  bool resample = false;  // unevenly spaced files interpolated onto an even grid
};

// The report's doubt (docs/model.md §3.2): `samples` vehicle laws drawn from each fit
// method's uncertainty, and for each the report's cases and a coarse phase map (`points` per
// axis over the range of [sweep]'s wavelength and damping axes, their spacing) with the
// sweep's method and the configured reading. Not in the built-in defaults: a configuration
// without the table keeps its SHA-256, and the report does not run it.
struct UncertaintyConfig {
  bool enabled = false;               // true when the table is given, unless it says false
  int samples = 32;                   // per fit method
  std::string source = "covariance";  // or "monte-carlo" (the fit's refits)
  std::uint64_t seed = 1;
  int points = 16;            // per axis of the coarse map
  bool points_given = false;  // `points` was written (a sweep, which has its own axes, refuses it)
};

// The report's mixed-traffic example (docs/model.md §2.9): the configured vehicle with a
// share of a heavier class, each at its own pressure under each fit method's P-laws, on the
// report's cases, with the sweep's solver. Not in the built-in defaults.
struct MixedTrafficConfig {
  bool enabled = false;  // true when the table is given, unless it says false
  std::string name = "van";
  sim::Vehicle heavy{1600.0, 8.0, 0.22, 80.0};  // mass, speed, contact area, omega0
  double damping_kg_s = 3.0e4;
  std::vector<double> shares = {0.0, 0.1, 0.2, 0.3, 0.5};  // the heavy class's, increasing
};

// The traffic clock ([traffic]; docs/model.md §2.10): how often the road is loaded, for the
// model's time in tyre passes and calendar days, and the grading trigger.
struct TrafficClockConfig {
  sim::Traffic traffic;  // vehicles_per_day, axles_per_vehicle, patch_length_m
  // The corrugation depth (peak to trough, G) at which a road is graded [m], in (0, 1].
  // Default 25 mm: the boundary of low and medium severity in the US Army Corps of
  // Engineers' rating of unsurfaced roads (Eaton, Gerard & Cate 1987; docs/model.md §2.10).
  double trigger_depth_m = 0.025;
};

// One class of mixed traffic as configured ([[vehicle]]; docs/architecture.md §5.2): the
// vehicle, its damping (none: each case's), and its share of the road's loading time. A
// speed distribution is already expanded into classes here (sim/traffic.h). The class's
// softness law is the softness source's at its pressure (config/softness.h traffic_softness).
struct TrafficClass {
  std::string name;
  sim::Vehicle vehicle;
  std::optional<double> damping_kg_s;
  double share = 1.0;
  // Its own volume, vehicles a day ([[vehicle]] vehicles_per_day; docs/model.md §2.10): given
  // by every class or by none. Given, the shares follow from the volumes
  // (sim::shares_from_volumes) and [traffic] vehicles_per_day is their sum; a speed
  // distribution's node has its weight of its class's volume (the vehicles at that speed).
  std::optional<double> vehicles_per_day;
  int entry = -1;  // the [[vehicle]] entry it came from (0-based); -1: the [vehicle] table
  // A node of a speed distribution: the name its class was given ("van" for "van-2"), which
  // a sweep axis names to set the whole class (sim::SweptClass::group); empty otherwise.
  std::string group;
  bool named(const std::string& n) const { return n == name || (!group.empty() && n == group); }
};

struct Config {
  sim::Vehicle vehicle;  // with mixed traffic, the first class's
  sim::Road road;
  SoftnessConfig softness;
  sim::SolverOptions solver;
  std::vector<sim::Case> cases;
  SweepConfig sweep;
  FitConfig fit;
  RenderConfig render;
  WavelengthSelectionConfig wavelength_selection;
  StripesConfig stripes;
  SensitivityConfig sensitivity;
  OnsetConfig onset;
  ContactConfig contact;
  ProfilesConfig profiles;
  UncertaintyConfig uncertainty;
  MixedTrafficConfig mixed_traffic;
  TrafficClockConfig traffic_clock;
  // [[vehicle]] classes, or a [vehicle] whose speed is a distribution; empty for the one
  // [vehicle] of the paper's model. Shares sum to 1 (checked).
  std::vector<TrafficClass> traffic;
  bool has_mixed_traffic() const { return traffic.size() > 1; }

  // What loading did that the user must hear of though it is no error: one line each
  // ("FILE:LINE: ..."), which the commands print as warnings. A speed distribution's nodes at
  // or below 0 m/s, left out (docs/model.md §2.9), are one.
  std::vector<std::string> warnings;

  // Provenance: the file it came from ("" for built-in defaults), its text, the --set
  // arguments applied, and a SHA-256 over the effective configuration.
  std::string source_file;
  std::string source_text;
  std::vector<std::string> overrides;
  std::string effective_toml;
  std::string sha256;

  const sim::Case* find_case(const std::string& name) const;
};

// Loads a configuration: defaults, then `path` (empty: none), then each "KEY=VALUE" of
// `overrides`. Throws ConfigError. Relative paths in a file are relative to that file;
// built-in and --set paths to the current directory.
Config load_config(const std::string& path, const std::vector<std::string>& overrides);

// Throws ConfigError unless road.initial is "sine": the report reproduces the paper's sine
// cases and a sweep maps the sine's wavelength; random and measured roads run with
// `washboard sim`. `what` names the command ("the report", "a sweep").
void require_sine_road(const Config& config, const std::string& what);

// Refuses (ConfigError) snapshot times out of order or repeated, and a snapshot time after
// the end of the run. Checked by the commands that run cases (sim, report), not when the
// configuration is read, because a --set may shorten the run for a command (a sweep) that
// takes no snapshots.
void check_snapshot_times(const Config& config, const sim::Case& c);

// Throws ConfigError for mixed traffic (more than one vehicle class): `what` (the report, a
// sweep) runs one vehicle; mixed traffic runs with `washboard sim`.
void require_one_vehicle(const Config& config, const std::string& what);

// Throws ConfigError for vehicle.contact = "unilateral": `what` (the report) runs the paper's
// bilateral contact (docs/model.md §2.11: its unilateral section is not done).
void require_bilateral_contact(const Config& config, const std::string& what);
// Throws ConfigError for a unilateral sweep whose sweep.method is not maccormack.
void require_sweep_contact(const Config& config);

// The synthetic data set's recipe (docs/model.md §4) from a TOML file with one [synth]
// table (samples/synthetic.toml); empty path: the built-in recipe. Throws ConfigError.
fit::SynthRecipe load_synth_recipe(const std::string& path);

// Every valid dotted key, for suggestions and documentation.
const std::vector<std::string>& valid_keys();

std::optional<sim::Method> parse_method(const std::string& name);

}  // namespace washboard::app
