// The scheme along the characteristics (docs/model.md §2.11): bilateral, it agrees with
// MacCormack on the paper's cases; unilateral, a tyre that never leaves gives the bilateral
// bits, a hop takes the ballistic flight time, no energy is created, and fig9 runs to its end
// with the vehicles an independent integration of each characteristic gives.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/detail/characteristics.h"
#include "sim/detail/model.h"
#include "sim/solver.h"

namespace ws = washboard::sim;
namespace wd = washboard::sim::detail;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

ws::SolverOptions characteristics(double duration_s, int outputs = 60) {
  ws::SolverOptions o;
  o.method = ws::Method::kCharacteristics;
  o.duration_s = duration_s;
  o.outputs = outputs;
  return o;
}

// run_case with the scheme's sub-steps given (the public run takes the default).
ws::CaseResult run_substeps(const ws::Vehicle& vehicle, const ws::Road& road,
                            const ws::SoftnessLaw& law, const ws::SolverOptions& options,
                            const ws::Case& c, int substeps) {
  const wd::Model model = wd::make_model(vehicle, road, law, options, c);
  wd::Recorder recorder(model, options, c);
  ws::RunStats stats;
  wd::run_characteristics(model, options, {}, recorder, stats, substeps);
  return wd::finish_case(recorder, stats, options.phase_rule);
}

// A rigid road: c = 10^-300 m/(Pa s), nothing settles (mu ~ 1e-297 in units).
ws::SoftnessLaw rigid_law() {
  ws::SoftnessLaw law;
  law.alpha_per_mm = law.beta_per_mm = 0;
  law.gamma_a = law.gamma_b = -300;
  return law;
}

}  // namespace

TEST_CASE("characteristics: a road the tyre never leaves gives the bilateral bits",
          "[sim][characteristics]") {
  // fig9 with a 0.1 mm sine: the contact force stays near 1 everywhere.
  ws::Vehicle vehicle;
  ws::Road road;
  road.initial_amplitude_m = 1e-4;
  const ws::SolverOptions options = characteristics(60, 12);
  // 30 s is a whole number of steps (31 200 of dx = 10/104 units), 7.77 s is not: the one is
  // the step's state, the other interpolated between two steps.
  const ws::Case c{"smooth", 1.0, 2e4, {0.0, 7.77, 30.0, 60.0}};
  const ws::CaseResult bilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  vehicle.contact = ws::Contact::kUnilateral;
  const ws::CaseResult unilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  CHECK(same_bits(unilateral.amplitude_m, bilateral.amplitude_m));
  CHECK(same_bits(unilateral.mean_height_m, bilateral.mean_height_m));
  REQUIRE(unilateral.snapshots.size() == 4);
  for (std::size_t s = 0; s < 4; ++s) {
    CHECK(same_bits(unilateral.snapshots[s].H_m, bilateral.snapshots[s].H_m));
    CHECK(same_bits(unilateral.snapshots[s].Z_m, bilateral.snapshots[s].Z_m));
  }
  for (double f : unilateral.lifted_fraction) CHECK(f == 0.0);
  CHECK(unilateral.stats.steps == bilateral.stats.steps);
  // dt = dx exactly: 60 s = 6000 units over dx = 10/104.
  CHECK(bilateral.stats.steps == 62400);
  CHECK(bilateral.method == ws::Method::kCharacteristics);
  // The road did change (the test is not of a frozen state): G moved by more than rounding.
  CHECK(std::fabs(bilateral.amplitude_m.back() / bilateral.amplitude_m.front() - 1) > 1e-6);
}

