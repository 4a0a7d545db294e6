// Unilateral contact (docs/model.md §2.11): a tyre that never leaves gives the bilateral
// bits, a hop takes the ballistic flight time, and no energy is created.
#include "catch.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/case_json.h"
#include "sim/detail/maccormack_kernel.h"
#include "sim/detail/model.h"
#include "sim/solver.h"

namespace ws = washboard::sim;
namespace wd = washboard::sim::detail;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A rigid, flat road (H = 0, mu = e^-700: the road does not settle) under a vehicle whose
// state is the same in every cell, so that the advection differences vanish exactly and each
// cell is the one vehicle's ODE, stepped by the MacCormack kernel (Heun's method on it):
//   airborne (Z >= 1):  Y' = -1;   in contact:  Y' = -1 + (1 - Z) - 2 Gamma Y.
struct FlatHop {
  FlatHop(double z0, double y0, double gamma, double dt) : storage(std::vector<double>(8, 0.0)) {
    a = storage.arrays();
    for (int j = 0; j < a.n + 2; ++j) a.Z[j] = z0, a.Y[j] = y0;
    k.dt = dt;
    k.r = dt / 0.1;  // any dx: the differences are zero
    k.two_gamma = 2 * gamma;
    k.two_gamma_r = 2 * gamma * k.r;
    k.softness.offset_a = -700;  // mu = e^-700
  }
  void step() { wd::maccormack_unilateral_kernel()(a, k, 1); }
  double Z() const { return a.Z[1]; }
  double Y() const { return a.Y[1]; }
  bool airborne() const { return !(1.0 + a.H[1] - a.Z[1] > 0.0); }
  // Kinetic + potential (gravity) + the spring's, in units of M g^2 / w0^2.
  double energy() const {
    const double s = std::max(0.0, 1.0 + a.H[1] - a.Z[1]);
    return 0.5 * Y() * Y() + Z() + 0.5 * s * s;
  }
  wd::MacCormackStorage storage;
  wd::MacCormackArrays a;
  wd::MacCormackConstants k;
};

// The flights of a FlatHop until time t_end: each flight's duration (takeoff and landing
// times interpolated linearly in Z - 1 between the steps that bracket them), its energy
// (taken at its last step: constant in flight) and the largest energy of any step.
struct Flights {
  std::vector<double> duration, energy;
  double largest_energy = 0;
};
Flights fly(FlatHop& hop, double t_end) {
  Flights f;
  double t = 0, takeoff = hop.airborne() ? 0 : -1;
  f.largest_energy = hop.energy();
  while (t < t_end) {
    const double z0 = hop.Z() - 1, e0 = hop.energy();
    const bool was = hop.airborne();
    hop.step();
    t += hop.k.dt;
    f.largest_energy = std::max(f.largest_energy, hop.energy());
    const double z1 = hop.Z() - 1;
    const double crossing = t - hop.k.dt * z1 / (z1 - z0);
    if (!was && hop.airborne()) takeoff = crossing;
    if (was && !hop.airborne() && takeoff >= 0) {
      f.duration.push_back(crossing - takeoff);
      f.energy.push_back(e0);
      takeoff = -1;
    }
  }
  return f;
}

// The contact phase of the flat hop, solved exactly: w = Z (the height over the static
// equilibrium, Z = 1 at touchdown), w'' + 2 Gamma w' + w = 0 from w = 1, w' = -v_land;
// the tyre leaves when w is back to 1 (moving up). Returns the takeoff speed.
double analytic_takeoff_speed(double v_land, double gamma) {
  const double omega = std::sqrt(1 - gamma * gamma);
  const double A = 1, B = (-v_land + gamma) / omega;
  const auto w = [&](double t) {
    return std::exp(-gamma * t) * (A * std::cos(omega * t) + B * std::sin(omega * t));
  };
  const auto dw = [&](double t) {
    return std::exp(-gamma * t) * ((-gamma * A + omega * B) * std::cos(omega * t) +
                                   (-gamma * B - omega * A) * std::sin(omega * t));
  };
  // First return to w = 1 after the dip: bracket on a fine scan, then bisect.
  double lo = 1e-3;
  while (!(w(lo) < 1 && w(lo + 1e-3) >= 1)) {
    lo += 1e-3;
    if (lo > 20) throw std::runtime_error("the hop does not take off again");
  }
  double hi = lo + 1e-3;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (w(mid) < 1 ? lo : hi) = mid;
  }
  return dw(0.5 * (lo + hi));
}

}  // namespace

