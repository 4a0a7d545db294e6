// The scheme along the characteristics (docs/model.md §2.11, "Along the characteristics").
// In the road frame the vehicle field obeys Z_t + Z_x = Y, Y_t + Y_x = a(H, Z, Y): with
// dt = dx every cell's vehicle moves exactly one cell a step, and its ODE
//   Z' = Y,  Y' = chi [2 Gamma (h_x + h_t - Y) - (Z - h)] - (1 - chi),  h_t = -mu(h) max(0, F)
// (chi = 1 where F = 1 + h - Z > 0 or always for bilateral contact) is integrated along the
// cell it crosses by m RK4 sub-steps, h the road between the two cells (cubic Hermite with
// fourth-order slopes at the nodes). Under unilateral contact a sub-step whose contact state
// changes is redone in two parts, the switch located on the cubic Hermite of F. The road at
// each cell settles by the trapezoidal rule (Heun) under the vehicle that leaves the cell
// and the one that arrives. The vehicles of neighbouring cells never exchange a number.
#include "sim/detail/characteristics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/detail/avx2_clone.h"
#include "sim/detail/explicit_march.h"

namespace washboard::sim::detail {

namespace {

[[gnu::always_inline]] inline double max0(double v) {
  return v > 0.0 ? v : 0.0;
}

// The vehicle's acceleration Y' at one point of its path: road height h, slope hx, softness
// rate mu there; in flight (Unilateral and F <= 0 at the sub-step's start) gravity alone.
[[gnu::always_inline]] inline double held(double z, double y, double h, double hx, double mu,
                                          double g2) {
  return g2 * (hx - mu * max0(1.0 + h - z) - y) - (z - h);
}

// One RK4 sub-step of every cell's vehicle, the contact state frozen at the sub-step's start
// (so that the right-hand side is smooth within it); the road at the sub-step's start (0),
// midpoint (1) and end (2). Unilateral: flag[j] = 1 where F changed sign at a stage or at the
// end, for fix_switches. The same expressions in both builds; where chi = 1 the unilateral
// loop's are the bilateral loop's, operation for operation.
template <bool Unilateral>
[[gnu::always_inline]] inline void rk4_cells(
    int n, const double* __restrict zs, const double* __restrict ys, double* __restrict zn,
    double* __restrict yn, const double* __restrict h0, const double* __restrict x0,
    const double* __restrict u0, const double* __restrict h1, const double* __restrict x1,
    const double* __restrict u1, const double* __restrict h2, const double* __restrict x2,
    const double* __restrict u2, double hs, double g2, double* __restrict flag) {
  const double half = 0.5 * hs, sixth = hs / 6.0;
  for (int j = 0; j < n; ++j) {
    const double z = zs[j], y = ys[j];
    const bool chi = 1.0 + h0[j] - z > 0.0;
    double a1 = held(z, y, h0[j], x0[j], u0[j], g2);
    if constexpr (Unilateral) a1 = chi ? a1 : -1.0;
    const double z2 = z + half * y, y2 = y + half * a1;
    double a2 = held(z2, y2, h1[j], x1[j], u1[j], g2);
    if constexpr (Unilateral) a2 = chi ? a2 : -1.0;
    const double z3 = z + half * y2, y3 = y + half * a2;
    double a3 = held(z3, y3, h1[j], x1[j], u1[j], g2);
    if constexpr (Unilateral) a3 = chi ? a3 : -1.0;
    const double z4 = z + hs * y3, y4 = y + hs * a3;
    double a4 = held(z4, y4, h2[j], x2[j], u2[j], g2);
    if constexpr (Unilateral) a4 = chi ? a4 : -1.0;
    const double ze = z + sixth * (y + 2.0 * y2 + 2.0 * y3 + y4);
    zn[j] = ze;
    yn[j] = y + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if constexpr (Unilateral) {
      const bool c2 = 1.0 + h1[j] - z2 > 0.0, c3 = 1.0 + h1[j] - z3 > 0.0;
      const bool c4 = 1.0 + h2[j] - z4 > 0.0, ce = 1.0 + h2[j] - ze > 0.0;
      flag[j] = ((c2 != chi) | (c3 != chi) | (c4 != chi) | (ce != chi)) ? 1.0 : 0.0;
    }
  }
}

WASHBOARD_AVX2_CLONE void rk4_bilateral(int n, const double* zs, const double* ys, double* zn,
                                        double* yn, const double* const* p, double hs, double g2) {
  rk4_cells<false>(n, zs, ys, zn, yn, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], hs, g2,
                   nullptr);
}

WASHBOARD_AVX2_CLONE void rk4_unilateral(int n, const double* zs, const double* ys, double* zn,
                                         double* yn, const double* const* p, double hs, double g2,
                                         double* flag) {
  rk4_cells<true>(n, zs, ys, zn, yn, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], hs, g2,
                  flag);
}

