// The report's test of the phase map's flattened stripes (docs/model.md §3.3): quasi-static
// maps over wavelength at a few low dampings, one per speed and omega0 of [stripes].
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/sweep.h"
#include "report/facts.h"

namespace washboard::app {

// The wavelengths of one map: (1 + step)^k m for every whole k with 0.8 lambda_r <= lambda <=
// (harmonics + 0.4) lambda_r, so that every map's rows lie on one grid.
std::vector<double> stripe_wavelengths(double resonance_m, double step, int harmonics);

// Throws ConfigError (bad input, before any work) when a map of [stripes] is over the
// sweep budget (check_sweep_budget).
void check_stripes_budget(const Config& config);

// Fills data.stripes from config.stripes (nothing when it is not enabled), the height reading.
// A map that cannot run (over the budget, a blow-up) is recorded as failed in its StripeMap;
// core::Interrupted is thrown.
void stage_stripes(report::Facts& data, const Config& config, const SweepRunOptions& options,
                   const std::string& out_dir);

}  // namespace washboard::app
