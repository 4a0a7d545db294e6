// The report's doubt (docs/model.md §3.2): vehicle laws drawn from each fit method's
// uncertainty ([uncertainty]), each run on the report's cases and on a coarse phase map.
#pragma once

#include <string>
#include <vector>

#include "app/config.h"
#include "app/sweep_command.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// The coarse map's axes: `points` values over the range of [sweep]'s wavelength_m and
// damping_kg_s axes with their spacing (linear or log), wavelength first. ConfigError when
// the sweep is not over those two.
std::vector<sim::SweepAxis> uncertainty_axes(const Config& config);

// Throws ConfigError when the runs [uncertainty] asks for (fit methods x samples x (cells of
// the coarse map + cases)) exceed the sweep budget (app/budget.h).
void check_uncertainty_budget(const Config& config);

// Counts, per case and per cell of `axes`, the phases `laws` give (each law one sample) and
// the phases of `point` (the estimate itself); the runs use the sweep's method and the
// configured reading and grid. A sample whose run fails is counted as failed (a whole
// map's sample fails together); core::Interrupted is thrown.
report::UncertaintyMethod count_phases(const Config& config, const std::string& method,
                                       const sim::SoftnessLaw& point,
                                       const std::vector<sim::SoftnessLaw>& laws,
                                       const std::vector<sim::SweepAxis>& axes,
                                       const core::FileCache& cache, const SweepRunOptions& sweep);

// Fills data.uncertainty when [uncertainty] is enabled: for each fit method that gave an
// estimate, config.uncertainty.samples laws (fit/law_samples.h), counted by count_phases.
// A method that cannot be sampled (no covariance, too few refits) is recorded as failed.
void stage_uncertainty(report::Facts& data, const Config& config, const core::FileCache& cache,
                       const SweepRunOptions& sweep);

// data/phase_uncertainty.csv and .json (docs/architecture.md §6.6).
std::string uncertainty_csv(const report::Uncertainty& u);
std::string uncertainty_json(const report::Uncertainty& u);

}  // namespace washboard::app