// The road's points along every cell: height, slope, softness rate at s_i = i / (points - 1)
// from the Hermite weights w (value: w[0..3] for Ha, dx Ta, Hb, dx Tb; slope: w[4..7] for
// Ha / dx, Ta, Hb / dx, Tb). The points' rates at the nodes are the nodes' own (mu_node).
WASHBOARD_AVX2_CLONE void road_cells(int n, int points, double dx, const double* __restrict H,
                                     const double* __restrict slope,
                                     const double* __restrict mu_node,
                                     const double* __restrict shift, const double* __restrict w,
                                     Softness soft, double* __restrict rh, double* __restrict rhx,
                                     double* __restrict rmu) {
  for (int i = 0; i < points; ++i) {
    const double* wi = w + 8 * i;
    double* h = rh + static_cast<std::ptrdiff_t>(i) * n;
    double* hx = rhx + static_cast<std::ptrdiff_t>(i) * n;
    double* mu = rmu + static_cast<std::ptrdiff_t>(i) * n;
    const double* sh = shift + static_cast<std::ptrdiff_t>(i) * n;
    // Cell j runs from node j - 1 (H[j - 1], slope[j]) to node j (H[j], slope[j + 1]).
    for (int j = 0; j < n; ++j) {
      const double ha = H[j - 1], hb = H[j], ta = slope[j], tb = slope[j + 1];
      h[j] = wi[0] * ha + wi[1] * dx * ta + wi[2] * hb + wi[3] * dx * tb;
      hx[j] = (wi[4] * ha + wi[6] * hb) / dx + wi[5] * ta + wi[7] * tb;
    }
    if (i == 0) {
      for (int j = 0; j < n; ++j) mu[j] = mu_node[j];
    } else if (i == points - 1) {
      for (int j = 0; j < n; ++j) mu[j] = mu_node[j + 1];
    } else {
      for (int j = 0; j < n; ++j) mu[j] = soft.mu(h[j] - sh[j]);
    }
  }
}

// The road's rates at each cell at the step's two ends and its new height (Heun: the
// trapezoid under the vehicle that was at the cell, Zold, and the one that came, Znew), and
// the softness rate at the new height (exactly: it is the next step's).
WASHBOARD_AVX2_CLONE void settle_cells(int n, double dt, double* __restrict H,
                                       const double* __restrict Hold,
                                       const double* __restrict shift,
                                       const double* __restrict Zold, const double* __restrict Znew,
                                       double* __restrict mu_node, double* __restrict f0,
                                       double* __restrict f1, Softness soft) {
  for (int j = 0; j < n; ++j) {
    const double h = Hold[j];
    const double a = -mu_node[j] * max0(1.0 + h - Zold[j]);
    const double hp = h + dt * a;
    // mu at the predicted height from mu at the old one, exp(A dh) to first order (dh = dt a:
    // an error O(dt^2) relative, below the trapezoid's own O(dt^3)), A the line's slope.
    const double slope = h - shift[j] > soft.a_cross ? soft.slope_a : soft.slope_b;
    const double b = -mu_node[j] * (1.0 + slope * (hp - h)) * max0(1.0 + hp - Znew[j]);
    const double hn = h + 0.5 * dt * (a + b);
    f0[j] = a;
    f1[j] = b;
    H[j] = hn;
    mu_node[j] = soft.mu(hn - shift[j]);
  }
}

