// `washboard sweep`: the configured [sweep] grid (pipeline/sweep.h) written as phase.csv and
// phase.json, and with [uncertainty] its doubt as phase_uncertainty.csv and .json.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/sweep.h"

namespace washboard::app {

// `washboard sweep`: computes, then writes DIR/phase.csv and DIR/phase.json. With
// options.ranks > 1 (MPI build) a collective call: every rank computes its share, rank 0
// writes the files and returns them, the other ranks write and return nothing.
std::vector<std::string> run_sweep_command(const Config& config, const SweepRunOptions& options,
                                           const std::string& out_dir);

}  // namespace washboard::app
