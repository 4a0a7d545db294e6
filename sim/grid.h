// The grid a run uses: how many cells over the road's wavelength (docs/model.md §2.4 f).
//
// What a run must resolve is the shortest length that matters: the road's wavelength, or the
// resonance wavelength 2 pi v / omega0 (0.628 m for the paper's car), near which the road's
// harmonics are amplified most. The paper's 64 cells per road wavelength give a 2 m road only
// 20 cells per resonance wavelength, and the phase labels there change under refinement.
#pragma once

#include <string>
#include <vector>

#include "sim/parameters.h"

namespace washboard::sim {

const char* to_string(Grid grid);  // "resonance" | "per-wavelength"

// 2 pi v / omega0 [m]: the road wavelength the vehicle's spring resonates with.
double resonance_wavelength_m(const Vehicle& vehicle);

// The vehicle a traffic's grid and explicit time step are set by (docs/model.md §2.9): the
// fastest class's speed and the frequency that makes 2 pi v / omega0 the shortest
// resonance wavelength of any class; mass and area the first class's. One class: its own.
Vehicle envelope_vehicle(const std::vector<VehicleClass>& traffic);

// The number of cells over one wavelength of the case: with Grid::kPerWavelength
// `options.cells`; with Grid::kResonance the larger of `options.cells` and
// `options.resonance_cells` x wavelength / resonance wavelength, rounded up to a multiple of
// 8 with no prime factor above 13 (so that G(0) = 2 h0 on the grid, and the FFTs of the
// steady response run at FFTW's speed: 8 x 17 cells took 3x as long as 8 x 18).
int grid_cells(const Vehicle& vehicle, const SolverOptions& options, double wavelength_m);

// How many wavelengths of the case the road holds: 1 for road.length_m = 0, else
// length / wavelength when that is a whole number (to 1e-9 relative), else 0 (the
// configuration refuses such a road: its sine would not close on the loop).
int road_wavelengths(const Road& road, double wavelength_m);

// "road.length_m = 2.5 m is not a whole number (1 to 10^6) of <whose> wavelength 1 m: ...":
// the one wording of that refusal (road_wavelengths 0), for the configuration's cases, a
// sweep's wavelengths and sim's own check (sim/run_plan.h invalid_reason).
std::string road_length_refusal(double length_m, const std::string& whose, double wavelength_m);

// The loop's harmonics m / length inside [n_min, n_max] [cycles/m] (n_min 0: from the
// fundamental): first and last m, last < first when the band holds none.
struct HarmonicRange {
  int first = 1, last = 0;
};
HarmonicRange band_harmonics(double length_m, double n_min_cycles_per_m, double n_max_cycles_per_m);

// Why the band of a random or measured road cannot be, or "" when it can: it must hold at
// least one harmonic of the loop, and a measured profile must resolve it (n_max at most its
// Nyquist frequency 1 / (2 spacing)). One check for the configuration, which refuses with
// this text at the key's line, and for the solvers (std::invalid_argument).
std::string band_refusal(const Road& road);

// The road's grid: its length and its cells, x_j = j length / cells.
//   sine          road_wavelengths x grid_cells, so that the cell size is the one-wavelength
//                 run's (the case's wavelength is the shortest one resolved)
//   random, file  solver.cells per the band's shortest wavelength 1 / road.n_max_cycles_per_m,
//                 and with Grid::kResonance at least solver.resonance_cells per resonance
//                 wavelength, over road.length_m; rounded up as grid_cells rounds
// cells is 0 when the road is not a whole number of the sine's wavelengths (refused).
struct RoadGrid {
  int cells = 0;
  double length_m = 0;
  double cell_m() const { return length_m / cells; }
};
RoadGrid road_grid(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
                   double wavelength_m);

// road_grid(...).cells.
int road_cells(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
               double wavelength_m);

}  // namespace washboard::sim
