// The road model's inputs, in SI units, exactly as a configuration states them.
//
// These structs are plain data: the configuration layer (config/config.h) fills them,
// the solvers (sim/solver.h) read them. Defaults are the paper's values.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "law/softness_law.h"
#include "sim/phase.h"

namespace washboard::sim {

// How the tyre holds the road (docs/model.md §2.11): the paper's spring and damper act at
// every point, pulling the vehicle down even where the contact force 1 + H - Z is tensile
// (bilateral); or they act only where that force is compressive, and elsewhere the vehicle
// flies under gravity until it lands (unilateral; MacCormack and characteristics only).
enum class Contact { kBilateral, kUnilateral };
// "bilateral" | "unilateral", as vehicle.contact spells them.
inline const char* to_string(Contact contact) {
  return contact == Contact::kUnilateral ? "unilateral" : "bilateral";
}

// The vehicle as the paper's effective spring (section III.A). Ranges as sim/run_plan.h
// invalid_reason checks them: every number > 0 and finite.
struct Vehicle {
  double mass_kg = law::kPaperVehicleMass_kg;          // M [kg], > 0, the paper's car
  double speed_m_s = 10.0;                             // v [m/s], > 0, default 10
  double contact_area_m2 = law::kPaperContactArea_m2;  // S [m^2], > 0: four 20 x 20 cm patches
  double omega0_rad_s = 100.0;                         // omega0 [rad/s], > 0, default 100
  Contact contact = Contact::kBilateral;               // default bilateral
};

// The static pressure a vehicle puts on the road, M g / S [Pa] (law/softness_law.h: the
// fit's vehicle pressure, each traffic class's and the case files' are this one expression).
inline double contact_pressure_Pa(const Vehicle& v) {
  return law::contact_pressure_Pa(v.mass_kg, v.contact_area_m2);
}

// What c's first argument means in the road model (docs/model.md §2.4 a): the height H
// itself (the appendix's mu(H_j, P); reproduces the paper) or the settlement H - H0.
enum class SoftnessArgument { kHeight, kSettlement };

// The road's initial profile (docs/model.md §2.7): the paper's sine of the case's wavelength,
// random roughness, or a measured profile.
enum class RoadInitial { kSine, kRandom, kFile };
// "sine" | "random" | "file", as road.initial spells them.
inline const char* to_string(RoadInitial initial) {
  return initial == RoadInitial::kRandom ? "random"
         : initial == RoadInitial::kFile ? "file"
                                         : "sine";
}

// Random roughness (RoadInitial::kRandom): a Gaussian profile, the sum of the loop's
// harmonics n = m / length inside the band, each with independent normal cosine and sine
// coefficients of variance Gd(n) dn (dn = 1 / length), drawn from a seeded mt19937_64, so
// that a seed gives the same road on every platform.
struct Roughness {
  enum class Spectrum {
    kPowerLaw,  // Gd(n) = gd_n0_m3 (n / n0)^-waviness, n0 = 0.1 cycles/m (ISO 8608)
    kWhite,     // Gd flat over the band, the realisation scaled to rms_m exactly
  };
  Spectrum spectrum = Spectrum::kPowerLaw;
  double gd_n0_m3 = 16e-6;  // Gd(n0); 16e-6 m^3 is the centre of ISO 8608 class A
  double waviness = 2.0;    // w
  double rms_m = 0;         // kWhite
  std::uint64_t seed = 1;
};

// Ranges as sim/run_plan.h invalid_reason checks them: lengths, rates and the band's top
// > 0, the rest >= 0, all finite; n_min below n_max, the band holding a harmonic of the loop.
struct Road {
  double initial_amplitude_m = 0.01;  // h0 [m] in H0(x) = h0 sin(2 pi x / lambda), >= 0
  // The loop's length: with a sine a whole number of the case's wavelengths
  // (sim/grid.h road_wavelengths), 0 meaning one wavelength, as the paper; with random
  // roughness required; with a measured profile the profile's (points x spacing).
  double length_m = 0;
  SoftnessArgument softness_argument = SoftnessArgument::kHeight;