// Measurements quoted in docs/model.md §2.11 (hidden: run by hand,
// `build/tests/test_sim "[.characteristics-measure]"`).
TEST_CASE("characteristics: measured agreement with maccormack", "[.characteristics-measure]") {
  const double duration = std::getenv("WB_T") ? std::atof(std::getenv("WB_T")) : 3600.0;
  for (double b : {2e4, 1e5}) {
    const ws::Case c{b == 2e4 ? "fig9" : "fig10", 1.0, b, {}};
    for (int res : {64, 128}) {
      ws::SolverOptions mc;
      mc.duration_s = duration;
      mc.resonance_cells = res;
      mc.cells = res;
      const ws::CaseResult m = ws::run_case({}, {}, {}, mc, c);
      std::printf("%s res %d maccormack  G(T)/G(0) = %.9g  steps %lld wall %.2f\n", c.name.c_str(),
                  res, m.growth_ratio, m.stats.steps, m.stats.wall_s);
      for (int sub : {1, 2}) {
        if (res == 128 && sub == 2) continue;
        ws::SolverOptions o = characteristics(duration);
        o.resonance_cells = res;
        o.cells = res;
        const ws::CaseResult r = run_substeps({}, {}, {}, o, c, sub);
        std::printf("%s res %d char m=%d    G(T)/G(0) = %.9g  steps %lld wall %.2f\n",
                    c.name.c_str(), res, sub, r.growth_ratio, r.stats.steps, r.stats.wall_s);
      }
      std::fflush(stdout);
    }
  }
}

namespace {

// A flat rigid road under a vehicle whose state is the same in every cell (dx = the step),
// so that every cell steps the one vehicle's ODE:
//   airborne (Z >= 1):  Y' = -1;   in contact:  Y' = -2 Gamma Y - Z.
struct FlatHop {
  FlatHop(double z0, double y0, double gamma, double dx, int substeps)
      : model(make(gamma, dx)), state(model, substeps) {
    const std::vector<double> Z(model.cells, z0), Y(model.cells, y0);
    state.set_vehicles(Z.data(), Y.data());
  }
  static wd::Model make(double gamma, double dx) {
    ws::Road road;
    road.initial_amplitude_m = 0;
    ws::SolverOptions o;
    o.grid = ws::Grid::kPerWavelength;
    o.cells = 8;
    ws::Vehicle v;
    v.contact = ws::Contact::kUnilateral;
    wd::Model m = wd::make_model(v, road, rigid_law(), o, {"hop", 1.0, 2e4, {}});
    m.gamma = gamma;
    m.dx = dx;
    return m;
  }
  double Z() const { return state.Z()[3]; }
  double Y() const { return state.Y()[3]; }
  double energy() const {
    const double s = std::max(0.0, 1.0 - Z());
    return 0.5 * Y() * Y() + Z() + 0.5 * s * s;
  }
  wd::Model model;
  wd::CharacteristicsState state;
};

// The contact phase of the flat hop, solved exactly: w = Z, w'' + 2 Gamma w' + w = 0 from
// w = 1, w' = -v_land; the tyre leaves when w is back to 1, moving up.
struct Contact {
  double duration, takeoff_speed;
  double w(double t) const { return std::exp(-g * t) * (std::cos(om * t) + B * std::sin(om * t)); }
  double dw(double t) const {
    return std::exp(-g * t) * ((-g + om * B) * std::cos(om * t) + (-g * B - om) * std::sin(om * t));
  }
  double g, om, B;
};
Contact exact_contact(double v_land, double gamma) {
  Contact c{0, 0, gamma, std::sqrt(1 - gamma * gamma), 0};
  c.B = (-v_land + gamma) / c.om;
  double lo = 1e-3;
  while (!(c.w(lo) < 1 && c.w(lo + 1e-3) >= 1)) {
    lo += 1e-3;
    if (lo > 20) throw std::runtime_error("the hop does not take off again");
  }
  double hi = lo + 1e-3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (c.w(mid) < 1 ? lo : hi) = mid;
  }
  c.duration = 0.5 * (lo + hi);
  c.takeoff_speed = c.dw(c.duration);
  return c;
}

// One flight read from a state inside it (exact: RK4 integrates Y' = -1 without error): the
// parabola through (t, Z, Y) meets Z = 1 at the takeoff t - (v - Y) and the landing 2 v later,
// v = sqrt(Y^2 + 2 (Z - 1)) the speed at Z = 1.
struct Flight {
  double takeoff, speed;
  double landing() const { return takeoff + 2 * speed; }
};
Flight flight_through(double t, double Z, double Y) {
  const double v = std::sqrt(Y * Y + 2 * (Z - 1));
  return {t - (v - Y), v};
}

