// The stages composed: what each subcommand of `washboard` does, as library calls.
//
// Each function computes everything first and writes its outputs only when all of it
// succeeded, so that a failure leaves no partial output. Failures are exceptions:
// ConfigError and fit::InputError (bad input, exit 2); sim::SolverError, fit::FitError
// and core::OutputError (failed computation or output, exit 1).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config.h"
#include "fit/fit.h"
#include "sim/parameters.h"
#include "sim/sweep.h"

namespace washboard::app {

// The vehicle softness law the configuration asks for: Table 1, custom lines, or a
// method's vehicle law read from a fit.json.
sim::SoftnessLaw vehicle_softness(const Config& config);

// Refuses (ConfigError) snapshot times out of order or repeated, and a snapshot time after
// the end of the run. Checked here, not when the configuration is read, because a --set may
// shorten the run for a command (a sweep) that takes no snapshots.
void check_snapshot_times(const Config& config, const sim::Case& c);

// The cell and stage cache beside an output directory: DIR/../.washboard-cache.
std::string default_cache_dir(const std::string& out_dir);

// `washboard sim`: runs `case_names` (all cases when empty) on up to `jobs` threads (0: all
// cores) and writes DIR/<case>.json. Returns the files written.
std::vector<std::string> run_sim(const Config& config, const std::vector<std::string>& case_names,
                                 const std::string& out_dir, int jobs = 0);

// The consolidation data to fit, as bytes: `data_file` (read once, with the CSV size
// limit), or the built-in synthetic data set when it is empty. Throws fit::InputError.
std::string consolidation_text(const std::string& data_file);
// Those bytes parsed, named `data_file` or kBuiltinDataName in messages.
fit::Dataset parse_consolidation_data(const std::string& text, const std::string& data_file);

// The fit stage on parsed data.
fit::FitReport compute_fit(const Config& config, const fit::Dataset& data);

// The fit stage on `data_file` (empty: the built-in data) with the configuration's [fit]
// options, the vehicle
// pressure M g / S of [vehicle], and, when the data say they are synthetic with the seed
// of [fit].synth_recipe, that recipe as the truth (Monte-Carlo re-fit, truth columns).
fit::FitReport compute_fit(const Config& config, const std::string& data_file);

// `washboard fit`: writes DIR/fit.json (whole, or not at all).
std::string run_fit_command(const Config& config, const std::string& data_file,
                            const std::string& out_dir);

// `washboard synth`: the recipe's data set, written to `out_csv` ("-": standard output;
// the recipe file itself is refused).
void run_synth_command(const std::string& recipe_file, const std::string& out_csv);

struct SweepRunOptions {
  int jobs = 0;  // 0: all cores
  bool use_cache = true;
  std::string cache_dir;    // empty: .washboard-cache beside the output directory
  bool progress = false;    // a progress line on stderr
  int rank = 0, ranks = 1;  // MPI: this process computes cells i % ranks == rank
};

// The sweep's cells with their inputs, as sim::run_sweep returns them.
struct SweepOutcome {
  std::vector<std::string> parameters;  // axis names, in axis order
  std::vector<std::vector<double>> axis_values;
  sim::SweepResult result;
};

// Runs the configured sweep (throws core::Interrupted if stopped early).
SweepOutcome compute_sweep(const Config& config, const SweepRunOptions& options,
                           const std::string& out_dir);

// phase.csv: wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,
// half_amplitude_time_s, then one column per other swept parameter.
std::string phase_csv(const Config& config, const SweepOutcome& sweep);
// phase.json: axes, cells, timings.
std::string phase_json(const Config& config, const SweepOutcome& sweep);

// `washboard sweep`: computes, then writes DIR/phase.csv and DIR/phase.json. With
// options.ranks > 1 (MPI build) a collective call: every rank computes its share, rank 0
// writes the files and returns them, the other ranks write and return nothing.
std::vector<std::string> run_sweep_command(const Config& config, const SweepRunOptions& options,
                                           const std::string& out_dir);

}  // namespace washboard::app
