// The report's facts: what was run and measured, as plain structs, before anything is drawn
// or said about it. The figures (figure_data.h), the findings (findings.h), summary.json
// (summary_json.h) and the page (page.h) are each a function of these and nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fit/fit.h"
#include "law/softness_law.h"
#include "report/provenance.h"
#include "sim/parameters.h"
#include "sim/solver.h"
#include "sim/sweep.h"
#include "sim/traffic_clock.h"

namespace washboard::report {

// How one of the report's own runs or checks ended. Only what the configuration asks for
// (its cases with its solver and law; the fit method its softness law comes from) sinks
// the report; any other run or check that fails is recorded, with its message, on the
// page and in summary.json ("status": "ok" or "failed", "message").
struct Outcome {
  bool failed = false;
  std::string message;  // why it failed; empty when it did not
  const char* status() const { return failed ? "failed" : "ok"; }
};

// One road-model run the report shows.
struct CaseRun {
  std::string name;  // the case's name
  std::string law;   // which softness law: "Table 1", "custom", "fit: paper", ...
  sim::SoftnessLaw softness;
  sim::SolverOptions solver;
  sim::Case c;
  sim::CaseResult result;
  bool from_cache = false;
  Outcome outcome;  // a failed run has no result
};

// One of the paper's cases run with one reading of c's argument (docs/model.md §2.4 a),
// beside the phase the paper states for it.
struct ReadingRun {
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  sim::Phase stated = sim::Phase::kCorrugated;
  CaseRun run;
};

// How the linear-theory check (docs/model.md §2.6) was set up: constant softness c (the
// dimensionless mu = c M w0 / S), a small initial amplitude, the MacCormack grid, the damping.
struct LinearDesign {
  double mu = 0, c_m_per_Pa_s = 0, initial_amplitude_m = 0, damping_kg_s = 0;
  int cells = 0;
};

// Linear theory: measured against analytic growth rates, per (lambda, b).
struct LinearCheck {
  double wavelength_m = 0, damping_kg_s = 0, wavenumber = 0;
  double analytic_per_s = 0, maccormack_per_s = 0, quasi_static_per_s = 0;
  Outcome outcome;  // failed: a run failed, its measured rate is NaN
};

// The appendix scheme run on the first case: it must blow up, and when it did.
struct HeunCheck {
  bool blew_up = false;
  std::string message;
  double duration_s = 0;  // how long it was asked to run
  Outcome outcome;        // failed: it could not be run (blowing up is its expected end)
};

// Some of a phase map's cells run again another way (a finer grid, the other solver): the
// evidence that the map's labels hold (docs/model.md §2.4 d).
struct MapCheck {
  std::string what;                  // "the grid refined by 2", "maccormack", ...
  std::vector<std::size_t> cells;    // the map's cells checked (indices, grid order)
  std::vector<sim::SweepCell> runs;  // the check's run of each, in the same order
  Outcome outcome;                   // failed: why (then `runs` is empty)
};

// What a check found: labels that differ, and the largest relative difference of G(T)/G(0).
struct MapCheckSummary {
  std::size_t checked = 0, changed = 0;
  double largest_change = 0;   // |G'(T)/G'(0) / (G(T)/G(0)) - 1|
  std::size_t largest_at = 0;  // the map cell where it is
};
MapCheckSummary summarize(const MapCheck& check, const sim::SweepResult& map);

// One sweep of the phase diagram, with the text of its data files.
struct PhaseMap {
  std::vector<std::string> parameters;  // axis names, in axis order
  std::vector<std::vector<double>> axis_values;
  std::vector<std::string> spacing;  // per axis: "linear", "log" or "values"
  sim::SweepResult result;
  std::string csv, json;  // data/phase*.csv and phase.json, as the sweep command writes them
  sim::Grid grid = sim::Grid::kResonance;  // the grid rule of the map's runs
  std::vector<sim::Phase> paper_grid;      // each cell's phase on the paper's grid (if other)
  Outcome paper_grid_outcome;
  MapCheck refined, solvers;
  // Each cell's label with the checks applied: undetermined where a check disagrees.
  std::vector<sim::Phase> labels;
  // A quasi-static map's: the Γ = b / (2 M ω0) below which quasi-static and MacCormack part
  // by more than the phase rule's tolerance (docs/model.md §2.4 c); 0: no such bound.
  double quasi_static_min_gamma = 0;
};

// The settings the page states, from the configuration.
// The wavelength a rough road selects (docs/model.md §2.8): a loop from ISO 8608 roughness
// at the configured vehicle, then the same road at other speeds; quasi-static, 1 h.
struct WavelengthRun {
  double speed_m_s = 0;
  double lambda_star_m = 0;  // the linear theory's fastest-growing wavelength at this speed
  CaseRun run;               // result.spectra holds the dominant wavelength at each output
  // The dominant wavelength at the end of the run, NaN where the run failed or has none.
  double selected_m() const;
  // rms(T) / rms(0) of the road's relief, NaN where the run failed or kept no spectra.
  double rms_ratio() const;
};
// A measured profile ([profiles]) set beside the model at the speed its traffic drives.
struct MeasuredProfile {
  std::string name;  // the file's name
  double speed_m_s = 0;
  double length_m = 0, spacing_m = 0, rms_m = 0;
  double dominant_m = 0;  // NaN when there is none: then `reason`
  std::string reason;
  double band_min_m = 0, band_max_m = 0;  // wavelengths searched
  std::string iso_class;                  // "A" .. "H", or "" when the profile is too short
};

struct WavelengthSelection {
  sim::Road road;  // random: length, roughness, band, seed
  std::string iso_class;
  WavelengthRun at_speed;  // the configured speed, with snapshots for the space-time figure
  std::vector<WavelengthRun> speeds;
  double field_min_m = 0.3, field_max_m = 0.9;  // field washboards (Mays & Faybishenko 2000)
  // The paper's own field range (§5), from which it chose omega0: lambda at speeds v.
  double paper_field_min_m = 0.5, paper_field_max_m = 1.0;
  double paper_speed_min_m_s = 10, paper_speed_max_m_s = 15;
  std::vector<MeasuredProfile> measured;
  bool ran = false;  // false: the report left it out
  // The run at `speed_m_s` (every measured profile's speed is one of `speeds`); null if none.
  const WavelengthRun* at(double speed_m_s) const;
};

// The rough road over its initial roughness (docs/model.md §2.8): the wavelength
// selection's loop, band and seed at rms levels from smooth to field roughness, at a few
// speeds and in both readings, whether its rms grows or falls.
struct RoughnessRun {
  double rms0_m = 0;  // the level: the realisation is scaled to this rms exactly
  double speed_m_s = 0;
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  int cells = 0;
  std::string refused;  // why the model refuses this road at t = 0; empty when it ran
  CaseRun run;
  double rms_ratio() const;  // rms(T) / rms(0); NaN when refused or failed
};
struct RoughnessScan {
  bool ran = false;
  std::vector<double> rms_levels_m, speeds_m_s;
  std::vector<sim::SoftnessArgument> readings;
  std::vector<RoughnessRun> runs;  // level-major, then speed, then reading
};

// The fit's doubt carried into the road model (docs/model.md §3.2): for one fit method,
// vehicle laws drawn from its uncertainty, each run on the report's cases and on a coarse
// phase map, and the phase of each case and cell counted over them.
struct UncertainCase {
  std::string name;
  double wavelength_m = 0, damping_kg_s = 0;
  sim::Phase point_phase = sim::Phase::kMarginal;  // with the method's estimate itself
  double point_growth_ratio = 0;
  std::vector<double> growth_ratios;  // G(T)/G(0) per sample that ran
  std::array<int, 3> counts{};        // corrugated, flattened, marginal
  int failed = 0;                     // samples whose run failed (blow-up, budget)
  std::string first_failure;
};
struct UncertaintyMethod {
  std::string method;  // the fit method
  int samples = 0;
  Outcome outcome;  // failed: no covariance, too few refits, a failed point-estimate map
  std::vector<UncertainCase> cases;
  std::vector<sim::Phase> point;          // the coarse map with the estimate, cell order
  std::vector<std::array<int, 3>> cells;  // per cell: corrugated, flattened, marginal
  std::vector<int> failed;                // per cell: samples that failed
};
struct Uncertainty {
  bool ran = false;
  std::string source;  // "covariance" | "monte-carlo"
  std::uint64_t seed = 0;
  int samples = 0;
  sim::Method method = sim::Method::kQuasiStatic;
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  std::vector<std::vector<double>> axis_values;  // wavelength_m, damping_kg_s
  std::vector<UncertaintyMethod> methods;
};
// The binomial estimate of a probability from `k` of `n` and its standard error
// sqrt(p (1 - p) / n); NaN for n = 0.
struct Probability {
  double p = 0, se = 0;
};
Probability probability(int k, int n);

// The mixed-traffic example (docs/model.md §2.9): the vehicle with a share of a heavier
// class on the report's cases, per fit method with each class's law at its own pressure.
struct TrafficRun {
  double share = 0;  // the heavy class's
  Outcome outcome;
  sim::Phase phase = sim::Phase::kMarginal;
  double growth_ratio = 0;  // G(T)/G(0)
};
struct TrafficMethod {
  std::string method;
  Outcome outcome;  // failed: the method has no P-laws
  sim::SoftnessLaw car_law, heavy_law;
  double outside_factor = 1;  // of the heavy class's pressure, beyond the fitted loads
  bool extrapolated = false;  // beyond the paper's own factor
  std::vector<std::vector<TrafficRun>> cases;  // [case][share]
};
struct MixedTraffic {
  bool ran = false;
  std::string heavy_name;
  sim::Vehicle heavy;
  double heavy_damping_kg_s = 0;
  double car_pressure_Pa = 0, heavy_pressure_Pa = 0;
  law::PressureRange fitted;  // the fitted loads' pressures (empty: no fit)
  double outside_factor = 1;  // the heavy class's, beyond them (app::fit_extrapolation)
  bool extrapolated = false;  // beyond the paper's own factor
  double paper_factor = 0;    // the paper's own extrapolation, 2.76
  // Beyond far_limit times (app::kFarExtrapolation) the fitted data do not support the law:
  // the report says so in words, as sim and sweep do on stderr.
  double far_limit = 0;
  bool far_extrapolated = false;  // outside_factor > far_limit
  std::vector<double> shares;
  std::vector<std::string> case_names;
  sim::Method method = sim::Method::kQuasiStatic;
  std::vector<TrafficMethod> methods;
};

// The test of the phase map's flattened stripes (docs/model.md §3.3): per speed and omega0,
// a quasi-static map over wavelength (log-spaced) and a few low dampings, with the labels
// its sweep gave (sim::classify), row-major (wavelength slowest).
struct StripeMap {
  double speed_m_s = 0, omega0_rad_s = 0;
  double resonance_m = 0;  // 2 pi v / omega0
  std::vector<double> wavelengths_m, dampings_kg_s;
  std::vector<sim::Phase> labels;  // [row * dampings + column]
  Outcome outcome;                 // failed: why (then no labels)
};
struct Stripes {
  bool ran = false;
  double step = 0;    // each wavelength (1 + step) times the one below
  int harmonics = 0;  // n = 1 .. harmonics are held against the stripes
  std::vector<StripeMap> maps;
};

// The paper's cases at other initial amplitudes and road times (docs/model.md §3.4): one
// quasi-static run per reading, amplitude, case and time T.
struct SensitivityCell {
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  double amplitude_m = 0, duration_s = 0;
  std::string name;  // the paper's case
  double damping_kg_s = 0;
  sim::Phase stated = sim::Phase::kCorrugated;  // the paper's outcome for it
  sim::Phase phase = sim::Phase::kMarginal;
  double growth_ratio = 0;  // G(T)/G(0)
  Outcome outcome;          // failed: its run failed
};
struct Sensitivity {
  bool ran = false;
  std::vector<double> amplitudes_m, durations_s;
  std::vector<SensitivityCell> cells;  // reading slowest, then amplitude, case, time
};

// When the road needs grading (docs/model.md §2.10): the paper's cases in both readings at a
// few speeds, their G(t) read by the traffic clock at a few volumes. The configured speed's
// G(t) is the readings' run's (Facts::readings); the other speeds are quasi-static runs of
// their own on the paper's grid, made as those are.
struct GradingRun {
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  std::string name;  // the paper's case
  double wavelength_m = 0, damping_kg_s = 0;
  sim::Phase stated = sim::Phase::kCorrugated;
  double speed_m_s = 0;
  bool reused = false;  // G(t) from the readings' run; false: a run of this section's
  Outcome outcome;      // failed: its run failed (then t_s is empty)
  std::vector<double> t_s, amplitude_m;  // G(t)
  sim::Phase phase = sim::Phase::kMarginal;
};
struct Grading {
  bool ran = false;
  std::vector<double> volumes;         // vehicles a day, the table's columns
  std::vector<double> figure_volumes;  // the figure's two
  std::vector<double> speeds_m_s;      // increasing; holds the configured speed
  std::vector<GradingRun> runs;        // reading slowest, then case, then speed
  int added_runs = 0;                  // the runs this section made (the others reused)
};
// The onset speed (docs/model.md §3.5): per reading of c's argument a quasi-static map over
// the damping (rows, slowest) and the vehicle speed (columns) at one sine wavelength, with the
// labels its sweep gave (sim::classify), and a few rows again on the grid refined by 2.
struct OnsetMap {
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;
  std::vector<sim::SweepCell> cells;      // [row * speeds + column]
  Outcome outcome;                        // failed: why (then no cells)
  std::vector<std::size_t> refined_rows;  // the rows run again, increasing
  std::vector<sim::SweepCell> refined;    // [k * speeds + column], k indexing refined_rows
  Outcome refined_outcome;
};
struct Onset {
  bool ran = false;
  double wavelength_m = 0;
  std::vector<double> speeds_m_s, dampings_kg_s;
  int refined_by = 2;                 // the check's grid: the map's refined by this
  double quoted_damping_ratio = 0.1;  // the finding quotes the row nearest it
  std::vector<OnsetMap> maps;         // height, then settlement
};

// Tyres that leave the road (docs/model.md §2.12): runs of the characteristics solver, each
// once with the paper's bilateral contact and once with unilateral contact.
struct ContactRun {
  std::string name;  // the paper's case, or "" for a cell of the map's column
  double wavelength_m = 0, damping_kg_s = 0, speed_m_s = 0;
  sim::Phase stated = sim::Phase::kCorrugated;   // the paper's, for its cases
  sim::Phase map_phase = sim::Phase::kMarginal;  // the column's: the map's own label
  std::size_t map_cell = 0;                      // the column's: the cell (grid order)
  CaseRun bilateral, unilateral;                 // result.lifted_fraction at every output
};
struct ContactComparison {
  bool ran = false;
  double duration_s = 0;  // each run's road time
  int cells = 0;          // per wavelength
  int outputs = 0;
  sim::SoftnessArgument reading = sim::SoftnessArgument::kHeight;  // the map's and the runs'
  std::vector<ContactRun> cases;                                   // the paper's two
  std::vector<ContactRun> column;  // the map's column, by increasing map index
  double column_wavelength_m = 0;  // 0: no column (the map has no wavelength and damping axes)
  std::string column_axis;         // the column's other axis: "damping_kg_s" or "speed_m_s"
  std::string column_missing;      // why there is none, when there is none
  double map_duration_s = 0;       // the map's road time, for its labels
};

struct Settings {
  sim::Vehicle vehicle;
  sim::Road road;
  sim::SolverOptions solver;
  sim::Method sweep_method = sim::Method::kQuasiStatic;
  fit::FitOptions fit;
  std::string source_file;  // the configuration file; empty: the built-in defaults
  std::string effective_toml, sha256;
  sim::Traffic traffic;            // the traffic clock's (docs/model.md §2.10)
  double trigger_depth_m = 0.025;  // the grading trigger's depth
};

// The facts: everything the report ran and measured, before anything is drawn or said.
struct Facts {
  Settings settings;
  Provenance provenance;
  std::string data_file;    // empty: the built-in synthetic data
  std::string data_name;    // as the page names the data set
  std::string data_sha256;  // of the bytes fitted
  fit::FitReport fit;
  std::string fit_json;
  std::vector<CaseRun> cases;         // [[case]] with the configured solver and law
  std::vector<CaseRun> cases_quasi;   // the same with quasi-static (agreement)
  std::vector<CaseRun> cases_fitted;  // the same with each fit method's vehicle law
  std::vector<ReadingRun> readings;   // the paper's cases in both readings, quasi-static
  PhaseMap sweep_height, sweep_settlement;
  LinearDesign linear_design;
  std::vector<LinearCheck> linear;
  HeunCheck heun;
  WavelengthSelection wavelength;
  RoughnessScan roughness;
  Uncertainty uncertainty;
  MixedTraffic traffic;
  Stripes stripes;
  Sensitivity sensitivity;
  Grading grading;
  Onset onset;
  ContactComparison contact;
  std::vector<std::pair<std::string, double>> timings;  // stage → seconds
};

// Read off the facts, for the figures, findings and tables alike.
const fit::MethodResult& paper_method(const Facts& d);
const char* reading_name(sim::SoftnessArgument a);  // "height", "settlement"
// Index k = 0..4 of the vehicle parameters alpha, beta, gamma_a, gamma_b, dHc_mm.
const fit::Estimate& param_of(const fit::VehicleEstimate& v, int k);
double truth_of(const law::SoftnessLaw& t, int k);  // k: alpha, beta, gamma_a, gamma_b, dHc
double table1(int k);  // Table 1 of the paper; its dHc where the two lines cross
extern const char* const kVehicleParams[5];  // "α [1/mm]", ...
extern const char* const kVehicleKeys[5];    // "alpha", ...
// "N corrugated, N flattened, N marginal", and ", N undetermined" when there are any; of the
// checked labels (PhaseMap::labels) where there are some, else of the runs.
std::string phase_counts(const PhaseMap& s);
// "64 cells per wavelength" or "at least 64 cells per wavelength and 64 per resonance
// wavelength 2πv/ω0 = 0.628 m", from the settings.
std::string grid_description(const Settings& s);
// "λ = 1.43 m, b = 1.3·10⁴ kg/s": where cell `index` (grid order) of a map lies, each axis
// by its symbol and unit where it has one, else by its parameter's name.
std::string cell_description(const PhaseMap& s, std::size_t index);
// The cells whose label differs between the map's grid and the paper's (-1: not run).
long long paper_grid_changes(const PhaseMap& s);
// The cells whose label differs between the configured phase rule and the other one.
std::size_t rule_changes(const PhaseMap& s);
// The cells (grid order) whose damping is below s.quasi_static_min_gamma for `vehicle`; none
// when the map has no damping axis or no such bound.
std::vector<std::size_t> outside_quasi_static_domain(const PhaseMap& s,
                                                     const sim::Vehicle& vehicle);
// How many of `cells` the check ran.
std::size_t checked_among(const MapCheck& check, const std::vector<std::size_t>& cells);

}  // namespace washboard::report