// Cubic Hermite weights on [0, 1] at s: value (h00, h10, h01, h11) and derivative.
void hermite_weights(double s, double* w) {
  const double s2 = s * s, s3 = s2 * s;
  w[0] = 2 * s3 - 3 * s2 + 1;
  w[1] = s3 - 2 * s2 + s;
  w[2] = -2 * s3 + 3 * s2;
  w[3] = s3 - s2;
  w[4] = 6 * s2 - 6 * s;
  w[5] = 3 * s2 - 4 * s + 1;
  w[6] = -6 * s2 + 6 * s;
  w[7] = 3 * s2 - 2 * s;
}

// dH/dx at every node from its four neighbours (fourth order), H with kGhost = 2 ghosts.
double node_slope(const double* H, int i, double dx) {
  return (-H[i + 2] + 8.0 * H[i + 1] - 8.0 * H[i - 1] + H[i - 2]) / (12.0 * dx);
}

// The road at one point along a cell.
struct RoadPoint {
  double h, hx, mu;
};

// One cell's road (the nodes at its two ends) for the scalar sub-steps of a switch.
struct Segment {
  double ha, hb, ta, tb, sa, sb, sta, stb, dx, g2;
  Softness soft;
  RoadPoint at(double s) const {
    double w[8];
    hermite_weights(s, w);
    const double h = w[0] * ha + w[1] * dx * ta + w[2] * hb + w[3] * dx * tb;
    const double hx = (w[4] * ha + w[6] * hb) / dx + w[5] * ta + w[7] * tb;
    const double shift = w[0] * sa + w[1] * dx * sta + w[2] * sb + w[3] * dx * stb;
    return {h, hx, soft.mu(h - shift)};
  }
  double accel(double z, double y, const RoadPoint& p, bool contact) const {
    return contact ? held(z, y, p.h, p.hx, p.mu, g2) : -1.0;
  }
  // One RK4 step from s0 to s1 (fractions of the cell, the road p0, p1 there) in one
  // contact state.
  void rk4(double s0, const RoadPoint& p0, double s1, const RoadPoint& p1, double& z, double& y,
           bool contact) const {
    const RoadPoint pm = at(0.5 * (s0 + s1));
    const double hs = (s1 - s0) * dx, half = 0.5 * hs;
    const double a1 = accel(z, y, p0, contact);
    const double z2 = z + half * y, y2 = y + half * a1;
    const double a2 = accel(z2, y2, pm, contact);
    const double z3 = z + half * y2, y3 = y + half * a2;
    const double a3 = accel(z3, y3, pm, contact);
    const double z4 = z + hs * y3, y4 = y + hs * a3;
    const double a4 = accel(z4, y4, p1, contact);
    const double sixth = hs / 6.0;
    const double ze = z + sixth * (y + 2.0 * y2 + 2.0 * y3 + y4);
    y = y + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    z = ze;
  }
};

// F = 1 + h - Z and its rate along the path, dF/dt = h_x + h_t - Y.
void contact_force(const RoadPoint& p, double z, double y, double& F, double& dF) {
  F = 1.0 + p.h - z;
  dF = p.hx - p.mu * max0(F) - y;
}

