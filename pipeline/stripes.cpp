#include "pipeline/stripes.h"

#include <cmath>

#include "config/budget.h"
#include "sim/grid.h"
#include "sim/solver.h"

namespace washboard::app {

std::vector<double> stripe_wavelengths(double resonance_m, double step, int harmonics) {
  const double ratio = std::log1p(step);
  const long long from = static_cast<long long>(std::ceil(std::log(0.8 * resonance_m) / ratio));
  const long long to =
      static_cast<long long>(std::floor(std::log((harmonics + 0.4) * resonance_m) / ratio));
  std::vector<double> out;
  for (long long k = from; k <= to; ++k) out.push_back(std::exp(k * ratio));
  return out;
}

namespace {

// One map's configuration: the configuration's vehicle at speed v and omega0, the paper's
// loop of one wavelength, quasi-static, the height reading.
Config stripe_config(const Config& config, double v, double omega0) {
  const StripesConfig& design = config.stripes;
  Config c = config;
  c.vehicle.speed_m_s = v;
  c.vehicle.omega0_rad_s = omega0;
  c.road.length_m = 0;
  c.road.softness_argument = sim::SoftnessArgument::kHeight;
  c.sweep.method = sim::Method::kQuasiStatic;
  const double resonance = sim::resonance_wavelength_m(c.vehicle);
  c.sweep.axes = {
      {"wavelength_m", stripe_wavelengths(resonance, design.step, design.harmonics), {}},
      {"damping_kg_s", design.dampings_kg_s, {}}};
  c.sweep.spacing = {"log", "values"};
  return c;
}

report::StripeMap stripe_map(const Config& config, double v, double omega0,
                             const SweepRunOptions& options, const std::string& out_dir) {
  const Config c = stripe_config(config, v, omega0);
  report::StripeMap m;
  m.speed_m_s = v;
  m.omega0_rad_s = omega0;
  m.resonance_m = sim::resonance_wavelength_m(c.vehicle);
  m.wavelengths_m = c.sweep.axes[0].values;
  m.dampings_kg_s = c.sweep.axes[1].values;
  try {
    const SweepOutcome s = compute_sweep(c, options, out_dir);
    for (const sim::SweepCell& cell : s.result.cells) m.labels.push_back(cell.phase);
  } catch (const ConfigError& e) {
    m.outcome = {true, e.what()};
  } catch (const sim::SolverError& e) {
    m.outcome = {true, e.what()};
  }
  return m;
}

}  // namespace

void check_stripes_budget(const Config& config) {
  if (!config.stripes.enabled) return;
  for (double v : config.stripes.speeds_m_s) {
    for (double omega0 : config.stripes.omega0s_rad_s)
      check_sweep_budget(stripe_config(config, v, omega0));
  }
}

void stage_stripes(report::Facts& data, const Config& config, const SweepRunOptions& options,
                   const std::string& out_dir) {
  const StripesConfig& design = config.stripes;
  if (!design.enabled) return;
  report::Stripes& s = data.stripes;
  s.step = design.step;
  s.harmonics = design.harmonics;
  for (double v : design.speeds_m_s) {
    for (double omega0 : design.omega0s_rad_s)
      s.maps.push_back(stripe_map(config, v, omega0, options, out_dir));
  }
  s.ran = true;
}

}  // namespace washboard::app
