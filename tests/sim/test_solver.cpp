// The road model against linear theory, itself (grid convergence), the other solvers, and
// the paper's stated outcomes (docs/model.md §2.4 and §2.6).
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "sim/case_json.h"
#include "sim/detail/contact_kernel.h"
#include "sim/detail/dense_lu.h"
#include "sim/detail/maccormack_kernel.h"
#include "sim/detail/model.h"
#include "sim/linear_theory.h"
#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

struct Setup {
  ws::Vehicle vehicle;
  ws::Road road;
  ws::SoftnessLaw law;
  ws::SolverOptions options;
  ws::Case c;
  ws::CaseResult run() const { return ws::run_case(vehicle, road, law, options, c); }
};

// Least-squares slope of log G against t [s] over samples with t >= t_from.
double log_slope(const ws::CaseResult& r, double t_from) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (r.t_s[k] < t_from) continue;
    const double x = r.t_s[k], y = std::log(r.amplitude_m[k]);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// sigma of docs/model.md §2.6 per dimensionless time unit.
double linear_sigma(double mu, double k, double gamma) {
  const double k2 = k * k;
  return mu * k2 * (1 - k2) / ((1 - k2) * (1 - k2) + 4 * gamma * gamma * k2);
}

// The relative error docs/model.md §2.6 states for a solver at wavenumber k. Quasi-static
// solves the equation sigma is derived from. MacCormack solves the full system, whose Z is
// not only its steady response: that part, which sigma leaves out, is of order mu and grows
// towards the resonance k = 1 (halving mu halves it; 64 to 256 cells hardly moves it).
double linear_tolerance(ws::Method method, double k) {
  if (method == ws::Method::kQuasiStatic) return 1e-3;
  const double from_resonance = std::fabs(k - 1);
  return from_resonance >= 0.35 ? 0.01 : from_resonance >= 0.15 ? 0.03 : 0.06;
}

}  // namespace

TEST_CASE("linear theory: growth and decay rates of G match sigma", "[sim][linear]") {
  const auto method = GENERATE(ws::Method::kMacCormack, ws::Method::kQuasiStatic);
  struct Pair {
    double wavelength_m, damping_kg_s;
  };
  // The wavelength of k = 1, 2 pi v / w0 = 0.628 m; shorter ones decay.
  const ws::Vehicle vehicle;
  const double resonant_m = 2 * std::numbers::pi * vehicle.speed_m_s / vehicle.omega0_rad_s;
  // k = 0.63, 0.63, 0.31 (the 1 % band); 0.79 and 1.26 (decaying, 3 %); and the shipped
  // report's worst three, b = 2e4 at k = 0.8 (3 %), 0.9 and 1.1 (6 %).
  const auto pair = GENERATE_COPY(Pair{1.0, 2e4}, Pair{1.0, 1e5}, Pair{2.0, 5e4}, Pair{0.8, 1e4},
                                  Pair{0.5, 2e4}, Pair{resonant_m / 0.8, 2e4},
                                  Pair{resonant_m / 0.9, 2e4}, Pair{resonant_m / 1.1, 2e4});
  // The design the report's check uses too (sim::linear_check_run); sigma is computed here
  // independently of sim::linear_growth_rate_per_s.
  Setup s;
  s.options.method = method;
  const ws::LinearCheckRun design =
      ws::linear_check_run(s.vehicle, s.road, s.options, pair.wavelength_m, pair.damping_kg_s);
  s.options = design.solver;
  s.road = design.road;
  s.law = design.law;
  s.c = design.c;
  CHECK(s.options.cells == 64);
  CHECK(s.road.initial_amplitude_m == 1e-5);  // F = 1 + H - Z stays positive: linear regime
  const double mu = ws::LinearCheckRun::kMu;
  CHECK(design.c_m_per_Pa_s ==
        Approx(mu * s.vehicle.contact_area_m2 / (s.vehicle.mass_kg * s.vehicle.omega0_rad_s)));

  const double w0 = s.vehicle.omega0_rad_s;
  const double k = 2 * std::numbers::pi * s.vehicle.speed_m_s / (pair.wavelength_m * w0);
  const double gamma = pair.damping_kg_s / (2 * s.vehicle.mass_kg * w0);
  const double sigma_per_s = linear_sigma(mu, k, gamma) * w0;
  CHECK(design.analytic_per_s == Approx(sigma_per_s).epsilon(1e-12));
  CHECK(s.options.duration_s == Approx(2.0 / std::fabs(sigma_per_s)));  // log G changes by 2

  const ws::CaseResult r = s.run();
  const double measured = log_slope(r, design.fit_from_s);  // after the transient
  INFO(ws::to_string(method) << " lambda = " << pair.wavelength_m << " m (k = " << k
                             << "), b = " << pair.damping_kg_s << " kg/s: sigma = " << sigma_per_s
                             << " /s, measured " << measured << " /s, relative error "
                             << measured / sigma_per_s - 1);
  CHECK((pair.wavelength_m < resonant_m) == (sigma_per_s < 0));
  CHECK(std::fabs(measured - sigma_per_s) < linear_tolerance(method, k) * std::fabs(sigma_per_s));
}

