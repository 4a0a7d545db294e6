// The road model's inputs, in SI units, exactly as a configuration states them.
//
// These structs are plain data: the configuration layer (app/config.h) fills them,
// the solvers (sim/solver.h) read them. Defaults are the paper's values.
#pragma once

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

// The vehicle as the paper's effective spring (section III.A).
struct Vehicle {
  double mass_kg = law::kPaperVehicleMass_kg;
  double speed_m_s = 10.0;
  double contact_area_m2 = law::kPaperContactArea_m2;  // four 20 cm x 20 cm tyre patches
  double omega0_rad_s = 100.0;
  Contact contact = Contact::kBilateral;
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

struct Road {
  double initial_amplitude_m = 0.01;  // h0 in H0(x) = h0 sin(2 pi x / lambda)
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

struct SolverOptions {
  Method method = Method::kMacCormack;
  Grid grid = Grid::kResonance;
  int cells = 64;            // grid cells over one wavelength (>= 8); at least, with kResonance
  int resonance_cells = 64;  // kResonance: cells per resonance wavelength (>= 8)
  double courant = 0.5;      // dt = courant * dx for maccormack and heun-central, in (0, 1]
                             // (characteristics: dt = dx always, not read)
  double duration_s = 3600;  // road time simulated
  int outputs = 60;          // K equally spaced output times after t = 0 (>= 2)
  double rtol = 1e-6;        // quasi-static: relative error tolerance of the H integrator
  PhaseRule phase_rule;      // how a run's G(t) is labelled ([phase] rule)
};

// One class of vehicles in mixed traffic (docs/model.md §2.9): a vehicle, its damping, its
// own softness law (the road's c at the class's pressure M g / S), and its share, the
// fraction of the road's loading time it has (the shares of a traffic sum to 1). The road
// settles under the sum, H_t = -sum_i share_i c_i(H) P_i F_i; each class has its own
// vertical state travelling at its own speed. One class of share 1 is the paper's model.
struct VehicleClass {
  std::string name;
  Vehicle vehicle;
  double damping_kg_s = 2.0e4;
  double share = 1.0;
  SoftnessLaw law;
};

struct Case {
  std::string name;
  double wavelength_m = 1.0;
  double damping_kg_s = 2.0e4;
  std::vector<double> snapshots_s;  // times at which H and Z profiles are kept
};

}  // namespace washboard::sim
