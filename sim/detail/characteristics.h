// The scheme along the characteristics (docs/model.md §2.11, "Along the characteristics"):
// in the road frame every vehicle moves one cell per step of dt = dx (Courant 1 by
// construction), its ODE integrated on its own by RK4 sub-steps over the road between the two
// cells it crosses, contact switched by the sign of F = 1 + H - Z and each switch located
// inside its sub-step; the road at each cell settles by the trapezoidal rule under the
// vehicles at its two ends. No numerical coupling between the vehicles of neighbouring cells.
// Not part of the public interface; exposed for the tests.
#pragma once

#include <vector>

#include "sim/detail/model.h"

namespace washboard::sim::detail {

// RK4 sub-steps per step (dt = dx): the road's two ends of a cell and the sub-steps' midpoints
// are where the road is evaluated (2 m + 1 points a cell). Chosen by measurement (§2.11).
inline constexpr int kCharacteristicSubsteps = 1;
inline constexpr int kMaxCharacteristicSubsteps = 16;

class CharacteristicsState {
 public:
  // H = Z = H0, Y = 0 (the solvers' start). `substeps` in [1, kMaxCharacteristicSubsteps].
  CharacteristicsState(const Model& m, int substeps = kCharacteristicSubsteps);

  // Every cell's vehicle (N values each), for the tests' hops: replaces Z and Y.
  void set_vehicles(const double* Z, const double* Y);

  // One step, t -> t + dx: every vehicle moves to the next cell, the road settles.
  void step();

  // The N cells after the last step.
  const double* H() const { return &H_[kGhost]; }
  const double* Z() const { return &Z_[1]; }
  const double* Y() const { return &Y_[1]; }
  int cells() const { return n_; }
  double dt() const { return dx_; }

  // H and Z at t_n + theta dx, 0 < theta <= 1, between the last step's two ends (t_n its
  // start): H by the trapezoid's own linear rate, Z linear in time at each cell. Writes N
  // values into each of H_out, Z_out.
  void interpolated(double theta, double* H_out, double* Z_out) const;

  // Largest |H|, |Z|, |Y|, infinity if any is NaN.
  double worst() const;

  // Contact switches located inside a sub-step so far (unilateral only).
  long long switches() const { return switches_; }

 private:
  static constexpr int kGhost = 2;  // H's ghost cells each side (the nodes' slopes)

  void road_points();
  void vehicles();
  void settle();
  void fix_switches(int k);

  const Model& m_;
  int n_;
  int substeps_;
  int points_;  // 2 substeps + 1 along each cell
  double dx_;
  bool unilateral_;
  std::vector<double> H_, Hold_;             // N + 2 kGhost
  std::vector<double> slope_;                // dH/dx at the nodes (N + 2)
  std::vector<double> mu_node_;              // mu(H - shift) at the nodes (N + 2)
  std::vector<double> shift_, shift_slope_;  // the softness shift at the nodes (N + 2)
  std::vector<double> Z_, Y_, Zold_;         // vehicles: N + 1 (ghost [0] = cell N - 1)
  std::vector<double> Zs_, Ys_, Zn_, Yn_;    // a sub-step's start and end (N)
  // Along the cell the vehicle arriving at j crosses (from node j - 1 to node j), at the
  // points s_i = i / (2 substeps): road height, slope, softness rate; [i * N + j].
  std::vector<double> rh_, rhx_, rmu_, rshift_;
  std::vector<double> f0_, f1_;  // the road's rate at each cell, at the step's two ends
  std::vector<double> weights_;  // Hermite weights at the points: 8 a point
  long long switches_ = 0;
};

// Runs the scheme through the recorder's events (as run_maccormack): steps of exactly dx,
// the events between two steps recorded from `interpolated`.
void run_characteristics(const Model& model, const SolverOptions& options,
                         const RunControl& control, Recorder& recorder, RunStats& stats,
                         int substeps = kCharacteristicSubsteps);

}  // namespace washboard::sim::detail