// RK4's global error bound on the contact phase x' = A x, x = (w, w'), over time T with step
// h: the local error of a degree-4 Taylor step is at most (h a)^5 / 120 e^(h a) |x|, a = |A|
// <= 1 + 2 Gamma, |x| <= sqrt(1 + v^2) (the oscillator's energy does not grow), T / h steps.
double rk4_bound(double T, double h, double gamma, double v) {
  const double a = 1 + 2 * gamma;
  return T / h * std::pow(h * a, 5) / 120 * std::exp(h * a) * std::sqrt(1 + v * v);
}

// The located switch's error: the cubic Hermite of F over a sub-step h errs by at most
// h^4 / 384 max|F''''| <= h^4 a^4 |x| / 384, a root by that over |F'| = the speed there.
double switch_bound(double h, double gamma, double v, double speed) {
  const double a = 1 + 2 * gamma;
  return std::pow(h, 4) * std::pow(a, 4) * std::sqrt(1 + v * v) / 384 / speed;
}

}  // namespace

TEST_CASE("characteristics: a hop takes the ballistic flight time", "[sim][characteristics]") {
  // Launched upward at v0 = 2 (units g / w0) from where the spring goes slack (Z = 1): the
  // flight is ballistic and lands after 2 v0 at -v0 (RK4 is exact on it, and the landing,
  // located on the cubic Hermite of F = 1 - Z, a parabola, is exact too); the contact phase
  // that follows is the damped oscillator solved exactly above, and the second flight
  // leaves at its takeoff speed v1 and lasts 2 v1.
  const double v0 = 2, gamma = 0.1;
  const Contact contact = exact_contact(v0, gamma);
  const double v1 = contact.takeoff_speed;
  REQUIRE(v1 > 0.5);
  REQUIRE(v1 < v0);
  std::vector<double> errors;
  for (double dx : {0.2, 0.1, 0.05}) {
    for (int m : {1, 2}) {
      INFO("dx " << dx << ", sub-steps " << m);
      FlatHop hop(1.0, v0, gamma, dx, m);
      const double h = dx / m;
      std::vector<Flight> flights;
      double worst_contact = 0, t = 0;
      bool was_flying = true;
      while (flights.size() < 2 || t < flights[1].landing() - dx) {
        hop.state.step();
        t += dx;
        const bool flying = hop.Z() > 1.0;
        if (flying && !was_flying) flights.push_back(flight_through(t, hop.Z(), hop.Y()));
        if (flying && flights.empty()) flights.push_back(flight_through(t, hop.Z(), hop.Y()));
        // The first contact phase against the exact one from the first landing at 2 v0.
        const double tc = t - 2 * v0;
        if (!flying && flights.size() == 1 && tc < contact.duration) {
          worst_contact = std::max({worst_contact, std::fabs(hop.Z() - contact.w(tc)),
                                    std::fabs(hop.Y() - contact.dw(tc))});
        }
        was_flying = flying;
        REQUIRE(t < 40);
      }
      // The first flight: launched at t = 0 at v0, landed at 2 v0, to rounding.
      CHECK(std::fabs(flights[0].takeoff) <= 1e-12);
      CHECK(std::fabs(flights[0].speed - v0) <= 1e-12);
      // The contact phase from that landing: RK4's error only (a landing misplaced by d
      // would add 2 Gamma v0 d to Y).
      const double rk4 = rk4_bound(contact.duration, h, gamma, v0);
      CHECK(worst_contact <= rk4 + 1e-12);
      // The second flight: its takeoff time and speed, hence its duration 2 v1.
      const double located = switch_bound(h, gamma, v0, v1);
      const double dt_off = std::fabs(flights[1].takeoff - (2 * v0 + contact.duration));
      const double dv_off = std::fabs(flights[1].speed - v1);
      CHECK(dt_off <= (rk4 + located) / v1 + 1e-12);
      CHECK(dv_off <= rk4 + 2 * gamma * located + 1e-12);
      CHECK(std::fabs(2 * flights[1].speed - 2 * v1) <= 2 * (rk4 + 2 * gamma * located) + 1e-12);
      if (m == 1) errors.push_back(dt_off);
    }
  }
  // Fourth order: halving the step divides the error by about 16 (between 8 and 32).
  REQUIRE(errors.size() == 3);
  for (std::size_t i = 1; i < errors.size(); ++i) {
    CHECK(errors[i - 1] / errors[i] > 8);
    CHECK(errors[i - 1] / errors[i] < 32);
  }
}

