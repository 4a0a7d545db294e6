// The report's roughness scan (docs/model.md §2.8): the wavelength selection's rough road
// from smooth to field roughness, whether its relief grows or flattens.
#pragma once

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// The rms levels the scan starts from [m]: three decades, from far below the paper's 1 cm
// sine (where the linear theory holds) to the roughness of an unpaved road.
inline constexpr double kRoughnessLevels_m[] = {1e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
// Cells per shortest wavelength of the band and per resonance wavelength: a modest grid
// (the wavelength selection's is 64), enough for rms(T)/rms(0) (docs/model.md §2.8).
inline constexpr int kRoughnessCells = 16;

// Fills data.roughness once the wavelength selection has run (nothing otherwise): its road
// scaled to each level, at its slowest, the vehicle's and its fastest speed, in both
// readings, quasi-static. A level the model refuses at t = 0 (check_road_start) is recorded
// with the reason; a run that fails in its CaseRun; core::Interrupted is thrown.
void stage_roughness_scan(report::Facts& data, const Config& config, const core::FileCache& cache,
                          int jobs);

}  // namespace washboard::app
