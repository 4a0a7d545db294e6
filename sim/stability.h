// The stability of the MacCormack scheme on a case's grid (von Neumann analysis): a run
// above its Courant limit blows up, so the configuration refuses it before it starts.
#pragma once

#include "sim/parameters.h"

namespace washboard::sim {

// The largest Courant number at which MacCormack is stable on this case's grid: von Neumann
// analysis of the (Z, Y) system (the H equation changes slowly), over the grid's modes, to
// 1e-12. Measured: fig9 (b = 2e4) runs 1 h at 0.84 and blows up at 0.845, limit 0.8426;
// fig10 (b = 1e5) 0.93 and 0.94, limit 0.9350. 1 when every Courant number up to 1 is.
// `cells` over a periodic road of `length_m` (one wavelength, or a whole number of them).
double maccormack_courant_limit(const Vehicle& vehicle, int cells, double length_m,
                                double damping_kg_s);

}  // namespace washboard::sim
