// The road model in the dimensionless units of appendix A, shared by the three solvers.
//
// Units: time 1/w0, horizontal length v/w0, vertical length g/w0^2. The periodic domain
// [0, L) is the road: one wavelength of the sine, a whole number of them (Road::length_m), or
// a random or measured loop (sim/road_profile.h); N cells at x_j = j dx. Not part of the
// public interface.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim/parameters.h"
#include "sim/run_plan.h"
#include "sim/solver.h"

namespace washboard::sim::detail {

// exp(x) from arithmetic and bit operations only, so that loops calling it vectorise with
// the baseline ISA (glibc's exp is a scalar call without -ffast-math). Relative error
// below 2e-16 on [-708, 709]; outside, clamped (mu underflows to ~1e-308, harmless).
// Always inlined: the AVX2 kernel's translation unit must never leave an out-of-line copy
// that the linker could hand to baseline callers.
[[gnu::always_inline]] inline double fast_exp(double x) {
  x = x < -708.0 ? -708.0 : x;
  x = x > 709.0 ? 709.0 : x;
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer
  const double kd = x * kLog2e + kShifter;
  const double n = kd - kShifter;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2 / 2
  // Taylor to r^12 (remainder below 2e-16 on |r| <= 0.347), in Estrin's form: a Horner
  // chain's latency, not its arithmetic, would bound the short loops over cells.
  const double r2 = r * r;
  const double r4 = r2 * r2;
  const double r8 = r4 * r4;
  const double q0 = 1.0 + r;
  const double q1 = 1.0 / 2 + r * (1.0 / 6);
  const double q2 = 1.0 / 24 + r * (1.0 / 120);
  const double q3 = 1.0 / 720 + r * (1.0 / 5040);
  const double q4 = 1.0 / 40320 + r * (1.0 / 362880);
  const double q5 = 1.0 / 3628800 + r * (1.0 / 39916800);
  const double q6 = 1.0 / 479001600;
  const double s0 = q0 + r2 * q1;
  const double s1 = q2 + r2 * q3;
  const double s2 = q4 + r2 * q5;
  const double p = (s0 + r4 * s1) + r8 * (s2 + r4 * q6);
  // The low bits of kd hold n; shifting them into the exponent field builds 2^n.
  const std::uint64_t bits = (std::bit_cast<std::uint64_t>(kd) + 1023u) << 52;
  return p * std::bit_cast<double>(bits);
}

// mu(a) = exp(A a + B) on either line of paper eq. (2), a the softness argument in
// vertical units (H, or H - H0 for the settlement reading); precomputed once per run.
struct Softness {
  double a_cross = -std::numeric_limits<double>::infinity();  // dHc in vertical units
  double slope_a = 0, offset_a = 0;                           // primary line, a > a_cross
  double slope_b = 0, offset_b = 0;                           // secondary line, a < a_cross

  [[gnu::always_inline]] double mu(double a) const {
    // Both lines computed, then selected: a branch would keep the loop scalar (GCC does not
    // speculate floating-point arithmetic under the default -ftrapping-math).
    const double ea = slope_a * a + offset_a;
    const double eb = slope_b * a + offset_b;
    return fast_exp(a > a_cross ? ea : eb);
  }
};

// One class of a mixed traffic in the first class's units (docs/model.md §2.9): speed u,
// frequency ratio squared r2, damping 2 Gamma = b / (M w0_ref), and its softness rate with
// the share folded into mu: H_t = -sum_i mu_i(a) max(0, 1 + r2_i (H - Z_i)).
struct ClassTerms {
  double u = 1, r2 = 1, two_gamma = 0;
  Softness softness;
};

struct Model {
  // The run's plan (sim/run_plan.h), which the fields below that it names are copied from.
  RunPlan plan;
  // Unit conversions, SI per dimensionless unit.
  double time_unit_s = 0, length_unit_m = 0, height_unit_m = 0;
  int cells = 0;
  double length = 0;  // L, the road: n wavelengths
  double dx = 0;
  double dt_max = 0;  // explicit schemes: the longest step, courant dx / fastest class's u
  double gamma = 0;   // Gamma = b / (2 M w0)
  Softness softness;
  // Contact::kUnilateral (docs/model.md §2.11): spring and damper act only where
  // 1 + H - Z > 0; elsewhere the vehicle's only force is gravity. One vehicle, MacCormack.
  bool unilateral = false;
  // Mixed traffic (two classes or more): every class, the first included; empty for one
  // vehicle, whose terms are gamma and softness above (the solvers' one-vehicle loops are
  // kept as they were, so that one class gives the paper model's numbers bit for bit).
  std::vector<ClassTerms> mixture;
  std::vector<double> H0;              // initial height, N values
  std::vector<double> softness_shift;  // subtracted from H to give c's argument: 0 or H0
  double wavelength_m = 0;
  double road_length_m = 0;
  // Spectra are kept (CaseResult::spectra) for every road but one wavelength of a sine,
  // the dominant wavelength searched between these two [m].
  bool keep_spectra = false;
  double band_min_m = 0, band_max_m = 0;
};

// The model of a traffic (one class or more; c.damping_kg_s is not read, each class has its
// own). Units are the first class's; grid, units and step the plan's (sim::plan_run).
// Throws std::invalid_argument with sim::invalid_reason when the inputs cannot be run.
Model make_model(const std::vector<VehicleClass>& traffic, const Road& road,
                 const SolverOptions& options, const Case& c);
// One vehicle with the case's damping.
inline Model make_model(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                        const SolverOptions& options, const Case& c) {
  return make_model({VehicleClass{"", vehicle, c.damping_kg_s, 1.0, law}}, road, options, c);
}

// The times a solver must land on exactly (dimensionless, increasing, last = duration), and
// the bookkeeping of what to record there. Memory: K samples plus the requested snapshots.
class Recorder {
 public:
  Recorder(const Model& model, const SolverOptions& options, const Case& c);

