// The report's wavelength selection (docs/model.md §2.8): which wavelength a rough road
// selects under the configured vehicle, and how it moves with speed.
#pragma once

#include "app/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// Fills data.wavelength from config.wavelength_selection (nothing when it is not enabled).
// A run that fails is recorded in its CaseRun; core::Interrupted is thrown.
void stage_wavelength_selection(report::Facts& data, const Config& config,
                                const core::FileCache& cache, int jobs);

}  // namespace washboard::app