TEST_CASE("maccormack converges at second order", "[sim][convergence]") {
  Setup s;  // Table 1 softness, lambda = 1 m; b = 5e4
  s.c = {"convergence", 1.0, 5e4, {10.0}};
  s.options.duration_s = 10.0;
  s.options.outputs = 10;
  s.options.grid = ws::Grid::kPerWavelength;  // the ladder's cells exactly
  auto run = [&](int cells) {
    s.options.cells = cells;
    return s.run();
  };
  const ws::CaseResult r64 = run(64), r128 = run(128), r256 = run(256), ref = run(1024);

  double worst = 0;
  for (std::size_t k = 0; k < r64.amplitude_m.size(); ++k) {
    worst = std::max(worst, std::fabs(r128.amplitude_m[k] / r64.amplitude_m[k] - 1));
  }
  INFO("largest change of G from 64 to 128 cells: " << worst);
  CHECK(worst < 0.02);

  // Profile error at the 64 points all grids share (x = j lambda / 64).
  auto error = [&](const ws::CaseResult& r) {
    const int stride = static_cast<int>(r.snapshots[0].H_m.size()) / 64;
    const int ref_stride = static_cast<int>(ref.snapshots[0].H_m.size()) / 64;
    double e = 0;
    for (int j = 0; j < 64; ++j) {
      e = std::max(
          e, std::fabs(r.snapshots[0].Z_m[j * stride] - ref.snapshots[0].Z_m[j * ref_stride]));
    }
    return e;
  };
  const double e64 = error(r64), e128 = error(r128), e256 = error(r256);
  const double p1 = std::log2(e64 / e128), p2 = std::log2(e128 / e256);
  INFO("errors " << e64 << " " << e128 << " " << e256 << ", observed orders " << p1 << " " << p2);
  CHECK(p1 > 1.6);
  CHECK(p1 < 2.5);
  CHECK(p2 > 1.6);
  CHECK(p2 < 2.5);
}

TEST_CASE("quasi-static agrees with maccormack on the paper's softness", "[sim][agreement]") {
  const double b = GENERATE(5e4, 1e5);
  Setup s;
  s.c = {"agreement", 1.0, b, {}};
  s.options.duration_s = 300;
  s.options.outputs = 30;
  s.options.method = ws::Method::kMacCormack;
  const ws::CaseResult full = s.run();
  s.options.method = ws::Method::kQuasiStatic;
  const ws::CaseResult fast = s.run();
  REQUIRE(full.amplitude_m.size() == fast.amplitude_m.size());
  for (std::size_t k = 0; k < full.amplitude_m.size(); ++k) {
    INFO("b = " << b << " t = " << full.t_s[k] << " s: G " << full.amplitude_m[k] << " vs "
                << fast.amplitude_m[k]);
    CHECK(std::fabs(fast.amplitude_m[k] / full.amplitude_m[k] - 1) < 0.03);
  }
}