  const std::vector<double>& event_times() const { return events_; }

  // Called at t = 0 and at each event time, in order, with the N-cell profiles.
  void record(std::size_t event_index, const double* H, const double* Z);
  void record_initial(const double* H, const double* Z);

  // H at a time between events (dimensionless, after the last one watched or recorded),
  // so that the time G fell below half its start is found at the solver's resolution,
  // not only the outputs' (T/K: a minute by default, while a flattening road can lose
  // half its amplitude in seconds). Events are watched by record() already; nothing to
  // watch once the crossing is found.
  void watch(double t, const double* H);
  bool watching() const { return result_.half_amplitude_time_s < 0; }

  CaseResult& result() { return result_; }

 private:
  const Model& model_;
  std::vector<double> events_;
  std::vector<int> event_output_;                  // output index k (1..K) at each event, or 0
  std::vector<std::vector<int>> event_snapshots_;  // snapshot indices at each event
  std::vector<int> initial_snapshots_;             // snapshots requested at t = 0
  CaseResult result_;
  double watched_t_s_ = 0, watched_G_m_ = 0;  // the last state watched

  void sample(int k, const double* H);
  void sample_lifted(int k, const double* H, const double* Z);
  void sample_spectrum(int k, const double* H);
  void snapshot(int s, const double* H, const double* Z);
};

// "<scheme> scheme went unstable at t = X s (step N): <what>"
[[noreturn]] void throw_unstable(const char* scheme, double t_dimensionless, long long step,
                                 const Model& model, const std::string& what);

// Largest |value| over n values, or infinity if any is NaN: one pass for the blow-up check.
inline double max_abs_or_inf(const double* v, int n) {
  double m = 0;
  for (int j = 0; j < n; ++j) {
    const double a = std::fabs(v[j]);
    m = a > m ? a : m;
    if (a != a) return std::numeric_limits<double>::infinity();
  }
  return m;
}

// The explicit schemes look at their state (blow-up, stop request) at least this often, in
// cell updates: a few milliseconds of work, and never less than every 1024 steps.
inline constexpr long long kCellUpdatesPerCheck = 1 << 21;

// Beyond this many vertical units (about 1 km) a state is a blow-up, not a road.
inline constexpr double kAbsurd = 1e6;

// Throws core::Interrupted if control.stop is set; `t_dimensionless` says where the run was.
void check_stop(const RunControl& control, const char* scheme, double t_dimensionless,
                const Model& model);

// The steps an explicit scheme takes through `events` (sim::explicit_steps of the model's
// plan: as run_maccormack and run_heun_central divide them); throws SolverError, before any
// work, when they or their cell updates exceed control's budget.
long long explicit_steps_within_budget(const char* scheme, const std::vector<double>& events,
                                       const Model& model, const RunControl& control);

// A run's result from its recorder: phase (by `rule`), final amplitude and growth ratio added.
CaseResult finish_case(Recorder& recorder, const RunStats& stats, const PhaseRule& rule);

// The solvers: advance from the initial state through every event of the recorder.
void run_maccormack(const Model& model, const SolverOptions& options, const RunControl& control,
                    Recorder& recorder, RunStats& stats);
void run_heun_central(const Model& model, const SolverOptions& options, const RunControl& control,
                      Recorder& recorder, RunStats& stats);
// The quasi-static solver hands a stiff run over to its implicit integrator by itself;
// implicit_from_start uses that one throughout (for the tests that compare the two).
void run_quasi_static(const Model& model, const SolverOptions& options, const RunControl& control,
                      Recorder& recorder, RunStats& stats, bool implicit_from_start = false);

}  // namespace washboard::sim::detail