TEST_CASE("unilateral contact: a road the tyre never leaves gives the bilateral bits",
          "[sim][unilateral]") {
  // fig9 with a 0.1 mm sine: |H - Z| stays near 0.1 vertical units, the contact force near 1.
  ws::Vehicle vehicle;
  ws::Road road;
  road.initial_amplitude_m = 1e-4;
  ws::SolverOptions options;
  options.duration_s = 60;
  options.outputs = 12;
  const ws::Case c{"smooth", 1.0, 2e4, {0.0, 30.0, 60.0}};
  const ws::CaseResult bilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  vehicle.contact = ws::Contact::kUnilateral;
  const ws::CaseResult unilateral = ws::run_case(vehicle, road, ws::SoftnessLaw{}, options, c);
  CHECK(same_bits(unilateral.amplitude_m, bilateral.amplitude_m));
  CHECK(same_bits(unilateral.mean_height_m, bilateral.mean_height_m));
  REQUIRE(unilateral.snapshots.size() == 3);
  for (std::size_t s = 0; s < 3; ++s) {
    CHECK(same_bits(unilateral.snapshots[s].H_m, bilateral.snapshots[s].H_m));
    CHECK(same_bits(unilateral.snapshots[s].Z_m, bilateral.snapshots[s].Z_m));
  }
  for (double f : unilateral.lifted_fraction) CHECK(f == 0.0);
  CHECK(unilateral.stats.steps == bilateral.stats.steps);
}

TEST_CASE("unilateral contact: the paper's fig9 leaves the road, and parts from bilateral",
          "[sim][unilateral]") {
  ws::Vehicle vehicle;
  ws::SolverOptions options;
  options.duration_s = 10;
  options.outputs = 10;
  const ws::Case c{"fig9", 1.0, 2e4, {0.5}};
  const ws::CaseResult bilateral = ws::run_case(vehicle, {}, ws::SoftnessLaw{}, options, c);
  // Unilateral over its first half second only: later its field leaves the model (the
  // guard's test below).
  ws::SolverOptions early = options;
  early.duration_s = 0.5;
  vehicle.contact = ws::Contact::kUnilateral;
  const ws::CaseResult unilateral = ws::run_case(vehicle, {}, ws::SoftnessLaw{}, early, c);
  // At t = 0 both start on the road (H = Z); after it the paper's spring pulls over a
  // large part of the wavelength (the issue: 43 %), and the unilateral tyre is off it.
  CHECK(bilateral.lifted_fraction.front() == 0.0);
  CHECK(bilateral.lifted_fraction.back() > 0.2);
  CHECK(bilateral.lifted_fraction.back() < 0.6);
  CHECK(unilateral.lifted_fraction.back() > 0.05);
  CHECK(unilateral.lifted_fraction.back() < 1.0);
  const ws::CaseResult bilateral_early =
      ws::run_case(ws::Vehicle{}, {}, ws::SoftnessLaw{}, early, c);
  CHECK(!same_bits(unilateral.amplitude_m, bilateral_early.amplitude_m));
  // The vehicle never sinks through its spring: where it flies it is above the road by more
  // than the spring's static compression, and the road under it does not settle.
  const ws::Snapshot& s = unilateral.snapshots.front();
  const double unit_m = 9.80665 / (100.0 * 100.0);
  int flying = 0;
  for (std::size_t j = 0; j < s.H_m.size(); ++j) flying += s.Z_m[j] - s.H_m[j] >= unit_m;
  CHECK(flying > 0);
  // The case file says so for unilateral runs only: a bilateral file is as it was.
  const nlohmann::json u = ws::case_to_json(vehicle, {}, ws::SoftnessLaw{}, early, c, unilateral);
  CHECK(u.at("parameters").at("contact") == "unilateral");
  CHECK(ws::case_from_json(u).lifted_fraction == unilateral.lifted_fraction);
  vehicle.contact = ws::Contact::kBilateral;
  const nlohmann::json b = ws::case_to_json(vehicle, {}, ws::SoftnessLaw{}, options, c, bilateral);
  CHECK_FALSE(b.at("parameters").contains("contact"));
  CHECK_FALSE(b.contains("airborne_fraction"));
}

TEST_CASE("unilateral contact: fig9's field gains energy the road cannot give, and the run stops",
          "[sim][unilateral]") {
  // docs/model.md §2.11, the guard: unchecked, this run's max Z reaches 4.45 m at 5 s and it
  // blows up only at 36.95 s. The guard stops it at the first airborne vehicle holding more
  // energy than any vehicle held on the road (measured: 0.75 s).
  std::string what;
  ws::SolverOptions options;
  options.duration_s = 10;
  try {
    ws::Vehicle vehicle;
    vehicle.contact = ws::Contact::kUnilateral;
    ws::run_case(vehicle, {}, ws::SoftnessLaw{}, options, {"fig9", 1.0, 2e4, {}});
  } catch (const ws::SolverError& e) {
    what = e.what();
  }
  INFO(what);
  const std::string head = "unilateral contact: at t = ";
  REQUIRE(what.rfind(head, 0) == 0);
  CHECK(what.find("above the road where the exact model allows at most") != std::string::npos);
  CHECK(what.find("docs/model.md") != std::string::npos);
  const double t_s = std::stod(what.substr(head.size()));
  CHECK(t_s > 0.1);  // the first flights are resolved: the field follows the road's push
  CHECK(t_s < 2.0);  // and long before the blow-up (36.95 s) or the 4.45 m of 5 s
  // The height it reports is beyond the bound it reports.
  const std::size_t rose = what.find("rose to ");
  const std::size_t most = what.find("at most ");
  REQUIRE(rose != std::string::npos);
  REQUIRE(most != std::string::npos);
  const double height_m = std::stod(what.substr(rose + 8));
  const double bound_m = std::stod(what.substr(most + 8));
  CHECK(height_m > bound_m);
  CHECK(bound_m > 0.0);
}

