#include "sim/linear_theory.h"

#include <cmath>
#include <numbers>

namespace washboard::sim {

double linear_growth_rate_per_s(const Vehicle& vehicle, double c_m_per_Pa_s, double wavelength_m,
                                double damping_kg_s) {
  const double w0 = vehicle.omega0_rad_s;
  const double mu = c_m_per_Pa_s * vehicle.mass_kg * w0 / vehicle.contact_area_m2;
  const double k = 2 * std::numbers::pi * vehicle.speed_m_s / (wavelength_m * w0);
  const double gamma = damping_kg_s / (2 * vehicle.mass_kg * w0);
  const double k2 = k * k;
  return mu * k2 * (1 - k2) / ((1 - k2) * (1 - k2) + 4 * gamma * gamma * k2) * w0;
}

double linear_growth_rate_per_s(const std::vector<VehicleClass>& traffic, double c_m_per_Pa_s,
                                double wavelength_m) {
  double sigma = 0;
  for (const VehicleClass& k : traffic) {
    sigma +=
        k.share * linear_growth_rate_per_s(k.vehicle, c_m_per_Pa_s, wavelength_m, k.damping_kg_s);
  }
  return sigma;
}

double fastest_growing_wavelength_m(const Vehicle& vehicle, double damping_kg_s) {
  const double gamma = damping_kg_s / (2 * vehicle.mass_kg * vehicle.omega0_rad_s);
  const auto shape = [gamma](double k) {
    const double k2 = k * k;
    return k2 * (1 - k2) / ((1 - k2) * (1 - k2) + 4 * gamma * gamma * k2);
  };
  // A scan brackets the maximum (the shape can be sharp for small damping), then golden
  // section narrows it to rounding.
  constexpr int kScan = 4096;
  int best = 1;
  for (int i = 2; i < kScan; ++i) {
    if (shape(static_cast<double>(i) / kScan) > shape(static_cast<double>(best) / kScan)) best = i;
  }
  double a = static_cast<double>(best - 1) / kScan, b = static_cast<double>(best + 1) / kScan;
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - r * (b - a), d = a + r * (b - a);
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    if (shape(c) > shape(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - r * (b - a);
    d = a + r * (b - a);
  }
  const double k_star = 0.5 * (a + b);
  return 2 * std::numbers::pi * vehicle.speed_m_s / (k_star * vehicle.omega0_rad_s);
}

double measured_growth_rate_per_s(const CaseResult& result, double from_s) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < result.t_s.size(); ++i) {
    if (result.t_s[i] < from_s || !(result.amplitude_m[i] > 0)) continue;
    const double x = result.t_s[i], y = std::log(result.amplitude_m[i]);
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  if (n < 2) return std::nan("");
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

LinearCheckRun linear_check_run(const Vehicle& vehicle, const Road& road, const SolverOptions& base,
                                double wavelength_m, double damping_kg_s) {
  LinearCheckRun run;
  run.c_m_per_Pa_s =
      LinearCheckRun::kMu * vehicle.contact_area_m2 / (vehicle.mass_kg * vehicle.omega0_rad_s);
  const double log_c = std::log10(run.c_m_per_Pa_s);
  run.law = {0.0, 0.0, log_c, log_c};
  run.road = road;
  run.road.length_m = 0;  // one wavelength: sigma(k) is the growth of that one mode
  run.road.initial_amplitude_m = LinearCheckRun::kInitialAmplitude_m;
  run.analytic_per_s =
      linear_growth_rate_per_s(vehicle, run.c_m_per_Pa_s, wavelength_m, damping_kg_s);
  run.solver = base;
  run.solver.grid = Grid::kPerWavelength;  // the check's own resolution, stated with it
  run.solver.cells = LinearCheckRun::kCells;
  run.solver.outputs = 40;
  run.solver.rtol = 1e-9;
  run.solver.duration_s = 2.0 / std::fabs(run.analytic_per_s);
  run.fit_from_s = 0.25 * run.solver.duration_s;
  run.c = {"linear", wavelength_m, damping_kg_s, {}};
  return run;
}

}  // namespace washboard::sim
