// The report's checks of its phase maps (docs/model.md §2.4 d): some cells run again on the
// grid refined by 2 and with the other solver, the whole map on the paper's grid, and each
// cell's label with the checks applied.
#pragma once

#include <string>
#include <vector>

#include "app/config.h"
#include "app/sweep_command.h"
#include "report/facts.h"

namespace washboard::app {

// Every k-th index of 0..n-1 and the last: the refinement check's subgrid along one axis.
std::vector<std::size_t> every_nth_index(std::size_t n, int k);
// min(p, n) indices centred in 0..n-1 (the middles of p equal parts): the solver check's.
std::vector<std::size_t> centred_indices(std::size_t n, int p);

// Fills map.refined, map.solvers, map.paper_grid and map.labels; `config` is the map's own
// (its reading). A check that cannot run (over the budget, a blow-up) is recorded as failed
// in its MapCheck, not thrown; core::Interrupted is.
void check_phase_map(report::PhaseMap& map, const Config& config, const SweepRunOptions& options,
                     const std::string& out_dir);

}  // namespace washboard::app
