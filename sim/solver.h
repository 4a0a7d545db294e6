// The road model of docs/model.md §2: one case in (SI), its time series out (SI).
//
// Four solvers share this interface (SolverOptions::method):
//   maccormack       the full system H, Z, Y; predictor forward, corrector backward differences
//   heun-central     appendix B as printed (Heun, central differences); unstable, and says so
//   quasi-static     Z as the exact periodic steady response to H (FFT), H by adaptive RK
//   characteristics  each vehicle moved one cell a step (dt = dx), its ODE by RK4 on its own;
//                    H by the trapezoid under it (one vehicle; unilateral contact too)
// Internally every solver works in the dimensionless units of appendix A (sim/detail/model.h).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/interrupt.h"
#include "sim/grid.h"
#include "sim/parameters.h"
#include "sim/phase.h"

namespace washboard::sim {

// H and Z over one wavelength at one time; x_m[j] = j * wavelength / cells.
struct Snapshot {
  double t_s = 0;
  std::vector<double> x_m, H_m, Z_m;
};

// The road's one-sided displacement PSD at every output time (ISO 8608 units, the sum of Gd
// over the bins times the bin width is the variance of H - mean H), kept for every road but
// the paper's one-wavelength sine. A mode's amplitude is sqrt(2 Gd dn) (the Nyquist bin:
// sqrt(Gd dn)), so each mode's growth can be read from it.
struct RoadSpectra {
  std::vector<double> n_cycles_per_m;      // the loop's harmonics 1 .. cells / 2
  double bin_cycles_per_m = 0;             // dn = 1 / road length
  std::vector<std::vector<double>> gd_m3;  // [output k = 0 .. K][bin]
  std::vector<double> rms_m;               // of H - mean H, per output
  // The PSD peak between band_min_m and band_max_m (profile::dominant_wavelength), NaN where
  // the spectrum has none (a flat road).
  std::vector<double> dominant_wavelength_m;
  double band_min_m = 0, band_max_m = 0;
  bool empty() const { return gd_m3.empty(); }
};

struct RunStats {
  long long steps = 0;         // accepted time steps
  long long cell_updates = 0;  // cells x steps (x classes for a mixed traffic's maccormack)
  double wall_s = 0;
};

struct CaseResult {
  std::string case_name;
  Method method = Method::kMacCormack;
  std::vector<double> t_s, amplitude_m, mean_height_m;  // t_s[0] = 0, then k*T/K, k = 1..K
  Phase phase = Phase::kMarginal;
  double growth_ratio = 0;            // G(T) / G(0)
  double trend_ratio = 0;             // G(T) / G(t_1): the change the phase rule looks at
  double final_amplitude_m = 0;       // G(T)
  double half_amplitude_time_s = -1;  // first time G < G(0)/2 (solver steps), -1 if never
  // At t = 0 and each output: the fraction of the cells where 1 + H - Z <= 0, the tyre off
  // the road under unilateral contact (docs/model.md §2.11), pulled down by the bilateral
  // spring otherwise. Case files hold it for unilateral runs only.
  std::vector<double> lifted_fraction;
  std::vector<Snapshot> snapshots;  // in the order of Case::snapshots_s
  RoadSpectra spectra;              // empty for the paper's one-wavelength sine
  RunStats stats;
};

// A computation that failed at run time (a blow-up): what() is one line naming the scheme,
// the time [s] and the step.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How much work one run may do, and a way to stop it: the caller's limits, not inputs of the
// model, so a result that is returned never depends on them. 0 means no limit.
struct RunControl {
  const std::atomic<bool>* stop = nullptr;  // polled every few million cell updates at most
  double max_steps = 0;                     // explicit: steps; quasi-static: attempted steps
  double max_cell_updates = 0;              // explicit schemes: cells x steps
  double max_cell_evaluations = 0;          // quasi-static: cells x evaluations of dH/dt
  // When set, the road time reached [s], stored as the run goes (as often as stop is
  // polled), for a progress line: written only, never read by the solver.
  std::atomic<double>* road_time_s = nullptr;
};

// Runs one case. Throws SolverError on a blow-up or when the run would exceed `control`'s
// budget (an explicit scheme says so before its first step; the quasi-static solver when
// it has used the budget up), core::Interrupted when control.stop is set, std::invalid_argument
// for a snapshot time outside [0, duration] or a road that is not whole wavelengths. Ranges of the
// other inputs are the configuration layer's job.
CaseResult run_case(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                    const SolverOptions& options, const Case& c, const RunControl& control = {});

// Runs one case under mixed traffic (docs/model.md §2.9): every class with its own speed,
// damping, softness law and share (summing to 1); c.damping_kg_s is not read. One class is
// run_case's model exactly (the same numbers, bit for bit). The grid resolves the
// shortest resonance wavelength of any class, and an explicit step is the fastest class's
// Courant limit (sim/grid.h envelope_vehicle); H and Z of snapshots are on the first class's
// grid, Z the first class's. Method::kHeunCentral runs one vehicle only
// (std::invalid_argument otherwise); the quasi-static solver hands a stiff mixture over to
// its Rosenbrock and implicit integrators as it does one vehicle.
CaseResult run_traffic(const std::vector<VehicleClass>& traffic, const Road& road,
                       const SolverOptions& options, const Case& c, const RunControl& control = {});

// The road and its loading at t = 0 (sim/cost.h QuasiStaticStart), for the budget.
struct QuasiStaticStart;
QuasiStaticStart quasi_static_start(const std::vector<VehicleClass>& traffic, const Road& road,
                                    const SolverOptions& options, const Case& c);

}  // namespace washboard::sim
