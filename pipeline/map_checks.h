// The report's checks of its phase maps (docs/model.md §2.4 d): some cells run again on the
// grid refined by 2 and with the other solver, the whole map on the paper's grid, and each
// cell's label with the checks applied.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/sweep.h"
#include "report/facts.h"

namespace washboard::app {

// Every k-th index of 0..n-1 and the last: the refinement check's subgrid along one axis.
std::vector<std::size_t> every_nth_index(std::size_t n, int k);
// min(p, n) indices centred in 0..n-1 (the middles of p equal parts): the solver check's.
std::vector<std::size_t> centred_indices(std::size_t n, int p);

// The Γ = b / (2 M ω0) below which the quasi-static solver and MacCormack part by more than the
// paper rule's tolerance in G(T) − G(0) on the default map (docs/model.md §2.4 c, measured at
// λ = 0.63, 1.28 and 2 m over 1 h): a quasi-static map's cells below it are outside its domain.
inline constexpr double kQuasiStaticMinGamma = 0.1;

// Whether a map's axes are wavelength_m then damping_kg_s (the default map's).
bool is_wavelength_damping(const std::vector<std::string>& parameters);
// The cells of the low-damping solver check (per axis: {row}, {columns}): the row nearest
// the resonance's second harmonic 2 x 2 pi v / omega0 (a stripe of the map, docs/model.md
// §2.4 d) at its `sweep.solver_check_low_damping` lowest dampings; none for another map.
std::vector<std::vector<std::size_t>> low_damping_picks(
    const std::vector<std::string>& parameters, const std::vector<std::vector<double>>& values,
    const Config& config);
// The cases the report's other-solver check runs per map (the centred points and the
// low-damping cells; none but a λ–b map's), for the budget before any work.
std::vector<sim::Case> solver_check_cases(const Config& config);

// Fills map.refined, map.solvers (the centred points and the low-damping cells), map.paper_grid
// and map.labels; `config` is the map's own
// (its reading). A check that cannot run (over the budget, a blow-up) is recorded as failed
// in its MapCheck, not thrown; core::Interrupted is.
void check_phase_map(report::PhaseMap& map, const Config& config, const SweepRunOptions& options,
                     const std::string& out_dir);

}  // namespace washboard::app
