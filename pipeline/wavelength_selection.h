// The report's wavelength selection (docs/model.md §2.8): which wavelength a rough road
// selects under the configured vehicle, and how it moves with speed.
#pragma once

#include <vector>

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// The [profiles] files read and analysed as `washboard profile` does (its default band,
// 0.2 .. 2 m), for the report to check before any run: a bad file throws
// profile::InputError (exit 2), profiles beside a disabled wavelength selection ConfigError.
std::vector<report::MeasuredProfile> measured_profiles(const Config& config);

// Fills data.wavelength from config.wavelength_selection (nothing when it is not enabled),
// with `measured` beside it, each measured profile's speed added to the speeds run. A run
// that fails is recorded in its CaseRun; core::Interrupted is thrown.
void stage_wavelength_selection(report::Facts& data, const Config& config,
                                const core::FileCache& cache, int jobs,
                                std::vector<report::MeasuredProfile> measured = {});

}  // namespace washboard::app