TEST_CASE("characteristics: no energy is created", "[sim][characteristics]") {
  const double v0 = 2, dx = 0.1;
  SECTION("damped: each hop lower than the last, none above the start") {
    FlatHop hop(1.0, v0, 0.1, dx, 1);
    const double start = hop.energy();
    std::vector<double> flights{start};  // each flight's energy (constant in it)
    double largest = start, t = 0;
    bool was_flying = true;
    while (t < 60) {
      hop.state.step();
      t += dx;
      largest = std::max(largest, hop.energy());
      const bool flying = hop.Z() > 1.0;
      if (flying && !was_flying) flights.push_back(hop.energy());
      if (flying && was_flying) CHECK(std::fabs(hop.energy() - flights.back()) <= 1e-12);
      was_flying = flying;
    }
    REQUIRE(flights.size() >= 2);
    for (std::size_t i = 1; i < flights.size(); ++i) CHECK(flights[i] < flights[i - 1]);
    // The exact flow's energy never grows; RK4 may err by its bound over the whole time.
    CHECK(largest <= start + rk4_bound(t, dx, 0.1, v0) * std::sqrt(1 + v0 * v0));
  }
  SECTION("undamped: every hop as high as the first, to the scheme's error") {
    // Without a damper the force is continuous at a switch (the spring is slack at Z = 1):
    // each flight's energy is the start's within RK4's error over the contacts before it,
    // and RK4's step on the undamped oscillator, |R(ih)|^2 = 1 - h^6/72 + h^8/576 < 1, never
    // gains energy.
    for (double h : {0.2, 0.1, 0.05}) {
      FlatHop hop(1.0, v0, 0.0, h, 1);
      const double start = hop.energy();
      double t = 0;
      bool was_flying = true;
      int flights = 0;
      while (t < 40) {
        hop.state.step();
        t += h;
        const bool flying = hop.Z() > 1.0;
        if (flying && !was_flying) {
          ++flights;
          const double e = hop.energy();
          CHECK(e <= start + 1e-12);
          CHECK(e >= start - rk4_bound(t, h, 0.0, v0) * std::sqrt(1 + v0 * v0));
          const Flight f = flight_through(t, hop.Z(), hop.Y());
          CHECK(std::fabs(f.speed - v0) <= rk4_bound(t, h, 0.0, v0) + 1e-12);
        }
        was_flying = flying;
      }
      CHECK(flights >= 3);
    }
  }
}

namespace {

// The model itself along one characteristic, independently of the scheme: one vehicle from
// x0 at rest on the rigid sine h(x) = h0 sin(k x), its ODE by RK4 at a fixed small step on
// the analytic road, a contact switch located by bisection on the RK4 step's own length.
struct Characteristic {
  double h0, k, g2;
  double x, z, y;
  bool contact() const { return 1.0 + h0 * std::sin(k * x) - z > 0.0; }
  void rk4(double dt, bool touching) {
    const auto accel = [&](double xx, double zz, double yy) {
      if (!touching) return -1.0;
      const double h = h0 * std::sin(k * xx), hx = h0 * k * std::cos(k * xx);
      return g2 * (hx - yy) - (zz - h);
    };
    const double a1 = accel(x, z, y);
    const double z2 = z + 0.5 * dt * y, y2 = y + 0.5 * dt * a1;
    const double a2 = accel(x + 0.5 * dt, z2, y2);
    const double z3 = z + 0.5 * dt * y2, y3 = y + 0.5 * dt * a2;
    const double a3 = accel(x + 0.5 * dt, z3, y3);
    const double z4 = z + dt * y3, y4 = y + dt * a3;
    const double a4 = accel(x + dt, z4, y4);
    z += dt / 6 * (y + 2 * y2 + 2 * y3 + y4);
    y += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    x += dt;
  }
  void advance(double dt) {
    double left = dt;
    for (int switches = 0; left > 0 && switches < 4; ++switches) {
      const bool touching = contact();
      Characteristic trial = *this;
      trial.rk4(left, touching);
      if (trial.contact() == touching) {
        *this = trial;
        return;
      }
      double lo = 0, hi = left;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        Characteristic t = *this;
        t.rk4(mid, touching);
        (t.contact() == touching ? lo : hi) = mid;
      }
      rk4(hi, touching);  // just past the switch: the other state from here
      left -= hi;
    }
    if (left > 0) rk4(left, contact());
  }
};

