// The report's onset speed (docs/model.md §3.5): quasi-static maps over the damping and the
// vehicle speed at one sine wavelength, both readings, with a few damping rows again on the
// grid refined by 2.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/sweep.h"
#include "report/facts.h"

namespace washboard::app {

// The map's dampings: config.onset.dampings values, log-spaced over the range of [sweep]'s
// damping axis (5·10³ … 2·10⁵ kg/s when it has none).
std::vector<double> onset_dampings(const Config& config);

// The rows run again on the refined grid: `count` of `rows`, evenly spread, the first and
// the last among them when count >= 2; increasing, each once.
std::vector<std::size_t> onset_refined_rows(std::size_t rows, std::size_t count);

// Throws ConfigError (bad input, before any work) when a map of [onset] or its refined rows
// (the `refined_rows` evenly spread and the quoted one) are over the sweep budget
// (check_sweep_budget).
void check_onset_budget(const Config& config);

// Fills data.onset from config.onset (nothing when it is not enabled). A map that cannot
// run (over the budget, a blow-up) is recorded as failed in its OnsetMap; core::Interrupted
// is thrown.
void stage_onset(report::Facts& data, const Config& config, const SweepRunOptions& options,
                 const std::string& out_dir);

}  // namespace washboard::app