TEST_CASE("the paper's outcomes at lambda = 1 m over 1 h", "[sim][paper]") {
  Setup s;
  s.options.method = ws::Method::kQuasiStatic;
  s.options.cells = 128;
  s.c = {"fig9", 1.0, 2e4, {}};
  const ws::CaseResult grows = s.run();
  CHECK(grows.phase == ws::Phase::kCorrugated);
  CHECK(grows.growth_ratio > 1);
  CHECK(grows.half_amplitude_time_s == -1);

  s.c = {"fig10", 1.0, 1e5, {}};
  const ws::CaseResult flattens = s.run();
  CHECK(flattens.phase == ws::Phase::kFlattened);
  CHECK(flattens.growth_ratio < 0.5);
  CHECK(flattens.half_amplitude_time_s > 0);
  CHECK(flattens.half_amplitude_time_s < 3600);

  // docs/model.md §2.4 a: read as the settlement H - H0, the law does not flatten b = 1e5.
  s.road.softness_argument = ws::SoftnessArgument::kSettlement;
  const ws::CaseResult settlement = s.run();
  CHECK(settlement.phase != ws::Phase::kFlattened);
  CHECK(settlement.growth_ratio > 1);
}

TEST_CASE("quasi-static: the outputs do not cut its stiff steps, and are interpolated to rtol",
          "[sim][outputs]") {
  // The paper's 1 h case, stiff after its first minutes (the Rosenbrock handover).
  Setup s;
  s.options.method = ws::Method::kQuasiStatic;
  s.options.cells = 128;
  s.c = {"fig9", 1.0, 2e4, {}};
  s.options.outputs = 6;
  const ws::CaseResult few = s.run();
  s.options.outputs = 120;
  const ws::CaseResult many = s.run();
  // 20 times the outputs, the same steps but for the transient's few (each output the
  // explicit start-up passes still ends a step): cut at every output, the stiff part alone
  // would take at least 100 more.
  CHECK(many.stats.steps >= few.stats.steps);
  CHECK(many.stats.steps <= few.stats.steps + 10);
  // G at the common times, one run's interpolated where the other's steps end: within a tenth
  // of the tolerance (rtol 1e-6 relative to max |H|; measured at most 7e-9).
  REQUIRE(few.t_s.size() == 7);
  for (std::size_t k = 1; k < few.t_s.size(); ++k) {
    const std::size_t m = 20 * k;
    REQUIRE(many.t_s[m] == Approx(few.t_s[k]));
    INFO("t = " << few.t_s[k] << " s");
    CHECK(std::fabs(many.amplitude_m[m] / few.amplitude_m[k] - 1) < 1e-7);
  }
  CHECK(many.growth_ratio == Approx(few.growth_ratio).epsilon(1e-6));
}