// The rigid fig9 (nothing settles) with each cell's vehicle integrated on its own: the
// states of `times_s` (each a whole number of steps), max Z and the airborne fraction.
struct Fig9Sample {
  double t_s, max_difference_m, max_z_m, max_z_ref_m, airborne, airborne_ref;
};
std::vector<Fig9Sample> fig9_against_characteristics(const std::vector<double>& times_s,
                                                     double fine_step) {
  ws::Vehicle vehicle;
  vehicle.contact = ws::Contact::kUnilateral;
  const wd::Model m =
      wd::make_model(vehicle, {}, rigid_law(), characteristics(1), {"fig9", 1.0, 2e4, {}});
  wd::CharacteristicsState s(m);
  const int n = m.cells;
  std::vector<Characteristic> ref;
  const double h0 = 0.01 / m.height_unit_m, k = 2 * std::numbers::pi / m.length;
  for (int j = 0; j < n; ++j) ref.push_back({h0, k, 2 * m.gamma, j * m.dx, m.H0[j], 0.0});
  const int per = static_cast<int>(std::ceil(m.dx / fine_step));
  std::vector<Fig9Sample> out;
  long long steps = 0;
  for (double t_s : times_s) {
    const long long target = std::llround(t_s / m.time_unit_s / m.dx);
    for (; steps < target; ++steps) {
      s.step();
      for (Characteristic& r : ref)
        for (int q = 0; q < per; ++q) r.advance(m.dx / per);
    }
    Fig9Sample sample{t_s, 0, -HUGE_VAL, -HUGE_VAL, 0, 0};
    for (int i = 0; i < n; ++i) {
      // Cell i holds the vehicle that started `steps` cells behind it.
      const Characteristic& r = ref[((i - steps) % n + n) % n];
      sample.max_difference_m = std::max(sample.max_difference_m, std::fabs(s.Z()[i] - r.z));
      sample.max_z_m = std::max(sample.max_z_m, s.Z()[i]);
      sample.max_z_ref_m = std::max(sample.max_z_ref_m, r.z);
      sample.airborne += !(1.0 + s.H()[i] - s.Z()[i] > 0) / static_cast<double>(n);
      sample.airborne_ref += !r.contact() / static_cast<double>(n);
    }
    const double u = m.height_unit_m;
    sample.max_difference_m *= u;
    sample.max_z_m *= u;
    sample.max_z_ref_m *= u;
    out.push_back(sample);
  }
  return out;
}

}  // namespace

TEST_CASE("characteristics: fig9 follows each characteristic integrated alone",
          "[sim][characteristics]") {
  // docs/model.md §2.11: MacCormack's field parts from the characteristics by 37 mm at
  // 0.25 s and reaches max Z = 4.45 m at 5 s. The scheme moves each vehicle along its own
  // characteristic, so it follows the independent integration (RK4 at 0.005 units on the
  // analytic sine, switches bisected) to the scheme's own error, about 1e-8 m at first
  // (measured 1.2e-8 m at 0.05 s, 9.2e-8 m at 0.25 s, 1.9e-6 m at 0.5 s), until the hops'
  // sensitivity to their phase (a difference grows about 20-fold each 0.25 s) makes the two
  // part; after that the two agree in what they say of the field (max Z, the airborne
  // fraction), not point by point.
  const std::vector<double> times = {0.05, 0.25, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5};
  const std::vector<Fig9Sample> samples = fig9_against_characteristics(times, 0.005);
  CHECK(samples[0].max_difference_m < 1e-7);
  CHECK(samples[1].max_difference_m < 1e-6);
  CHECK(samples[2].max_difference_m < 2e-5);
  double top = 0, top_ref = 0, air = 0, air_ref = 0;
  int late = 0;
  for (const Fig9Sample& s : samples) {
    INFO("t = " << s.t_s << " s: max Z " << s.max_z_m << " m against " << s.max_z_ref_m
                << " m, airborne " << s.airborne << " against " << s.airborne_ref);
    top = std::max(top, s.max_z_m);
    top_ref = std::max(top_ref, s.max_z_ref_m);
    if (s.t_s < 1) continue;
    ++late;
    air += s.airborne;
    air_ref += s.airborne_ref;
    // The tyre is off the road over most of the loop, never all of it.
    CHECK(s.airborne > 0.7);
    CHECK(s.airborne < 0.98);
  }
  air /= late;
  air_ref /= late;
  // Measured: 0.3764 m and 0.3647 m; mean airborne fraction 0.895 and 0.892.
  CHECK(top > 0.3);
  CHECK(top < 0.45);
  CHECK(std::fabs(top / top_ref - 1) < 0.1);
  CHECK(std::fabs(air - air_ref) < 0.03);
}

