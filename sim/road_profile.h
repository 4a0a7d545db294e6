// The road's initial profile when it is not the paper's sine: random roughness or a measured
// profile, as a sum of the loop's harmonics (docs/model.md §2.7).
//
// Both are held as the cosine and sine coefficients of the harmonics m = m_lo .. m_hi of a
// loop of length L (spatial frequency n = m / L inside the road's band), and put on the
// solver's grid by one inverse FFT: the grid holds exactly the band, whatever the spacing
// of the measured profile, with no aliasing and no interpolation.
#pragma once

#include <vector>

#include "sim/grid.h"
#include "sim/parameters.h"

namespace washboard::sim {

// H(x) = sum over m of cos_m[i] cos(2 pi m x / L) + sin_m[i] sin(2 pi m x / L), m = first + i.
struct RoadModes {
  double length_m = 0;
  int first = 1;  // the lowest harmonic
  std::vector<double> cos_m, sin_m;
};

// Random roughness of road.roughness over road.length_m, seeded (sim/parameters.h Roughness).
// Throws std::invalid_argument when the band holds no harmonic of the loop.
RoadModes random_road_modes(const Road& road);

// The measured profile's harmonics inside the band: the DFT of its heights (an open stretch's
// less the line from its first point to its last, so that the loop's seam has no step); throws
// std::invalid_argument when the band reaches above the profile's Nyquist frequency 1 / (2 spacing)
// or holds no harmonic.
RoadModes measured_road_modes(const Road& road);

// The modes of a non-sine road (random or measured); the road's initial must not be kSine.
RoadModes road_modes(const Road& road);

// H at x_j = j L / cells, j = 0 .. cells - 1; cells must exceed twice the highest harmonic.
std::vector<double> road_heights(const RoadModes& modes, int cells);

}  // namespace washboard::sim