TEST_CASE("unilateral contact: quasi-static and heun-central refuse it, naming maccormack",
          "[sim][unilateral]") {
  const ws::Vehicle vehicle{1000.0, 10.0, 0.16, 100.0, ws::Contact::kUnilateral};
  for (ws::Method m : {ws::Method::kQuasiStatic, ws::Method::kHeunCentral}) {
    ws::SolverOptions options;
    options.method = m;
    options.duration_s = 1;
    CHECK_THROWS_WITH(
        ws::run_case(vehicle, {}, ws::SoftnessLaw{}, options, {"a", 1.0, 2e4, {}}),
        Catch::StartsWith("unilateral contact runs with maccormack or characteristics, not"));
  }
}

TEST_CASE("unilateral contact: a hop takes the ballistic flight time", "[sim][unilateral]") {
  // Launched upward at v0 = 2 (units g / w0) from the height where the spring goes slack:
  // the flight is ballistic, Z = 1 + v0 t - t^2 / 2, and lands after 2 v0. Heun's method is
  // exact on a parabola; the error is the step across each switch of the force. A switch
  // within a step changes the acceleration by da (gravity alone against gravity plus the
  // damper, 2 Gamma |Y| at Z = 1); a second-order step across it errs by at most dt da / 2
  // in Y, so a flight that starts so errs by at most 2 dt da / 2 / g = dt da in time, and
  // the linear interpolation of the crossing by dt^2 max|Z''| / 8 / |Y|. The first flight
  // starts exactly (t = 0, no switch): its bound is the interpolation's. The second starts
  // after a landing (da = 2 Gamma v0) and a contact phase (Heun's error there, second order:
  // bounded by the dt^2 term, measured below 0.2 dt^2 for dt <= 0.02) and a takeoff
  // (da = 2 Gamma v1).
  const double v0 = 2, gamma = 0.1;
  const double v1 = analytic_takeoff_speed(v0, gamma);
  REQUIRE(v1 > 0.5);
  REQUIRE(v1 < v0);  // the damper took energy
  for (double dt : {0.02, 0.01, 0.005}) {
    FlatHop hop(1.0, v0, gamma, dt);
    const Flights f = fly(hop, 2 * v0 + 2 * v1 + 10);
    REQUIRE(f.duration.size() >= 2);
    const double interpolation = dt * dt * (2 + 2 * gamma * v0) / 8 / std::min(v0, v1);
    CHECK(std::fabs(f.duration[0] - 2 * v0) <= interpolation);
    const double tol2 = dt * (2 * gamma * v0 + 2 * gamma * v1) + dt * dt + interpolation;
    const double error2 = std::fabs(f.duration[1] - 2 * v1);
    CHECK(error2 <= tol2);
    // Not the undamped flight: the damper took 1 - (v1 / v0)^2 of the energy.
    CHECK(std::fabs(f.duration[1] - 2 * v0) > 100 * tol2);
  }
}

TEST_CASE("unilateral contact: no energy is created", "[sim][unilateral]") {
  const double v0 = 2, dt = 0.01;
  SECTION("damped: each hop lower than the last, none above the start") {
    FlatHop hop(1.0, v0, 0.1, dt);
    const double start = hop.energy();
    const Flights f = fly(hop, 60);
    REQUIRE(f.energy.size() >= 2);
    CHECK(f.energy.front() == Approx(start).epsilon(1e-12));  // conserved in flight
    for (std::size_t i = 1; i < f.energy.size(); ++i) CHECK(f.energy[i] < f.energy[i - 1]);
    // A step across a switch can err by dt da / 2 in Y: dt da |Y| / 2 in energy.
    CHECK(f.largest_energy <= start + dt * (2 * 0.1 * v0) * v0 / 2);
  }
  SECTION("undamped: every hop as high as the first, to the scheme's error") {
    // Without a damper the force is continuous at a switch (the spring is slack at Z = 1),
    // only its rate jumps; Heun's step on the spring's oscillation gains dt^4 / 4 of its
    // energy a step (|g|^2 = 1 + dt^4 / 4), and the switches' steps err by either sign. The
    // flights' energy drifts by at most 0.55 dt^2 a bounce (measured at dt = 0.005, 0.01,
    // 0.02; either sign, not a systematic gain), bounded at dt^2 a bounce.
    for (double h : {0.02, 0.01, 0.005}) {
      FlatHop hop(1.0, v0, 0.0, h);
      const double start = hop.energy();
      const Flights f = fly(hop, 40);
      REQUIRE(f.duration.size() >= 4);
      for (double d : f.duration) CHECK(std::fabs(d - 2 * v0) <= 1e-3);
      for (std::size_t i = 0; i < f.energy.size(); ++i) {
        CHECK(std::fabs(f.energy[i] - start) <= i * h * h + 1e-12);
      }
    }
  }
}