TEST_CASE("characteristics: fig9 against each characteristic integrated alone",
          "[.characteristics-measure]") {
  const double fine = std::getenv("WB_FINE") ? std::atof(std::getenv("WB_FINE")) : 0.005;
  for (const Fig9Sample& s : fig9_against_characteristics(
           {0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0}, fine)) {
    std::printf("t %.2f s: max|dZ| %.3g m, max Z %.4f m (ref %.4f m), airborne %.3f (ref %.3f)\n",
                s.t_s, s.max_difference_m, s.max_z_m, s.max_z_ref_m, s.airborne, s.airborne_ref);
  }
}

namespace {

// The model's energy bound (docs/model.md §2.11): in flight E = Y^2/2 + Z is constant along
// the vehicle's characteristic, and the flight began on the road, where E = Y^2/2 + Z + F^2/2
// was a contact energy; between two step ends a vehicle in contact gains at most
// dt (F |DH| + Gamma DH^2 / 2) (dE/dt = F DH + 2 Gamma s (DH - s), s = DH - Y), taken twice
// over with the step's largest F and road slope |DH| (the chord's, plus the road's own rate).
// So no airborne vehicle may hold more than the most any vehicle held on the road before,
// plus that. Steps `state` `steps` times, checking every step; returns the largest excess
// over the bound (negative when it holds), the run's max Z and its mean airborne fraction.
struct EnergyCheck {
  double excess = -HUGE_VAL, max_z = -HUGE_VAL, airborne = 0;
};
EnergyCheck check_energy(wd::CharacteristicsState& s, const wd::Model& m, long long steps) {
  const int n = s.cells();
  const double dt = s.dt();
  double allowed = -HUGE_VAL;
  std::vector<double> before(s.H(), s.H() + n);
  EnergyCheck out;
  for (long long k = 0; k <= steps; ++k) {
    if (k > 0) s.step();
    const double *H = s.H(), *Z = s.Z(), *Y = s.Y();
    double contact = -HUGE_VAL, f_max = 0, slope = 0, rate = 0;
    int airborne = 0;
    for (int j = 0; j < n; ++j) {
      const double F = 1.0 + H[j] - Z[j];
      const double e = 0.5 * Y[j] * Y[j] + Z[j];
      if (F > 0) {
        contact = std::max(contact, e + 0.5 * F * F);
        f_max = std::max(f_max, F);
      } else {
        ++airborne;
        out.excess = std::max(out.excess, e - allowed);
      }
      slope = std::max(slope, std::fabs(H[(j + 1) % n] - H[j]) / m.dx);
      rate = std::max(rate, std::fabs(H[j] - before[j]) / dt);
      out.max_z = std::max(out.max_z, Z[j]);
    }
    std::copy(H, H + n, before.begin());
    const double DH = slope + rate;
    allowed = std::max(allowed, contact + 2 * dt * (f_max * DH + 0.5 * m.gamma * DH * DH));
    out.airborne += static_cast<double>(airborne) / n / static_cast<double>(steps + 1);
  }
  out.max_z *= m.height_unit_m;
  return out;
}

}  // namespace