TEST_CASE("heun-central blows up and says where", "[sim][heun]") {
  Setup s;
  s.options.method = ws::Method::kHeunCentral;
  s.options.duration_s = 60;
  s.c = {"heun", 1.0, 2e4, {}};
  try {
    s.run();
    FAIL("heun-central returned a result");
  } catch (const ws::SolverError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("heun-central scheme went unstable at t = ") == 0);
    CHECK(what.find(" s (step ") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("outputs: times, snapshots, JSON", "[sim][outputs]") {
  const auto method = GENERATE(ws::Method::kMacCormack, ws::Method::kQuasiStatic);
  Setup s;
  s.options.method = method;
  s.options.duration_s = 20;
  s.options.outputs = 4;
  s.c = {"out", 1.0, 2e4, {0.0, 7.25, 20.0}};
  // The default grid rule: 64 x 1 m / 0.628 m = 101.9, rounded up to 104 cells.
  const std::size_t n = 104;
  const ws::CaseResult r = s.run();
  REQUIRE(r.t_s.size() == 5);
  CHECK(r.t_s.front() == 0.0);
  CHECK(r.t_s.back() == 20.0);
  CHECK(r.amplitude_m[0] == Approx(0.02).epsilon(1e-3));  // 2 h0, sampled on the grid
  CHECK(r.trend_ratio == r.amplitude_m.back() / r.amplitude_m[1]);
  CHECK(r.growth_ratio == r.amplitude_m.back() / r.amplitude_m[0]);
  REQUIRE(r.snapshots.size() == 3);
  CHECK(r.snapshots[1].t_s == 7.25);
  CHECK(r.snapshots[0].x_m.size() == n);
  CHECK(r.snapshots[0].x_m[n / 2] == Approx(0.5));
  if (method == ws::Method::kMacCormack) {
    CHECK(r.snapshots[0].H_m == r.snapshots[0].Z_m);  // the vehicle starts on the road
  }
  const auto [lo, hi] = std::minmax_element(r.snapshots[2].H_m.begin(), r.snapshots[2].H_m.end());
  CHECK(*hi - *lo == Approx(r.amplitude_m.back()));  // the last snapshot is the last sample
  CHECK(r.stats.steps > 0);
  CHECK(r.stats.cell_updates == static_cast<long long>(n) * r.stats.steps);

  const nlohmann::json j = ws::case_to_json(s.vehicle, s.road, s.law, s.options, s.c, r);
  for (const char* key : {"case", "solver", "parameters", "t_s", "amplitude_m", "mean_height_m",
                          "phase", "growth_ratio", "snapshots", "stats"}) {
    CHECK(j.contains(key));
  }
  CHECK(j["solver"] == ws::to_string(method));
  CHECK(j["parameters"]["wavelength_m"] == 1.0);
  // The rule and its two counts as configured, and the cells the run used.
  CHECK(j["parameters"]["grid"] == "resonance");
  CHECK(j["parameters"]["cells_per_wavelength"] == 64);
  CHECK(j["parameters"]["resonance_cells"] == 64);
  CHECK(j["parameters"]["cells"] == n);
  CHECK(j["snapshots"][1]["H_m"].size() == n);
  CHECK(j["stats"]["cell_updates"] == r.stats.cell_updates);

  ws::CaseResult bad = r;
  bad.amplitude_m[2] = std::nan("");
  CHECK_THROWS_AS(ws::case_to_json(s.vehicle, s.road, s.law, s.options, s.c, bad), ws::SolverError);
}

TEST_CASE("outputs: the paper's grid is 64 cells per wavelength at every wavelength",
          "[sim][outputs]") {
  Setup s;
  s.options.method = ws::Method::kQuasiStatic;
  s.options.grid = ws::Grid::kPerWavelength;
  s.options.duration_s = 20;
  s.options.outputs = 4;
  s.c = {"out", 2.0, 2e4, {20.0}};
  const ws::CaseResult r = s.run();
  CHECK(r.snapshots[0].x_m.size() == 64);
  CHECK(r.amplitude_m[0] == Approx(0.02).epsilon(1e-3));
  const nlohmann::json j = ws::case_to_json(s.vehicle, s.road, s.law, s.options, s.c, r);
  CHECK(j["parameters"]["grid"] == "per-wavelength");
  CHECK(j["parameters"]["cells_per_wavelength"] == 64);
  CHECK(j["parameters"]["cells"] == 64);

  s.options.grid = ws::Grid::kResonance;  // 64 x 2 m / 0.628 m = 203.7: 208
  const ws::CaseResult resolved = s.run();
  CHECK(resolved.snapshots[0].x_m.size() == 208);
  CHECK(ws::case_to_json(s.vehicle, s.road, s.law, s.options, s.c,
                         resolved)["parameters"]["cells"] == 208);
}

TEST_CASE("a snapshot time outside the run is refused", "[sim][outputs]") {
  Setup s;
  s.options.duration_s = 10;
  s.c = {"late", 1.0, 2e4, {11.0}};
  CHECK_THROWS_AS(s.run(), std::invalid_argument);
  s.c.snapshots_s = {-1.0};
  CHECK_THROWS_AS(s.run(), std::invalid_argument);
}

TEST_CASE("the AVX2 and baseline kernels give the same bits", "[sim][kernel]") {
  namespace d = ws::detail;
  if (d::maccormack_kernel() == &d::maccormack_steps_baseline) {
    SUCCEED("no AVX2 on this CPU: only the baseline kernel runs");
    return;
  }
  Setup s;
  s.c = {"bits", 1.0, 2e4, {}};
  const d::Model m = d::make_model(s.vehicle, s.road, s.law, s.options, s.c);
  auto advance = [&](d::MacCormackKernel kernel) {
    d::MacCormackStorage storage(m.H0);
    const d::MacCormackArrays a = storage.arrays();
    const double dt = 0.5 * m.dx;
    kernel(a, {dt, dt / m.dx, 2 * m.gamma, 2 * m.gamma * dt / m.dx, m.softness}, 5000);
    return storage.v;
  };
  CHECK(advance(&d::maccormack_steps_avx2) == advance(&d::maccormack_steps_baseline));
  // Unilateral contact (docs/model.md §2.11): fig9's tyre leaves the road within these steps,
  // so both branches of the select run.
  const std::vector<double> avx2 = advance(&d::maccormack_unilateral_steps_avx2);
  CHECK(avx2 == advance(&d::maccormack_unilateral_steps_baseline));
  CHECK(avx2 != advance(&d::maccormack_steps_avx2));
}

TEST_CASE("the quasi-static contact kernels' AVX2 and baseline builds give the same bits",
          "[sim][kernel]") {
  namespace d = ws::detail;
  if (d::contact_kernels().vehicle == &d::contact_rates_baseline) {
    SUCCEED("no AVX2 on this CPU: only the baseline kernels run");
    return;
  }
  Setup s;
  s.c = {"bits", 1.0, 2e4, {}};
  const d::Model m = d::make_model(s.vehicle, s.road, s.law, s.options, s.c);
  const int n = m.cells;
  // Z around H + 1, so that F = 1 + H - Z takes both signs: the kink and both softness lines.
  std::vector<double> Z(n);
  for (int j = 0; j < n; ++j) Z[j] = 1.0 + m.H0[j] + 0.3 * std::sin(0.7 * j);
  const double* H = m.H0.data();
  const double* shift = m.softness_shift.data();
  using Out = std::vector<double>;
  auto rates = [&](d::ContactRates f) {
    Out dH(n);
    f(n, H, Z.data(), shift, m.softness, dH.data());
    return dH;
  };
  auto class_rates = [&](d::ContactClassRates f) {
    Out dH(n, 0.25);
    f(n, H, Z.data(), shift, m.softness, 1.7, dH.data());
    return dH;
  };
  auto linearised = [&](d::ContactLinearised f) {
    Out dH(n), diag(n), coupling(n);
    f(n, H, Z.data(), shift, m.softness, 0.4, dH.data(), diag.data(), coupling.data());
    return std::vector<Out>{dH, diag, coupling};
  };
  auto class_linearised = [&](d::ContactClassLinearised f) {
    Out dH(n, 0.25), diag(n, -0.5), coupling(n);
    f(n, H, Z.data(), shift, m.softness, 1.7, 0.4, dH.data(), diag.data(), coupling.data());
    return std::vector<Out>{dH, diag, coupling};
  };
  const Out pressed = rates(&d::contact_rates_baseline);
  CHECK(std::count(pressed.begin(), pressed.end(), 0.0) > 0);  // cells out of contact
  CHECK(std::count(pressed.begin(), pressed.end(), 0.0) < n);
  CHECK(rates(&d::contact_rates_avx2) == pressed);
  CHECK(class_rates(&d::contact_class_rates_avx2) == class_rates(&d::contact_class_rates_baseline));
  const std::vector<Out> jacobian = linearised(&d::contact_linearised_baseline);
  CHECK(jacobian[0] == pressed);  // the same dH/dt as the rates
  CHECK(linearised(&d::contact_linearised_avx2) == jacobian);
  CHECK(class_linearised(&d::contact_class_linearised_avx2) ==
        class_linearised(&d::contact_class_linearised_baseline));
}

TEST_CASE("the quasi-static rates skip the blocks out of contact with the plain loop's bits",
          "[sim][kernel]") {
  namespace d = ws::detail;
  Setup s;
  s.c = {"gap", 1.0, 2e4, {}};
  const d::Model m = d::make_model(s.vehicle, s.road, s.law, s.options, s.c);
  const int n = m.cells;  // 104: 13 blocks of 8
  // As on the road: F <= 0 over a contiguous stretch (40 % of it, whole blocks and parts of
  // two), F > 0 elsewhere; a touching cell alone in a block of untouched ones.
  std::vector<double> Z(n);
  for (int j = 0; j < n; ++j) {
    const bool gap = j >= 21 && j < 21 + 2 * n / 5;
    Z[j] = 1.0 + m.H0[j] + (gap ? 0.2 : -0.2) * (1.0 + 0.5 * std::sin(0.7 * j));
  }
  Z[45] = m.H0[45];  // F = 1 inside the gap
  const double* H = m.H0.data();
  const double* shift = m.softness_shift.data();
  // Bit for bit, -0.0 apart from +0.0.
  auto bits = [](const std::vector<double>& v) {
    std::vector<std::uint64_t> b(v.size());
    std::memcpy(b.data(), v.data(), v.size() * sizeof(double));
    return b;
  };
  const d::ContactKernels kernels[] = {
      d::contact_kernels(),
      {&d::contact_rates_baseline, &d::contact_class_rates_baseline,
       &d::contact_linearised_baseline, &d::contact_class_linearised_baseline}};
  for (const d::ContactKernels& k : kernels) {
    std::vector<double> dH(n), lin_dH(n), diag(n), coupling(n);
    k.vehicle(n, H, Z.data(), shift, m.softness, dH.data());
    k.vehicle_linearised(n, H, Z.data(), shift, m.softness, 0.4, lin_dH.data(), diag.data(),
                         coupling.data());
    CHECK(std::count(dH.begin(), dH.end(), 0.0) == 2 * n / 5 - 1);
    CHECK(std::signbit(dH[30]));      // -(mu * 0)
    CHECK(bits(dH) == bits(lin_dH));  // the linearisation's loop has no blocks
    std::vector<double> class_dH(n, 0.25), class_lin(n, 0.25);
    class_dH[30] = -0.0;
    class_lin[30] = -0.0;
    k.add_class(n, H, Z.data(), shift, m.softness, 1.0, class_dH.data());
    k.add_class_linearised(n, H, Z.data(), shift, m.softness, 1.0, 0.4, class_lin.data(),
                           diag.data(), coupling.data());
    CHECK(class_dH[30] == 0.0);
    CHECK(std::signbit(class_dH[30]));  // left as it was
    CHECK(bits(class_dH) == bits(class_lin));
    // A NaN height in a block out of contact: dH is NaN there, as in the plain loop.
    std::vector<double> H_nan(m.H0);
    H_nan[33] = std::nan("");
    k.vehicle(n, H_nan.data(), Z.data(), shift, m.softness, dH.data());
    CHECK(std::isnan(dH[33]));
    CHECK(std::signbit(dH[34]));
  }
}

TEST_CASE("the stiff block's dense LU solves with partial pivoting", "[sim][kernel]") {
  namespace d = ws::detail;
  // 29 rows, as on the paper's grid, the first pivot zero: pivoting must swap rows.
  const int m = 29;
  std::vector<double> a(m * m);
  for (int i = 0; i < m; ++i) {
    for (int q = 0; q < m; ++q) a[i * m + q] = std::sin(1.3 * i + 0.7 * q * q) + (i == q ? 3 : 0);
  }
  a[0] = 0.0;
  std::vector<double> x(m), b(m, 0.0);
  for (int q = 0; q < m; ++q) x[q] = std::cos(0.9 * q);
  for (int i = 0; i < m; ++i) {
    for (int q = 0; q < m; ++q) b[i] += a[i * m + q] * x[q];
  }
  std::vector<double> lu = a;
  std::vector<int> piv(m);
  d::lu_factor(lu.data(), m, piv.data());
  CHECK(piv[0] != 0);
  d::lu_solve(lu.data(), m, piv.data(), b.data());
  double worst = 0;
  for (int q = 0; q < m; ++q) worst = std::max(worst, std::fabs(b[q] - x[q]));
  CHECK(worst < 1e-10);  // without the row swap the zero pivot gives NaN
  // One row (a block of one stiff cell), and two.
  double one[1] = {4.0}, rhs[1] = {2.0};
  d::lu_factor(one, 1, piv.data());
  d::lu_solve(one, 1, piv.data(), rhs);
  CHECK(rhs[0] == 0.5);
  double two[4] = {1.0, 2.0, 3.0, 4.0}, rhs2[2] = {5.0, 6.0};  // x = (-4, 4.5)
  d::lu_factor(two, 2, piv.data());
  CHECK(piv[0] == 1);
  d::lu_solve(two, 2, piv.data(), rhs2);
  CHECK(std::fabs(rhs2[0] + 4.0) < 1e-14);
  CHECK(std::fabs(rhs2[1] - 4.5) < 1e-14);
}

TEST_CASE("fast_exp matches std::exp", "[sim][kernel]") {
  for (double x = -700; x <= 700; x += 0.37) {
    CHECK(std::fabs(ws::detail::fast_exp(x) / std::exp(x) - 1) < 1e-15);
  }
}
