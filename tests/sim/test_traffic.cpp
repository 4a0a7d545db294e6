// Mixed traffic (sim::run_traffic, docs/model.md §2.9): classes of vehicles, each with its
// own speed, damping, softness and share, settling one road.
#include "catch.h"

#include <cmath>
#include <numbers>

#include "sim/grid.h"
#include "sim/linear_theory.h"
#include "sim/solver.h"
#include "sim/traffic.h"

namespace ws = washboard::sim;

namespace {

// Least-squares slope of ln G against t over the outputs at t >= from_s.
double log_slope(const ws::CaseResult& r, double from_s) {
  return ws::measured_growth_rate_per_s(r, from_s);
}

// The paper's car, and a truck: five times the mass on 0.4 m^2, slower and stiffer.
ws::VehicleClass car(double share) {
  ws::VehicleClass k;
  k.name = "car";
  k.damping_kg_s = 2e4;
  k.share = share;
  return k;
}

ws::VehicleClass truck(double share) {
  ws::VehicleClass k;
  k.name = "truck";
  k.vehicle = {5000.0, 6.0, 0.4, 70.0};
  k.damping_kg_s = 6e4;
  k.share = share;
  return k;
}

}  // namespace

TEST_CASE("two identical classes of shares 0.3 and 0.7 are one vehicle", "[sim][traffic]") {
  const ws::Method method = GENERATE(ws::Method::kQuasiStatic, ws::Method::kMacCormack);
  ws::SolverOptions options;
  options.method = method;
  options.duration_s = method == ws::Method::kMacCormack ? 300.0 : 3600.0;
  options.outputs = 20;
  const ws::Case c{"fig9", 1.0, 2e4, {0.0, options.duration_s}};
  const ws::Road road;
  // Table 1 ten times softer, so that the short maccormack run changes G by percents.
  ws::SoftnessLaw law;
  law.gamma_a += 1;
  law.gamma_b += 1;
  const ws::CaseResult one = ws::run_case(ws::Vehicle{}, road, law, options, c);
  std::vector<ws::VehicleClass> traffic{car(0.3), car(0.7)};
  for (ws::VehicleClass& k : traffic) k.law = law;
  const ws::CaseResult two = ws::run_traffic(traffic, road, options, c);
  REQUIRE(one.amplitude_m.size() == two.amplitude_m.size());
  double worst = 0;
  for (std::size_t k = 0; k < one.amplitude_m.size(); ++k) {
    worst = std::max(worst, std::fabs(two.amplitude_m[k] / one.amplitude_m[k] - 1));
  }
  INFO(ws::to_string(method) << ": largest relative difference of G " << worst);
  // exp(x + ln 0.3) + exp(x + ln 0.7) is exp(x) to rounding: maccormack's fixed steps keep
  // that (measured 0: H within 7e-18 m); the quasi-static solver's adaptive steps (rtol 1e-6)
  // follow the rounding to other step sizes (measured 1.4e-9). A mixture step that mixed up
  // a class's terms would be off by far more.
  CHECK(worst < (method == ws::Method::kMacCormack ? 1e-12 : 1e-8));
  INFO("G(T) / G(0) = " << one.growth_ratio);
  CHECK(std::fabs(one.growth_ratio - 1) > 0.01);  // it moved
  CHECK(two.snapshots.back().Z_m.size() == one.snapshots.back().Z_m.size());
  CHECK(two.phase == one.phase);
}

TEST_CASE("a mixture grows at the share-weighted sum of its classes' rates", "[sim][traffic]") {
  const ws::Method method = GENERATE(ws::Method::kQuasiStatic, ws::Method::kMacCormack);
  // The linear regime of the single-vehicle check (sim::linear_check_run): constant softness,
  // 10 um, 64 cells over 1 m; the car at k = 0.63, the truck at k = 0.54, both growing.
  ws::SolverOptions base;
  base.method = method;
  const ws::LinearCheckRun design = ws::linear_check_run(ws::Vehicle{}, {}, base, 1.0, 2e4);
  const double share = GENERATE(0.0, 0.3, 1.0);
  std::vector<ws::VehicleClass> traffic{car(1.0 - share), truck(share)};
  if (share == 0.0) traffic.pop_back();
  if (share == 1.0) traffic.erase(traffic.begin());
  for (ws::VehicleClass& k : traffic) k.law = design.law;
  const double sigma = ws::linear_growth_rate_per_s(traffic, design.c_m_per_Pa_s, 1.0);
  const double car_sigma = ws::linear_growth_rate_per_s({car(1.0)}, design.c_m_per_Pa_s, 1.0);
  const double truck_sigma = ws::linear_growth_rate_per_s({truck(1.0)}, design.c_m_per_Pa_s, 1.0);
  REQUIRE(car_sigma > 0);
  REQUIRE(truck_sigma > 0);
  CHECK(sigma == Approx((1 - share) * car_sigma + share * truck_sigma).epsilon(1e-12));

  ws::SolverOptions options = design.solver;
  options.duration_s = 2.0 / sigma;  // ln G changes by 2
  const ws::CaseResult r = ws::run_traffic(traffic, design.road, options, design.c);
  const double measured = log_slope(r, 0.25 * options.duration_s);
  INFO(ws::to_string(method) << ", truck share " << share << ": sigma " << sigma << " /s (car "
                             << car_sigma << ", truck " << truck_sigma << "), measured " << measured
                             << " /s, relative error " << measured / sigma - 1);
  CHECK(std::fabs(measured / sigma - 1) < 0.01);
}

