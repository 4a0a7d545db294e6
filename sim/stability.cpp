#include "sim/stability.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace washboard::sim {

namespace {

// |eigenvalue| of one MacCormack step, largest of the two, for the grid mode of phase
// `theta` per cell of the (Z, Y) system with H held: Z_t = -Z_x + Y,
// Y_t = -Y_x - 2 Gamma Y - Z. Predictor (I + P), corrector (I + Q), then the average.
double maccormack_amplification(double courant, double dx, double gamma, double theta) {
  using complex = std::complex<double>;
  const double dt = courant * dx;
  const complex e = std::polar(1.0, theta);
  const complex p = -courant * (e - 1.0), q = -courant * (1.0 - 1.0 / e);
  // Source M = [[0, 1], [-1, -2 Gamma]] times dt, on the diagonal the advection symbols.
  const complex m01 = dt, m10 = -dt, m11 = -2.0 * gamma * dt;
  const complex p00 = 1.0 + p, p01 = m01, p10 = m10, p11 = 1.0 + p + m11;
  const complex q00 = 1.0 + q, q01 = m01, q10 = m10, q11 = 1.0 + q + m11;
  const complex a00 = 0.5 * (1.0 + q00 * p00 + q01 * p10), a01 = 0.5 * (q00 * p01 + q01 * p11);
  const complex a10 = 0.5 * (q10 * p00 + q11 * p10), a11 = 0.5 * (1.0 + q10 * p01 + q11 * p11);
  const complex tr = a00 + a11, det = a00 * a11 - a01 * a10;
  const complex root = std::sqrt(tr * tr - 4.0 * det);
  return std::max(std::abs(0.5 * (tr + root)), std::abs(0.5 * (tr - root)));
}

bool maccormack_stable(double courant, double dx, double gamma, int cells) {
  // The grid's modes are theta = 2 pi m / cells, m = 0 .. cells / 2; at most 2048 of them
  // are looked at (the amplification is smooth in theta).
  const int half = cells / 2, samples = std::min(half, 2048);
  for (int i = 0; i <= samples; ++i) {
    const double m = std::round(static_cast<double>(half) * i / samples);
    if (maccormack_amplification(courant, dx, gamma, 2 * std::numbers::pi * m / cells) >
        1.0 + 1e-12) {
      return false;
    }
  }
  return true;
}

}  // namespace

double maccormack_courant_limit(const Vehicle& vehicle, int cells, double length_m,
                                double damping_kg_s) {
  // Dimensionless as in sim/detail/model.h: dx = L w0 / (v cells), Gamma = b / (2 M w0).
  const double dx = length_m * vehicle.omega0_rad_s / (vehicle.speed_m_s * cells);
  const double gamma = damping_kg_s / (2 * vehicle.mass_kg * vehicle.omega0_rad_s);
  if (maccormack_stable(1.0, dx, gamma, cells)) return 1.0;
  double lo = 0, hi = 1;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (maccormack_stable(mid, dx, gamma, cells) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace washboard::sim
