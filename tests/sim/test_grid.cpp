// The grid rule (sim/grid.h, docs/model.md §2.4 f): how many cells a run gets, and that the
// default rule's results do not move when the grid is refined by 2, at the corners of the
// report's phase map and at the cell where the paper's grid made the two solvers disagree.
#include "catch.h"

#include <cmath>
#include <numbers>
#include <string>

#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

ws::SolverOptions rule(ws::Grid grid, int cells = 64, int resonance_cells = 64) {
  ws::SolverOptions options;
  options.grid = grid;
  options.cells = cells;
  options.resonance_cells = resonance_cells;
  return options;
}

// The default rule's options with both counts doubled: the grid refined by 2.
ws::SolverOptions refined(ws::SolverOptions options) {
  options.cells *= 2;
  options.resonance_cells *= 2;
  return options;
}

ws::CaseResult run(const ws::SolverOptions& options, ws::SoftnessArgument argument,
                   double wavelength_m, double damping_kg_s) {
  ws::Road road;
  road.softness_argument = argument;
  return ws::run_case({}, road, {}, options, {"grid", wavelength_m, damping_kg_s, {}});
}

int largest_prime_factor(int n) {
  int largest = 1;
  for (int p = 2; p * p <= n; ++p) {
    while (n % p == 0) {
      largest = p;
      n /= p;
    }
  }
  return n > 1 ? n : largest;
}

const char* name(ws::SoftnessArgument argument) {
  return argument == ws::SoftnessArgument::kHeight ? "height" : "settlement";
}

}  // namespace

TEST_CASE("grid_cells: per-wavelength is the configured cells at every wavelength", "[sim][grid]") {
  const ws::Vehicle car;
  for (const double wavelength_m : {0.1, 0.4, 1.0, 2.0, 10.0}) {
    CHECK(ws::grid_cells(car, rule(ws::Grid::kPerWavelength), wavelength_m) == 64);
    CHECK(ws::grid_cells(car, rule(ws::Grid::kPerWavelength, 100), wavelength_m) == 100);
  }
  CHECK(std::string(ws::to_string(ws::Grid::kPerWavelength)) == "per-wavelength");
  CHECK(std::string(ws::to_string(ws::Grid::kResonance)) == "resonance");
  CHECK(ws::SolverOptions{}.grid == ws::Grid::kResonance);  // the default
}

TEST_CASE("grid_cells: the resonance rule resolves 2 pi v / omega0", "[sim][grid]") {
  const ws::Vehicle car;  // v = 10 m/s, omega0 = 100 rad/s
  const double resonance_m = 2 * std::numbers::pi * 10.0 / 100.0;
  CHECK(ws::resonance_wavelength_m(car) == Approx(resonance_m).epsilon(1e-15));
  CHECK(resonance_m == Approx(0.6283).epsilon(1e-4));
  const ws::SolverOptions resonance = rule(ws::Grid::kResonance);

  // 64 x 1 / 0.628 = 101.9 and 64 x 2 / 0.628 = 203.7, rounded up to multiples of 8
  // (104 = 8 x 13, 208 = 16 x 13: FFTW has a codelet for 13).
  CHECK(ws::grid_cells(car, resonance, 1.0) == 104);
  CHECK(ws::grid_cells(car, resonance, 2.0) == 208);
  // 180.4 and 135.4: not 184 = 8 x 23 and 136 = 8 x 17, whose FFTs FFTW does by a generic
  // O(p^2) DFT, but the next multiples of 8 with no prime factor above 13.
  CHECK(ws::grid_cells(car, resonance, 1.771) == 192);
  CHECK(ws::grid_cells(car, resonance, 1.329) == 144);
  // No longer than the resonance wavelength: the road's own 64 cells are the finer grid.
  CHECK(ws::grid_cells(car, resonance, 0.4) == 64);
  CHECK(ws::grid_cells(car, resonance, 0.6) == 64);
  CHECK(ws::grid_cells(car, resonance, resonance_m) == 64);

  for (double wavelength_m = 0.1; wavelength_m < 10; wavelength_m *= 1.07) {
    INFO("lambda = " << wavelength_m << " m");
    const int n = ws::grid_cells(car, resonance, wavelength_m);
    const double wanted = 64 * wavelength_m / resonance_m;
    CHECK(n >= 64);
    CHECK(n >= wanted);
    if (n > 64) {
      CHECK(n % 8 == 0);
      CHECK(largest_prime_factor(n) <= 13);
      // The smallest such multiple of 8 that is enough.
      for (int smaller = n - 8; smaller >= wanted; smaller -= 8) {
        CHECK(largest_prime_factor(smaller) > 13);
      }
    }
  }

  // The larger of the two counts: cells = 256 outbids the resonance at 2 m, and a count that
  // is not a multiple of 8 is kept as given where it wins.
  CHECK(ws::grid_cells(car, rule(ws::Grid::kResonance, 256), 2.0) == 256);
  CHECK(ws::grid_cells(car, rule(ws::Grid::kResonance, 100), 0.5) == 100);
  CHECK(ws::grid_cells(car, rule(ws::Grid::kResonance, 100), 1.0) == 104);
  CHECK(ws::grid_cells(car, rule(ws::Grid::kResonance, 64, 128), 1.0) == 208);
}