// The first u in (0, 1] where the cubic Hermite of F (values Fa, Fb, rates dFa, dFb per unit
// u at the ends) leaves the side `contact` says (F > 0 in contact, F <= 0 in flight): a scan
// of 8 points, then Newton's method kept inside the bracket (bisection where it leaves it).
// Negative when the scan finds no crossing.
double first_crossing(double Fa, double dFa, double Fb, double dFb, bool contact) {
  const auto left = [&](double v) { return contact ? !(v > 0.0) : v > 0.0; };
  double w[8];
  const auto F = [&](double u, double& dF) {
    hermite_weights(u, w);
    dF = w[4] * Fa + w[5] * dFa + w[6] * Fb + w[7] * dFb;
    return w[0] * Fa + w[1] * dFa + w[2] * Fb + w[3] * dFb;
  };
  double lo = 0, hi = -1, d;
  for (int q = 1; q <= 8; ++q) {
    if (left(F(q / 8.0, d))) {
      hi = q / 8.0;
      break;
    }
    lo = q / 8.0;
  }
  if (hi < 0) return -1;
  double u = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    const double v = F(u, d);
    (left(v) ? hi : lo) = u;
    double next = d != 0.0 ? u - v / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::fabs(next - u) <= 1e-15 || hi - lo <= 1e-15;
    u = next;
    if (done) break;
  }
  return u;
}

}  // namespace

CharacteristicsState::CharacteristicsState(const Model& m, int substeps)
    : m_(m),
      n_(m.cells),
      substeps_(substeps),
      points_(2 * substeps + 1),
      dx_(m.dx),
      unilateral_(m.unilateral),
      H_(n_ + 2 * kGhost),
      Hold_(n_),
      slope_(n_ + 2),
      mu_node_(n_ + 2),
      shift_(n_ + 2),
      shift_slope_(n_ + 2),
      Z_(n_ + 1),
      Y_(n_ + 1, 0.0),
      Zold_(n_),
      Zs_(n_),
      Ys_(n_),
      Zn_(n_),
      Yn_(n_),
      rh_(static_cast<std::size_t>(points_) * n_),
      rhx_(rh_.size()),
      rmu_(rh_.size()),
      rshift_(rh_.size()),
      f0_(n_, 0.0),
      f1_(n_, 0.0),
      weights_(8 * points_) {
  if (substeps < 1 || substeps > kMaxCharacteristicSubsteps) {
    throw std::invalid_argument("characteristics: sub-steps outside [1, 16]");
  }
  if (!m.mixture.empty()) {
    throw std::invalid_argument("characteristics runs one vehicle class, not a mixed traffic");
  }
  for (int i = 0; i < points_; ++i)
    hermite_weights(static_cast<double>(i) / (points_ - 1), &weights_[8 * i]);
  for (int j = 0; j < n_; ++j) {
    H_[kGhost + j] = m.H0[j];
    Hold_[j] = m.H0[j];
    Z_[j + 1] = m.H0[j];
    Zold_[j] = m.H0[j];
  }
  // The softness shift (0, or H0 for the settlement reading) at the nodes and along the
  // cells, fixed for the run. Node arrays: [i + 1] is node i, [0] node N - 1.
  std::vector<double> s(n_ + 2 * kGhost);
  for (int i = -kGhost; i < n_ + kGhost; ++i) s[kGhost + i] = m.softness_shift[(i + n_) % n_];
  for (int i = 0; i < n_; ++i) {
    shift_[i + 1] = s[kGhost + i];
    shift_slope_[i + 1] = node_slope(&s[kGhost], i, dx_);
  }
  shift_[0] = shift_[n_];
  shift_slope_[0] = shift_slope_[n_];
  for (int i = 0; i < points_; ++i) {
    const double* w = &weights_[8 * i];
    for (int j = 0; j < n_; ++j) {
      rshift_[static_cast<std::size_t>(i) * n_ + j] =
          w[0] * shift_[j] + w[1] * dx_ * shift_slope_[j] + w[2] * shift_[j + 1] +
          w[3] * dx_ * shift_slope_[j + 1];
    }
  }
  for (int j = 0; j < n_; ++j) mu_node_[j + 1] = m.softness.mu(m.H0[j] - m.softness_shift[j]);
  mu_node_[0] = mu_node_[n_];
}

void CharacteristicsState::set_vehicles(const double* Z, const double* Y) {
  for (int j = 0; j < n_; ++j) {
    Z_[j + 1] = Zold_[j] = Z[j];
    Y_[j + 1] = Y[j];
  }
}

