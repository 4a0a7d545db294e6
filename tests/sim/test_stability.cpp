// MacCormack's Courant limit on a case's grid (sim/stability.h), called directly: the paper's
// measured blow-ups bracket it, it depends on the grid only through the dimensionless cell
// dx = L omega0 / (v cells), Gamma = b / (2 M omega0) and the grid's modes, and its two ends
// are the ones the analysis predicts (no damping: only the 1e-12 tolerance lets a step
// through; stiff damping: the step must resolve 1 / Gamma).
#include "catch.h"

#include <cmath>
#include <vector>

#include "sim/stability.h"

namespace ws = washboard::sim;

namespace {

// The paper's car (M = 1000 kg, omega0 = 100 rad/s) at 10 m/s.
const ws::Vehicle kCar{};

double dx_of(int cells, double length_m = 1.0) {
  return length_m * kCar.omega0_rad_s / (kCar.speed_m_s * cells);
}

}  // namespace

TEST_CASE("stability: the paper's cases' limits lie between their measured runs", "[stability]") {
  // 1 h runs on 64 cells of 1 m: fig9 (b = 2e4) ran at 0.84 and blew up at 0.845, fig10
  // (b = 1e5) ran at 0.93 and blew up at 0.94.
  const double fig9 = ws::maccormack_courant_limit(kCar, 64, 1.0, 2e4);
  const double fig10 = ws::maccormack_courant_limit(kCar, 64, 1.0, 1e5);
  CHECK(fig9 > 0.84);
  CHECK(fig9 < 0.845);
  CHECK(fig10 > 0.93);
  CHECK(fig10 < 0.94);
}

TEST_CASE("stability: the limit depends on the dimensionless cell and damping, bit for bit",
          "[stability]") {
  const double base = ws::maccormack_courant_limit(kCar, 64, 1.0, 2e4);
  // Twice the road at twice the speed: the same dx.
  ws::Vehicle faster = kCar;
  faster.speed_m_s = 2 * kCar.speed_m_s;
  CHECK(ws::maccormack_courant_limit(faster, 64, 2.0, 2e4) == base);
  // Three times the mass and the damping: the same Gamma.
  ws::Vehicle heavier = kCar;
  heavier.mass_kg = 3 * kCar.mass_kg;
  CHECK(ws::maccormack_courant_limit(heavier, 64, 1.0, 6e4) == base);
  // The same cell on a road twice as long holds the short road's modes and more: a limit no
  // higher, and here lower (its extra modes are less stable).
  const double longer = ws::maccormack_courant_limit(kCar, 128, 2.0, 2e4);
  CHECK(longer <= base);
  CHECK(longer < base - 1e-5);
  CHECK(longer > base - 1e-2);
}

TEST_CASE("stability: more damping and finer grids are more stable, below 1", "[stability]") {
  for (int cells : {16, 64, 256, 1024}) {
    INFO(cells << " cells");
    double previous = 0;
    // Up to 2e5 kg/s (Gamma = 1) the damping steadies the scheme; far beyond it stiffens it.
    for (double b : {1.0, 1e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5}) {
      INFO("b = " << b);
      const double limit = ws::maccormack_courant_limit(kCar, cells, 1.0, b);
      CHECK(limit > previous);
      CHECK(limit < 1.0);
      previous = limit;
    }
  }
  double previous = 0;
  for (int cells : {16, 64, 256, 4096, 65536}) {
    INFO(cells << " cells");
    const double limit = ws::maccormack_courant_limit(kCar, cells, 1.0, 2e4);
    CHECK(limit > previous);
    CHECK(limit < 1.0);
    previous = limit;
  }
  // On a fine grid the source terms vanish beside the advection, whose limit is 1.
  CHECK(previous > 0.999);
}

TEST_CASE("stability: without damping only the tolerance lets a step through", "[stability]") {
  // The mode theta = 0 with Gamma = 0 grows |lambda| = sqrt(1 + dt^4 / 4) each step: above
  // 1 + 1e-12 once dt = courant dx > (8e-12)^(1/4). The budget refuses b = 0 outright
  // (config/budget.cpp): every usable Courant number is above this. The growth is computed
  // in double precision, whose rounding (1e-16) is 1e-4 of the tolerance: 1e-3 of slack.
  const double dt_max = std::pow(8e-12, 0.25);
  for (int cells : {16, 64, 104, 256, 1024}) {
    INFO(cells << " cells");
    const double limit = ws::maccormack_courant_limit(kCar, cells, 1.0, 0);
    CHECK(limit > 0);
    CHECK(limit * dx_of(cells) <= dt_max * (1 + 1e-3));
    // On coarse grids that mode is the one that binds.
    if (cells <= 104) CHECK(limit * dx_of(cells) == Approx(dt_max).epsilon(1e-3));
  }
  CHECK(ws::maccormack_courant_limit(kCar, 64, 1.0, 0) < 0.02);
}

TEST_CASE("stability: stiff damping needs a step that resolves 1 / Gamma", "[stability]") {
  // b = 1e7 kg/s: Gamma = 50. The damping alone, Y' = -2 Gamma Y, marched by MacCormack's
  // predictor-corrector average, is stable for 2 Gamma dt <= 2: courant <= 1 / (Gamma dx).
  const double gamma = 1e7 / (2 * kCar.mass_kg * kCar.omega0_rad_s);
  for (int cells : {16, 64}) {
    INFO(cells << " cells");
    const double bound = 1 / (gamma * dx_of(cells));
    const double limit = ws::maccormack_courant_limit(kCar, cells, 1.0, 1e7);
    CHECK(limit == Approx(bound).epsilon(1e-3));
  }
  // Beyond Gamma = 1 more damping lowers the limit again.
  CHECK(ws::maccormack_courant_limit(kCar, 64, 1.0, 1e6) <
        ws::maccormack_courant_limit(kCar, 64, 1.0, 2e5));
}