TEST_CASE("grid_cells: a faster car halves the resonance cells needed", "[sim][grid]") {
  ws::Vehicle fast;
  fast.speed_m_s = 20;  // resonance wavelength 1.257 m
  const ws::SolverOptions resonance = rule(ws::Grid::kResonance);
  CHECK(ws::resonance_wavelength_m(fast) == Approx(2 * ws::resonance_wavelength_m({})));
  CHECK(ws::grid_cells({}, resonance, 2.0) == 208);
  CHECK(ws::grid_cells(fast, resonance, 2.0) == 104);
  CHECK(ws::grid_cells(fast, resonance, 1.0) == 64);  // shorter than its resonance
  ws::Vehicle stiff;
  stiff.omega0_rad_s = 200;  // a stiffer spring: resonance at 0.314 m
  CHECK(ws::grid_cells(stiff, resonance, 1.0) == 208);
}

TEST_CASE("the grid rule converges at the map's corners", "[sim][grid][convergence]") {
  // Quasi-static over the run the report's map uses (1 h); the corners of the default map.
  // Measured G(T)/G(0), default rule -> refined by 2, height reading: lambda = 0.4 m (64 ->
  // 128 cells) 0.0049336 -> 0.0049336 (b = 5e3), 0.0050845 -> 0.0050847 (b = 2e5); lambda =
  // 2 m (208 -> 408 cells) 0.76728 -> 0.76514 (2.8e-3, b = 5e3), 0.0056721 -> 0.0056721
  // (b = 2e5). The settlement reading: within 1e-5 but at lambda = 0.4 m, b = 2e5, where
  // the rule's 64 cells (the road's own count: it is shorter than the resonance wavelength)
  // give 0.58516 and 128 give 0.59122 (1.04e-2); 256..2048 cells give 0.5912..0.5921.
  // Convergence at lambda = 2 m, b = 5e3 is not monotone either: 0.7751 / 0.7495 / 0.7624 /
  // 0.7687 / 0.7719 / 0.7719 at 64 / 128 / 256 / 512 / 1024 / 2048 cells per wavelength.
  const auto argument = GENERATE(ws::SoftnessArgument::kHeight, ws::SoftnessArgument::kSettlement);
  for (const double wavelength_m : {0.4, 2.0}) {
    for (const double damping_kg_s : {5e3, 2e5}) {
      ws::SolverOptions options;
      options.method = ws::Method::kQuasiStatic;
      const ws::CaseResult coarse = run(options, argument, wavelength_m, damping_kg_s);
      const ws::CaseResult fine = run(refined(options), argument, wavelength_m, damping_kg_s);
      const double change = std::fabs(fine.growth_ratio / coarse.growth_ratio - 1);
      const bool short_settling = argument == ws::SoftnessArgument::kSettlement &&
                                  wavelength_m == 0.4 && damping_kg_s == 2e5;
      const double tolerance = short_settling ? 0.012 : 0.005;
      INFO(name(argument) << " reading, lambda = " << wavelength_m << " m, b = " << damping_kg_s
                          << " kg/s: G(T)/G(0) " << coarse.growth_ratio << " -> "
                          << fine.growth_ratio << ", change " << change << ", labels "
                          << ws::to_string(coarse.phase) << " -> " << ws::to_string(fine.phase));
      CHECK(change < tolerance);
      CHECK(coarse.phase == fine.phase);
    }
  }
}