  RoadInitial initial = RoadInitial::kSine;
  Roughness roughness;  // kRandom
  // kRandom and kFile: the band of spatial frequencies the initial profile holds [cycles/m]
  // (n_min 0: from the loop's fundamental 1 / length_m). Its shortest wavelength sets the
  // grid (sim/grid.h road_grid).
  double n_min_cycles_per_m = 0;
  double n_max_cycles_per_m = 4.0;
  // kFile: the measured heights, evenly spaced; the loop is their length (points x spacing).
  // An open stretch (not periodic) has the line from its first to its last point removed,
  // so that the loop closes without a step; a loop track (periodic) is taken as it is.
  std::vector<double> measured_height_m;
  double measured_spacing_m = 0;
  bool measured_periodic = false;
};

// The softness law the road model runs with, paper eq. (2): log10 c [m/(Pa s)] against dH [mm]
// (or, in the height reading, H), its two lines and their crossover δH_c, Table 1 by default.
// The one type of fit, sim and the report (law/softness_law.h documents its fields).
using SoftnessLaw = law::SoftnessLaw;

enum class Method { kMacCormack, kHeunCentral, kQuasiStatic, kCharacteristics };
// "maccormack" | "heun-central" | "quasi-static" | "characteristics"
const char* to_string(Method method);

// How the grid over one wavelength is chosen (docs/model.md §2.4 f; sim/grid.h):
//   kResonance     at least `cells` per road wavelength and `resonance_cells` per resonance
//                  wavelength 2 pi v / omega0, the shortest length the vehicle responds to
//   kPerWavelength exactly `cells` per road wavelength, as the paper (64)
enum class Grid { kResonance, kPerWavelength };

// The documented range of a number: lo < v (lo_open) or lo <= v, and v < hi (hi_open) or
// v <= hi; finite. One rule for sim's check of its inputs (sim/run_plan.h invalid_reason) and
// for the configuration's check of its keys, which names the file and line.
struct Range {
  double lo = 0;
  bool lo_open = true;
  double hi = HUGE_VAL;
  bool hi_open = true;
};
inline constexpr Range kPositive{0, true};                // (0, inf)
inline constexpr Range kNonNegative{0, false};            // [0, inf)
inline constexpr Range kCourantRange{0, true, 1, false};  // (0, 1]
inline constexpr Range kShareRange{0, false, 1, false};   // [0, 1]
inline constexpr int kMinCells = 8;                       // solver.cells, solver.resonance_cells
inline constexpr int kMinOutputs = 2;                     // solver.outputs
inline constexpr Range kCellsRange{kMinCells, false};
inline constexpr Range kOutputsRange{kMinOutputs, false};

// "KEY must be > 0 (got V)", "KEY must be >= 8 (got V)", "KEY must be in (0, 1] (got V)",
// "KEY must be finite (got V)"; "" when v lies in the range.
std::string range_refusal(const std::string& key, double v, const Range& range);

// The solvers' options. Each field: unit, range, default; sim/run_plan.h invalid_reason
// refuses a value outside its range.
struct SolverOptions {
  Method method = Method::kMacCormack;  // default maccormack
  Grid grid = Grid::kResonance;         // default resonance
  // Grid cells over one wavelength [1], >= kMinCells (8), default 64: exactly (kPerWavelength)
  // or at least (kResonance).
  int cells = 64;
  int resonance_cells = 64;  // kResonance: cells per resonance wavelength [1], >= 8, default 64
  // dt = courant dx for maccormack and heun-central [1], kCourantRange (0, 1], default 0.5;
  // MacCormack's own limit on a grid is lower (sim/stability.h, RunPlan::courant_limit).
  // The characteristics step dt = dx always and do not read it.
  double courant = 0.5;
  double duration_s = 3600;  // road time simulated [s], > 0, default 3600
  int outputs = 60;          // K equally spaced output times after t = 0 [1], >= 2, default 60
  double rtol = 1e-6;        // quasi-static: relative tolerance of the H integrator, > 0, 1e-6
  PhaseRule phase_rule;      // how a run's G(t) is labelled ([phase] rule)
};

// One class of vehicles in mixed traffic (docs/model.md §2.9): a vehicle, its damping, its
// own softness law (the road's c at the class's pressure M g / S), and its share, the
// fraction of the road's loading time it has (the shares of a traffic sum to 1). The road
// settles under the sum, H_t = -sum_i share_i c_i(H) P_i F_i; each class has its own
// vertical state travelling at its own speed. One class of share 1 is the paper's model.
// Ranges: damping_kg_s [kg/s] >= 0 (default 2e4), share [1] in [0, 1] (default 1).
struct VehicleClass {
  std::string name;
  Vehicle vehicle;
  double damping_kg_s = 2.0e4;
  double share = 1.0;
  SoftnessLaw law;
};

struct Case {
  std::string name;
  double wavelength_m = 1.0;        // lambda [m] of the sine, > 0, default 1 (unused otherwise)
  double damping_kg_s = 2.0e4;      // b [kg/s], >= 0, default 2e4
  std::vector<double> snapshots_s;  // times [s] at which H and Z are kept, in [0, duration_s]
};

}  // namespace washboard::sim
