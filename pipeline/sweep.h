// The configured [sweep] grid, as phase.csv and phase.json: the report's sweeps, and what
// `washboard sweep` (app/sweep_command.h) writes.
#pragma once

#include <string>
#include <vector>

#include "config/softness.h"
#include "config/config.h"
#include "core/file_cache.h"
#include "sim/sweep.h"

namespace washboard::app {

struct SweepRunOptions {
  int jobs = 0;  // 0: all cores
  bool use_cache = true;
  std::string cache_dir;  // empty: .washboard-cache beside the output directory
  std::uintmax_t cache_limit_bytes = core::kDefaultCacheLimitBytes;  // core::trim_cache
  bool progress = false;                                             // a progress line on stderr
  int rank = 0, ranks = 1;  // MPI: this process computes cells i % ranks == rank
};

// The sweep's cells with their inputs, as sim::run_sweep returns them.
struct SweepOutcome {
  sim::SweepInputs inputs;              // what every cell ran with
  std::vector<std::string> parameters;  // axis names, in axis order
  std::vector<std::vector<double>> axis_values;
  sim::SweepResult result;
  std::vector<ClassSoftness> traffic_softness;  // each configured class's (empty: [vehicle])
};

// Runs the configured sweep (throws core::Interrupted if stopped early).
SweepOutcome compute_sweep(const Config& config, const SweepRunOptions& options,
                           const std::string& out_dir);

// phase.csv: wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,
// half_amplitude_time_s,trend_ratio, then one column per other swept parameter.
std::string phase_csv(const Config& config, const SweepOutcome& sweep);
// phase.json: axes, cells, timings.
std::string phase_json(const Config& config, const SweepOutcome& sweep);

// One sweep of `inputs` in this process or, under MPI (options.ranks > 1), over every rank
// (a collective call), its cells cached as `options` say; `what` names it on the progress
// line and in the message of core::Interrupted, thrown if stopped early.
sim::SweepResult run_sweep_inputs(const sim::SweepInputs& inputs, const SweepRunOptions& options,
                                  const std::string& out_dir, const std::string& what);

}  // namespace washboard::app