double CharacteristicsState::worst() const {
  return std::max({max_abs_or_inf(H(), n_), max_abs_or_inf(Z(), n_), max_abs_or_inf(Y(), n_)});
}

void CharacteristicsState::road_points() {
  double* H = &H_[kGhost];
  for (int g = 1; g <= kGhost; ++g) {
    H[-g] = H[n_ - g];
    H[n_ - 1 + g] = H[g - 1];
  }
  for (int i = 0; i < n_; ++i) slope_[i + 1] = node_slope(H, i, dx_);
  slope_[0] = slope_[n_];
  road_cells(n_, points_, dx_, H, slope_.data(), mu_node_.data(), rshift_.data(), weights_.data(),
             m_.softness, rh_.data(), rhx_.data(), rmu_.data());
}

void CharacteristicsState::vehicles() {
  Z_[0] = Z_[n_];
  Y_[0] = Y_[n_];
  for (int j = 0; j < n_; ++j) {
    Zold_[j] = Z_[j + 1];
    Zs_[j] = Z_[j];  // the vehicle arriving at cell j left cell j - 1
    Ys_[j] = Y_[j];
  }
  const double hs = dx_ / substeps_, g2 = 2.0 * m_.gamma;
  for (int k = 0; k < substeps_; ++k) {
    const double* p[9];
    for (int q = 0; q < 3; ++q) {
      const std::size_t o = static_cast<std::size_t>(2 * k + q) * n_;
      p[3 * q] = &rh_[o];
      p[3 * q + 1] = &rhx_[o];
      p[3 * q + 2] = &rmu_[o];
    }
    if (unilateral_) {
      // f1_ is free until settle(): the switch flags.
      rk4_unilateral(n_, Zs_.data(), Ys_.data(), Zn_.data(), Yn_.data(), p, hs, g2, f1_.data());
      fix_switches(k);
    } else {
      rk4_bilateral(n_, Zs_.data(), Ys_.data(), Zn_.data(), Yn_.data(), p, hs, g2);
    }
    if (k + 1 < substeps_) {
      std::swap(Zs_, Zn_);
      std::swap(Ys_, Yn_);
    }
  }
  for (int j = 0; j < n_; ++j) {
    Z_[j + 1] = Zn_[j];
    Y_[j + 1] = Yn_[j];
  }
}

// The cells whose contact state changed within sub-step k: the sub-step again, scalar, in
// two parts (or more, at most kMaxSwitches switches), the switch where the cubic Hermite of
// F (its values and rates at the part's ends, the frozen state's path) first crosses 0,
// found by first_crossing. A sign change that the Hermite does not confirm
// (a stage's predicted state only) keeps the frozen sub-step.
void CharacteristicsState::fix_switches(int k) {
  constexpr int kMaxSwitches = 4;
  const double* flag = f1_.data();
  const double* H = &H_[kGhost];
  const double s_begin = static_cast<double>(k) / substeps_;
  const double s_end = static_cast<double>(k + 1) / substeps_;
  const std::size_t begin = static_cast<std::size_t>(2 * k) * n_;
  const std::size_t end = static_cast<std::size_t>(2 * k + 2) * n_;
  for (int j = 0; j < n_; ++j) {
    if (flag[j] == 0.0) continue;
    const Segment seg{H[j - 1],  H[j],           slope_[j],       slope_[j + 1],
                      shift_[j], shift_[j + 1],  shift_slope_[j], shift_slope_[j + 1],
                      dx_,       2.0 * m_.gamma, m_.softness};
    const RoadPoint p_end{rh_[end + j], rhx_[end + j], rmu_[end + j]};
    RoadPoint pa{rh_[begin + j], rhx_[begin + j], rmu_[begin + j]};
    double z = Zs_[j], y = Ys_[j], sa = s_begin;
    bool contact = 1.0 + pa.h - z > 0.0;
    // The frozen state's sub-step is the vector loop's.
    double z1 = Zn_[j], y1 = Yn_[j];
    for (int switches = 0; switches < kMaxSwitches; ++switches) {
      double Fa, dFa, Fb, dFb;
      contact_force(pa, z, y, Fa, dFa);
      contact_force(p_end, z1, y1, Fb, dFb);
      const double len = (s_end - sa) * dx_;
      const double u = first_crossing(Fa, dFa * len, Fb, dFb * len, contact);
      if (u < 0) break;  // no crossing on the part's path: the frozen state holds
      const double sc = sa + u * (s_end - sa);
      const RoadPoint pc = seg.at(sc);
      seg.rk4(sa, pa, sc, pc, z, y, contact);
      ++switches_;
      contact = !contact;
      sa = sc;
      pa = pc;
      z1 = z, y1 = y;
      if (!(s_end - sa > 1e-12)) break;  // a switch at the sub-step's end
      seg.rk4(sa, pa, s_end, p_end, z1, y1, contact);
    }
    Zn_[j] = z1;
    Yn_[j] = y1;
  }
}