TEST_CASE("characteristics: fig9 unilateral keeps the model's energy bound",
          "[sim][characteristics]") {
  // The paper's fig9, its road settling under Table 1's law, 60 s: MacCormack's field broke
  // this bound at 0.75 s (its guard, docs/model.md §2.11).
  ws::Vehicle vehicle;
  vehicle.contact = ws::Contact::kUnilateral;
  const wd::Model m =
      wd::make_model(vehicle, {}, ws::SoftnessLaw{}, characteristics(60), {"fig9", 1.0, 2e4, {}});
  wd::CharacteristicsState s(m);
  const EnergyCheck e = check_energy(s, m, std::llround(60 / m.time_unit_s / m.dx));
  CHECK(e.excess <= 0.0);
  // The tyre hops (0.3-0.4 m, the independent integration's), off the road most of the time.
  CHECK(e.max_z > 0.2);
  CHECK(e.max_z < 0.45);
  CHECK(e.airborne > 0.7);
  CHECK(e.airborne < 0.98);
  CHECK(s.switches() > 1000);
}

TEST_CASE("characteristics: bilateral, the paper's cases as maccormack gives them",
          "[sim][characteristics][slow]") {
  // 1 h on the default grid (104 cells). Measured (docs/model.md §2.11): fig9 G(T)/G(0)
  // 1.00936095 against maccormack's 1.00936117 (2.2e-7 relative; maccormack itself moves by
  // 6.7e-7 from 104 to 208 cells, the characteristics by 4.8e-7); fig10 0.0054613061 against
  // 0.0054631909 (3.5e-4 relative, of a G that fell to 0.55 % of G(0): 1.9e-6 G(0)). The
  // bounds: fig9 within maccormack's own refinement change, 1e-6; fig10 within 1e-3 relative;
  // every output's G within 5e-4 G(0) (measured: at most 2.6e-4 G(0), fig10's first minutes).
  for (const auto& [c, tol] : {std::pair{ws::Case{"fig9", 1.0, 2e4, {}}, 1e-6},
                               std::pair{ws::Case{"fig10", 1.0, 1e5, {}}, 1e-3}}) {
    INFO(c.name);
    ws::SolverOptions mc;
    const ws::CaseResult m = ws::run_case({}, {}, {}, mc, c);
    const ws::CaseResult r = ws::run_case({}, {}, {}, characteristics(3600), c);
    CHECK(r.phase == m.phase);
    CHECK(r.growth_ratio / m.growth_ratio - 1 <= tol);
    CHECK(r.growth_ratio / m.growth_ratio - 1 >= -tol);
    for (std::size_t k = 0; k < r.amplitude_m.size(); ++k)
      CHECK(std::fabs(r.amplitude_m[k] - m.amplitude_m[k]) <= 5e-4 * m.amplitude_m[0]);
  }
}

TEST_CASE("characteristics: fig9 unilateral runs to its end", "[sim][characteristics][slow]") {
  // MacCormack's field stops at 0.75 s (its guard); the characteristics run the hour.
  // Measured (docs/model.md §2.11): the landings load the road far more than the paper's
  // spring does, the sine flattens within the first minutes (G(T)/G(0) = 0.0054, mean height
  // -9.95 mm against the bilateral run's 1.0094 and -1.6 mm), and once it is flat the tyre
  // stays on it (airborne 0.28 of the loop at 60 s, 0 from 120 s on).
  ws::Vehicle vehicle;
  vehicle.contact = ws::Contact::kUnilateral;
  const ws::Case c{"fig9", 1.0, 2e4, {600.0, 3600.0}};
  const ws::CaseResult u = ws::run_case(vehicle, {}, {}, characteristics(3600), c);
  const ws::CaseResult b = ws::run_case({}, {}, {}, characteristics(3600), c);
  REQUIRE(u.amplitude_m.size() == 61);
  CHECK(u.lifted_fraction[0] == 0.0);
  CHECK(u.lifted_fraction[1] > 0.05);
  CHECK(u.lifted_fraction[1] < 0.99);
  CHECK(u.lifted_fraction.back() < u.lifted_fraction[1]);
  for (const ws::Snapshot& s : u.snapshots) {
    double top = -HUGE_VAL;
    for (double z : s.Z_m) top = std::max(top, z);
    CHECK(top < 0.45);  // no hop above the first seconds' (MacCormack's field: 4.45 m)
  }
  CHECK(u.phase == ws::Phase::kFlattened);
  CHECK(u.growth_ratio > 0);
  CHECK(u.growth_ratio < 0.5 * b.growth_ratio);
  CHECK(u.mean_height_m.back() < b.mean_height_m.back());
}
