// The road model's inputs, in SI units, exactly as a configuration states them.
//
// These structs are plain data: the configuration layer (app/config.h) fills them,
// the solvers (sim/solver.h) read them. Defaults are the paper's values.
#pragma once

#include <string>
#include <vector>

namespace washboard::sim {

// The vehicle as the paper's effective spring (section III.A).
struct Vehicle {
  double mass_kg = 1000.0;
  double speed_m_s = 10.0;
  double contact_area_m2 = 0.16;  // four 20 cm x 20 cm tyre patches
  double omega0_rad_s = 100.0;
};

// What c's first argument means in the road model (docs/model.md §2.4 a): the height H
// itself (the appendix's mu(H_j, P); reproduces the paper) or the settlement H - H0.
enum class SoftnessArgument { kHeight, kSettlement };

struct Road {
  double initial_amplitude_m = 0.01;  // h0 in H0(x) = h0 sin(2 pi x / lambda)
  // The loop's length: a whole number of the case's wavelengths (sim/grid.h road_wavelengths);
  // 0: one wavelength, as the paper.
  double length_m = 0;
  SoftnessArgument softness_argument = SoftnessArgument::kHeight;
};

// The vehicle-pressure softness law, paper eq. (2): log10 c [m/(Pa s)] against dH [mm],
//   alpha dH + gamma_a  for dH > dHc,   beta dH + gamma_b  for dH < dHc,
// dHc = (gamma_b - gamma_a) / (alpha - beta). Table 1 by default.
struct SoftnessLaw {
  double alpha_per_mm = 0.0900;
  double beta_per_mm = 3.92;
  double gamma_a = -8.64;
  double gamma_b = 26.7;
};

enum class Method { kMacCormack, kHeunCentral, kQuasiStatic };

// How the grid over one wavelength is chosen (docs/model.md §2.4 f; sim/grid.h):
//   kResonance     at least `cells` per road wavelength and `resonance_cells` per resonance
//                  wavelength 2 pi v / omega0, the shortest length the vehicle responds to
//   kPerWavelength exactly `cells` per road wavelength, as the paper (64)
enum class Grid { kResonance, kPerWavelength };

struct SolverOptions {
  Method method = Method::kMacCormack;
  Grid grid = Grid::kResonance;
  int cells = 64;            // grid cells over one wavelength (>= 8); at least, with kResonance
  int resonance_cells = 64;  // kResonance: cells per resonance wavelength (>= 8)
  double courant = 0.5;      // dt = courant * dx for the explicit schemes, in (0, 1]
  double duration_s = 3600;  // road time simulated
  int outputs = 60;          // K equally spaced output times after t = 0 (>= 2)
  double rtol = 1e-6;        // quasi-static: relative error tolerance of the H integrator
};

struct Case {
  std::string name;
  double wavelength_m = 1.0;
  double damping_kg_s = 2.0e4;
  std::vector<double> snapshots_s;  // times at which H and Z profiles are kept
};

}  // namespace washboard::sim
