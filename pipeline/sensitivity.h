// The report's sensitivity runs (docs/model.md §3.4): the paper's two cases at the initial
// amplitudes and road times of [sensitivity], in both readings of c's argument.
#pragma once

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// Throws ConfigError (bad input, before any work) when the longest run is over the budget
// (check_sim_budget).
void check_sensitivity_budget(const Config& config);

// Fills data.sensitivity (nothing when it is not enabled): one quasi-static run on the
// paper's grid per reading, amplitude, case and time T, as the readings' runs are made
// (report.cpp) but for the amplitude and T, its outputs at the report's spacing
// solver.duration_s / solver.outputs, labelled by the run's own phase rule. A run that fails
// is recorded in its cell; core::Interrupted is thrown.
void stage_sensitivity(report::Facts& data, const Config& config, const core::FileCache& cache,
                       int jobs);

}  // namespace washboard::app