void CharacteristicsState::settle() {
  double* H = &H_[kGhost];
  std::copy(H, H + n_, Hold_.begin());
  settle_cells(n_, dx_, H, Hold_.data(), &shift_[1], Zold_.data(), &Z_[1], &mu_node_[1], f0_.data(),
               f1_.data(), m_.softness);
  mu_node_[0] = mu_node_[n_];
}

void CharacteristicsState::step() {
  road_points();
  vehicles();
  settle();
}

void CharacteristicsState::interpolated(double theta, double* H_out, double* Z_out) const {
  const double c1 = dx_ * theta, c2 = 0.5 * dx_ * theta * theta;
  for (int j = 0; j < n_; ++j) {
    H_out[j] = Hold_[j] + c1 * f0_[j] + c2 * (f1_[j] - f0_[j]);
    Z_out[j] = (1.0 - theta) * Zold_[j] + theta * Z_[j + 1];
  }
}

void run_characteristics(const Model& model, const SolverOptions& /*options*/,
                         const RunControl& control, Recorder& recorder, RunStats& stats,
                         int substeps) {
  constexpr long long kWatchEvery = 64;
  const char* scheme = "characteristics";
  CharacteristicsState s(model, substeps);
  recorder.record_initial(s.H(), s.Z());
  const std::vector<double>& events = recorder.event_times();
  const double dt = model.dx;
  // An event within this of a step's end is at that step (the event times are the outputs'
  // k T / K in units, which a step count times dx meets only to rounding).
  const double near = 1e-9 * dt;
  const long long total =
      std::max(1LL, static_cast<long long>(std::ceil((events.back() - near) / dt)));
  explicit_steps_within_budget(scheme, events, model,
                               control);  // an upper bound: no step lands on an event
  std::vector<double> H_at(model.cells), Z_at(model.cells);
  const long long check_every =
      check_interval(static_cast<long long>(model.cells) * (1 + substeps));
  std::size_t e = 0;
  for (long long step = 1; step <= total; ++step) {
    s.step();
    const double t0 = (step - 1) * dt, t1 = step * dt;
    bool recorded = false;
    while (e < events.size() && (events[e] <= t1 + near || step == total)) {
      const double theta = (events[e] - t0) / dt;
      if (theta >= 1.0 - 1e-9) {
        recorder.record(e, s.H(), s.Z());
      } else {
        s.interpolated(std::max(theta, 0.0), H_at.data(), Z_at.data());
        recorder.record(e, H_at.data(), Z_at.data());
      }
      recorded = true;
      ++e;
    }
    if (step % check_every == 0 || step == total) {
      const double worst = s.worst();
      if (!(worst <= kAbsurd)) {
        throw_unstable(
            scheme, t1, step, model,
            std::isfinite(worst) ? "values beyond 1e6 vertical units" : "non-finite values");
      }
      check_stop(control, scheme, t1, model);
    }
    if (!recorded && recorder.watching() && step % kWatchEvery == 0) recorder.watch(t1, s.H());
  }
  stats.steps = total;
  stats.cell_updates = total * model.cells;
}

}  // namespace washboard::sim::detail