TEST_CASE("a traffic's grid and step resolve its most demanding class", "[sim][traffic]") {
  // The truck's resonance wavelength 2 pi 6 / 70 = 0.539 m is shorter than the car's 0.628 m.
  const ws::Vehicle envelope = ws::envelope_vehicle({car(0.5), truck(0.5)});
  CHECK(envelope.speed_m_s == 10.0);
  CHECK(ws::resonance_wavelength_m(envelope) ==
        Approx(2 * std::numbers::pi * 6.0 / 70.0).epsilon(1e-15));
  const ws::Vehicle one = ws::envelope_vehicle({truck(1.0)});
  CHECK(one.speed_m_s == 6.0);
  CHECK(one.omega0_rad_s == 70.0);

  ws::SolverOptions options;
  options.method = ws::Method::kHeunCentral;
  CHECK_THROWS_AS(ws::run_traffic({car(0.5), truck(0.5)}, {}, options, {"x", 1.0, 2e4, {}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(ws::run_traffic({}, {}, options, {"x", 1.0, 2e4, {}}), std::invalid_argument);
}

TEST_CASE("a speed distribution as Gauss-Hermite classes", "[sim][traffic]") {
  // Five nodes integrate the normal's moments up to the ninth exactly.
  const ws::SpeedClasses five = ws::gauss_hermite_speeds(10.0, 2.0, 5);
  REQUIRE(five.nodes.size() == 5);
  CHECK(five.dropped == 0);
  double m0 = 0, m1 = 0, m2 = 0, m4 = 0;
  for (const ws::SpeedNode& n : five.nodes) {
    const double d = n.speed_m_s - 10.0;
    m0 += n.weight, m1 += n.weight * n.speed_m_s, m2 += n.weight * d * d;
    m4 += n.weight * d * d * d * d;
  }
  CHECK(m0 == Approx(1.0).epsilon(1e-14));
  CHECK(m1 == Approx(10.0).epsilon(1e-14));
  CHECK(m2 == Approx(4.0).epsilon(1e-13));
  CHECK(m4 == Approx(3 * 16.0).epsilon(1e-12));  // 3 sd^4
  CHECK(five.nodes[2].speed_m_s == Approx(10.0).epsilon(1e-14));
  CHECK(five.nodes[2].weight == Approx(8.0 / 15.0).epsilon(1e-13));  // the middle of five
  // The outer nodes at +-2.0202 (x_k of H_5) times sqrt(2) sd: 10 +- 5.714 m/s.
  CHECK(five.nodes[4].speed_m_s == Approx(10.0 + std::sqrt(2.0) * 2 * 2.0201828704560856));

  // sd as large as the mean: nodes at or below zero are dropped, the rest renormalised.
  const ws::SpeedClasses wide = ws::gauss_hermite_speeds(10.0, 10.0, 5);
  CHECK(wide.dropped == 2);
  // What they carried: the two lowest nodes' weights of five (0.0113 + 0.2221 = 0.2333).
  CHECK(five.dropped_weight == 0.0);
  CHECK(wide.dropped_weight == Approx(five.nodes[0].weight + five.nodes[1].weight).epsilon(1e-13));
  CHECK(wide.dropped_weight == Approx(0.2333).margin(5e-5));
  REQUIRE(wide.nodes.size() == 3);
  double sum = 0;
  for (const ws::SpeedNode& n : wide.nodes) {
    CHECK(n.speed_m_s > 0);
    sum += n.weight;
  }
  CHECK(sum == Approx(1.0).epsilon(1e-14));
  const ws::SpeedClasses one = ws::gauss_hermite_speeds(10.0, 2.0, 1);
  REQUIRE(one.nodes.size() == 1);
  CHECK(one.nodes[0].speed_m_s == Approx(10.0).epsilon(1e-15));
  CHECK(one.nodes[0].weight == 1.0);
}

TEST_CASE("a speed distribution leaves out its negligible nodes, which set the grid",
          "[sim][traffic]") {
  // 64 nodes of N(10, 2^2): 19 at or below 0 m/s, and the slowest above it at 0.0598 m/s
  // with a weight of 7.1e-7, whose resonance wavelength (2 pi 0.06 / 100 = 3.8 mm) set the
  // grid of the whole traffic: 17160 cells per metre of road.
  const ws::SpeedClasses many = ws::gauss_hermite_speeds(10.0, 2.0, 64);
  CHECK(many.dropped == 19);
  CHECK(many.negligible > 0);
  CHECK(many.negligible_weight > 0);
  CHECK(many.negligible_weight < many.negligible * ws::kNegligibleSpeedWeight);
  REQUIRE(many.nodes.size() == 64u - many.dropped - many.negligible);
  double sum = 0, mean = 0;
  for (const ws::SpeedNode& n : many.nodes) {
    CHECK(n.weight * (1 - many.negligible_weight - many.dropped_weight) >=
          ws::kNegligibleSpeedWeight);
    sum += n.weight;
    mean += n.weight * n.speed_m_s;
  }
  CHECK(sum == Approx(1.0).epsilon(1e-14));
  // Leaving out less than 64e-6 of the weight moves the mean by less than that times the
  // nodes' spread (within 11 sd of the mean).
  CHECK(mean == Approx(10.0).margin(64e-6 * 22));
  // The slowest class kept: N(10, 2^2) has 1e-6 of its weight below 0.5 m/s.
  CHECK(many.nodes.front().speed_m_s > 0.3);
  CHECK(many.nodes.front().speed_m_s < 1.5);
  std::vector<ws::VehicleClass> traffic;
  for (const ws::SpeedNode& n : many.nodes) {
    ws::VehicleClass k;
    k.vehicle.speed_m_s = n.speed_m_s;
    k.share = n.weight;
    traffic.push_back(k);
  }
  ws::SolverOptions options;
  const int cells = ws::grid_cells(ws::envelope_vehicle(traffic), options, 1.0);
  CHECK(cells < 17160 / 5);
  CHECK(cells > 104);  // one vehicle at 10 m/s: 104
  // Five nodes carry at least 1 % each: none is negligible.
  CHECK(ws::gauss_hermite_speeds(10.0, 2.0, 5).negligible == 0);
}

TEST_CASE("a quasi-static mixture runs on any cell count", "[sim][traffic]") {
  // 9 cells: FFT buffers of sizes that are no multiple of the SIMD width (maccormack's own
  // stability limit refuses so coarse a grid; the budget says so before a run).
  ws::SolverOptions options;
  options.method = ws::Method::kQuasiStatic;
  options.grid = ws::Grid::kPerWavelength;
  options.cells = 9;
  options.duration_s = 60;
  options.outputs = 4;
  const ws::Case c{"odd", 1.0, 2e4, {}};
  const ws::CaseResult one = ws::run_case(ws::Vehicle{}, {}, ws::SoftnessLaw{}, options, c);
  const ws::CaseResult two = ws::run_traffic({car(0.5), car(0.5)}, {}, options, c);
  for (std::size_t k = 0; k < one.amplitude_m.size(); ++k) {
    CHECK(two.amplitude_m[k] == Approx(one.amplitude_m[k]).epsilon(1e-9));
  }
}

TEST_CASE("a stiff mixture is handed to the implicit integrator and equals one vehicle",
          "[sim][traffic][stiff]") {
  // The stiff custom law of the run-control tests (10^12 times Table 1 at the crest), on 64
  // cells where the implicit integrator takes over: two identical classes of shares 0.3 and
  // 0.7 are the one vehicle, through the handover and backward Euler's Newton iterations.
  const ws::SoftnessLaw stiff{1.084, 1.277, -6.078, -5.223};
  ws::SolverOptions options;
  options.method = ws::Method::kQuasiStatic;
  options.grid = ws::Grid::kPerWavelength;
  options.duration_s = 900;
  options.outputs = 15;
  const ws::Case c{"fig10", 1.0, 1e5, {}};
  const ws::CaseResult one = ws::run_case(ws::Vehicle{}, {}, stiff, options, c);
  std::vector<ws::VehicleClass> traffic{car(0.3), car(0.7)};
  for (ws::VehicleClass& k : traffic) {
    k.law = stiff;
    k.damping_kg_s = c.damping_kg_s;
  }
  const ws::CaseResult two = ws::run_traffic(traffic, {}, options, c);
  INFO("steps " << one.stats.steps << " and " << two.stats.steps);
  CHECK(two.phase == one.phase);
  CHECK(two.stats.steps < 20000);  // not the explicit step's collapse
  REQUIRE(two.amplitude_m.size() == one.amplitude_m.size());
  for (std::size_t k = 0; k < one.amplitude_m.size(); ++k) {
    // Both first order in time at rtol 1e-6 relative to max |H| = G(0) / 2, with different
    // rounding in the sum over classes: within the error each keeps.
    CHECK(two.amplitude_m[k] == Approx(one.amplitude_m[k]).margin(1e-5 * one.amplitude_m[0]));
  }
}
