#include "sim/grid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace washboard::sim {

const char* to_string(Grid grid) {
  return grid == Grid::kPerWavelength ? "per-wavelength" : "resonance";
}

double resonance_wavelength_m(const Vehicle& vehicle) {
  return 2.0 * std::numbers::pi * vehicle.speed_m_s / vehicle.omega0_rad_s;
}

Vehicle envelope_vehicle(const std::vector<VehicleClass>& traffic) {
  Vehicle envelope = traffic.front().vehicle;
  if (traffic.size() == 1) return envelope;
  double fastest = 0, shortest = HUGE_VAL;  // speed, v / omega0
  int shortest_class = 0;
  for (std::size_t i = 0; i < traffic.size(); ++i) {
    const Vehicle& v = traffic[i].vehicle;
    fastest = std::max(fastest, v.speed_m_s);
    if (v.speed_m_s / v.omega0_rad_s < shortest) {
      shortest = v.speed_m_s / v.omega0_rad_s;
      shortest_class = static_cast<int>(i);
    }
  }
  const Vehicle& s = traffic[shortest_class].vehicle;
  envelope.speed_m_s = fastest;
  envelope.omega0_rad_s = s.omega0_rad_s * (fastest / s.speed_m_s);
  return envelope;
}

namespace {

// No prime factor above 13: FFTW has codelets for those factors, and for a larger prime p
// takes an O(p^2) generic DFT or Rader's algorithm. Measured (an r2c and c2r pair, FFTW 3.3.10,
// FFTW_ESTIMATE): 655 ns on 136 = 8 x 17 cells against 190 on 128 and 220 on 144, 1033 ns on
// 184 = 8 x 23 against 324 on 192; 66 us on 5128 = 8 x 641 (a 20.03 m road) against 11 on 5120.
bool fft_friendly(double n) {
  for (const double p : {2.0, 3.0, 5.0, 7.0, 11.0, 13.0}) {
    while (std::fmod(n, p) == 0) n /= p;
  }
  return n == 1;
}

// The smallest multiple of 8 at or above `wanted` that is FFT-friendly (so that G(0) = 2 h0
// on the grid, and the steady response's transforms run at FFTW's speed), capped at `cap`
// so that no count wraps an int (the budget refuses far less). Such sizes are dense: at most
// 5.9 % more cells than the next multiple of 8 (136 -> 144), 1.6 % above 10^4 cells.
double fft_friendly_cells(double wanted, double cap) {
  double n = std::ceil(wanted / 8.0) * 8.0;
  if (!(n <= cap)) return n == n ? cap : n;  // a NaN stays NaN
  while (!fft_friendly(n) && n + 8 <= cap) n += 8;
  return n;
}

// A profile road's cells: up to an FFT-friendly multiple of 8.
int cells_of(double wanted) {
  const double capped = fft_friendly_cells(wanted, 2.0e9);
  return std::isfinite(capped) ? std::max(8, static_cast<int>(capped)) : 2000000000;
}

}  // namespace

int grid_cells(const Vehicle& vehicle, const SolverOptions& options, double wavelength_m) {
  if (options.grid == Grid::kPerWavelength) return options.cells;
  const double wanted = options.resonance_cells * wavelength_m / resonance_wavelength_m(vehicle);
  // The configuration bounds both counts; the rule cannot overflow an int for the wavelengths
  // and speeds it accepts, but a NaN or a huge ratio must not wrap either.
  const double capped = fft_friendly_cells(wanted, 1.0e9);
  return std::max(options.cells, std::isfinite(capped) ? static_cast<int>(capped) : options.cells);
}

int road_wavelengths(const Road& road, double wavelength_m) {
  if (road.length_m == 0) return 1;
  const double n = road.length_m / wavelength_m;
  const double whole = std::round(n);
  if (!(whole >= 1 && whole <= 1e6 && std::fabs(n - whole) <= 1e-9 * whole)) return 0;
  return static_cast<int>(whole);
}

std::string road_length_refusal(double length_m, const std::string& whose, double wavelength_m) {
  const auto text = [](double v) {
    std::ostringstream out;
    out.precision(12);
    out << v;
    return out.str();
  };
  return "road.length_m = " + text(length_m) + " m is not a whole number (1 to 10^6) of " + whose +
         " wavelength " + text(wavelength_m) + " m: the initial sine must close on the loop";
}

HarmonicRange band_harmonics(double length_m, double n_min_cycles_per_m,
                             double n_max_cycles_per_m) {
  // A band edge on a harmonic, to rounding, includes it.
  const double slack = 1e-9;
  HarmonicRange h;
  const double first = std::ceil(n_min_cycles_per_m * length_m - slack);
  h.first = first < 2.0e9 ? std::max(1, static_cast<int>(first)) : 2000000000;
  const double last = std::floor(n_max_cycles_per_m * length_m + slack);
  h.last = last < 2.0e9 ? static_cast<int>(last) : 2000000000;
  return h;
}

std::string band_refusal(const Road& road) {
  const auto text = [](double v) {
    std::ostringstream out;
    out.precision(12);
    out << v;
    return out.str();
  };
  const HarmonicRange h =
      band_harmonics(road.length_m, road.n_min_cycles_per_m, road.n_max_cycles_per_m);
  if (h.last < h.first) {
    return "the band " + text(road.n_min_cycles_per_m) + " .. " + text(road.n_max_cycles_per_m) +
           " cycles/m holds no harmonic of the " + text(road.length_m) +
           " m loop (they are spaced 1 / length = " + text(1.0 / road.length_m) + " cycles/m)";
  }
  const double nyquist = 0.5 / road.measured_spacing_m;
  if (road.initial == RoadInitial::kFile && road.n_max_cycles_per_m > nyquist * (1 + 1e-9)) {
    return "road.n_max_cycles_per_m = " + text(road.n_max_cycles_per_m) +
           " cycles/m is above the measured profile's Nyquist frequency " + text(nyquist) +
           " cycles/m (spacing " + text(road.measured_spacing_m) +
           " m): the profile cannot resolve the band";
  }
  return "";
}

RoadGrid road_grid(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
                   double wavelength_m) {
  if (road.initial == RoadInitial::kSine) {
    const int waves = road_wavelengths(road, wavelength_m);
    const double cells = static_cast<double>(waves) * grid_cells(vehicle, options, wavelength_m);
    return {cells <= 2.0e9 ? static_cast<int>(cells) : 2000000000, waves * wavelength_m};
  }
  const double length = road.length_m;
  double wanted = options.cells * length * road.n_max_cycles_per_m;
  if (options.grid == Grid::kResonance) {
    wanted = std::max(wanted, options.resonance_cells * length / resonance_wavelength_m(vehicle));
  }
  return {cells_of(wanted), length};
}

int road_cells(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
               double wavelength_m) {
  return road_grid(vehicle, road, options, wavelength_m).cells;
}

}  // namespace washboard::sim