TEST_CASE("the grid rule converges at the map's corners with maccormack",
          "[sim][grid][convergence][slow]") {
  // 300 s of road, not the map's hour: the full solver costs about 6.5 ns per cell update, and
  // refined by 2 a 2 m road takes 1.2e6 steps of 408 cells. Measured G(T)/G(0), height
  // reading: lambda = 0.4 m 0.0187342 -> 0.0187354 (b = 5e3), 0.0203068 -> 0.0203013
  // (b = 2e5); lambda = 2 m 0.83119 -> 0.83487 (4.4e-3, b = 5e3), 0.0327893 -> 0.0327985
  // (b = 2e5).
  for (const double wavelength_m : {0.4, 2.0}) {
    for (const double damping_kg_s : {5e3, 2e5}) {
      ws::SolverOptions options;
      options.method = ws::Method::kMacCormack;
      options.duration_s = 300;
      options.outputs = 30;
      const ws::CaseResult coarse =
          run(options, ws::SoftnessArgument::kHeight, wavelength_m, damping_kg_s);
      const ws::CaseResult fine =
          run(refined(options), ws::SoftnessArgument::kHeight, wavelength_m, damping_kg_s);
      const double change = std::fabs(fine.growth_ratio / coarse.growth_ratio - 1);
      INFO("lambda = " << wavelength_m << " m, b = " << damping_kg_s << " kg/s: G(T)/G(0) "
                       << coarse.growth_ratio << " -> " << fine.growth_ratio << ", change "
                       << change << ", labels " << ws::to_string(coarse.phase) << " -> "
                       << ws::to_string(fine.phase));
      CHECK(change < 0.005);
      CHECK(coarse.phase == fine.phase);
    }
  }
}

TEST_CASE("at lambda = 1.771 m, b = 1.4345e4 kg/s the two solvers agree under the default rule",
          "[sim][grid][agreement][slow]") {
  // On the paper's grid (64 cells per wavelength) maccormack called this cell flattened,
  // G(T)/G(0) = 0.029, and quasi-static marginal, 0.873. Under the default rule (192 cells;
  // 184 before it avoided prime factors above 13) measured: maccormack 0.86628, quasi-static
  // 0.88132 (-1.7 %; on 184 cells 0.86543 and 0.88062), both marginal.
  ws::SolverOptions options;
  options.method = ws::Method::kMacCormack;
  const ws::CaseResult full = run(options, ws::SoftnessArgument::kHeight, 1.771, 1.4345e4);
  options.method = ws::Method::kQuasiStatic;
  const ws::CaseResult fast = run(options, ws::SoftnessArgument::kHeight, 1.771, 1.4345e4);
  INFO("G(T)/G(0): maccormack " << full.growth_ratio << " (" << ws::to_string(full.phase)
                                << "), quasi-static " << fast.growth_ratio << " ("
                                << ws::to_string(fast.phase) << ")");
  CHECK(ws::grid_cells({}, options, 1.771) == 192);
  CHECK(full.phase == fast.phase);
  CHECK(ws::agreed_phase(full.phase, fast.phase) != ws::Phase::kUndetermined);
  CHECK(std::fabs(full.growth_ratio / fast.growth_ratio - 1) < 0.02);
}
