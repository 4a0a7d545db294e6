// The report's section "When the road needs grading" (docs/model.md §2.10): the paper's two
// cases in both readings at a few speeds, whose G(t) the traffic clock turns into days at a
// few traffic volumes. The clock is a conversion: the configured speed reuses the readings'
// runs; only the other speeds are runs of this stage's, quasi-static on the paper's grid.
#pragma once

#include <vector>

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// The table's traffic volumes [vehicles a day] and the figure's two.
const std::vector<double>& grading_volumes();
const std::vector<double>& grading_figure_volumes();
// The table's speeds [m/s]: 5, 10, 15 and 20, and the configured speed among them.
std::vector<double> grading_speeds(const Config& config);

// Throws ConfigError (bad input, before any work) when the stage's costliest run is over
// the budget (check_sim_budget).
void check_grading_budget(const Config& config);

// Fills data.grading, after the cases stage (it reuses data.readings): one GradingRun per
// reading, paper case and speed. A run of its own that fails is recorded in its row;
// core::Interrupted is thrown.
void stage_grading(report::Facts& data, const Config& config, const core::FileCache& cache,
                   int jobs);

}  // namespace washboard::app
