// The report's mixed-traffic example (docs/model.md §2.9): the configured vehicle with a
// share of a heavier class ([mixed_traffic]), each at its own pressure under each fit
// method's P-laws, on the report's cases.
#pragma once

#include "config/config.h"
#include "report/facts.h"

namespace washboard::app {

// Fills data.traffic when [mixed_traffic] is enabled (after the fit stage); runs with the
// sweep's solver on `jobs` threads. A run that fails is recorded in its TrafficRun;
// core::Interrupted is thrown.
void stage_mixed_traffic(report::Facts& data, const Config& config, int jobs);

}  // namespace washboard::app
