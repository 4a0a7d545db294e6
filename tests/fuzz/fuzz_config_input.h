// Shared by the configuration fuzz targets: a configuration that loaded must satisfy what
// the solvers rely on (config/config.h: "nothing is clamped", ranges are checked), and the
// budget check must turn it into a clean refusal or nothing.
#pragma once

#include <cmath>

#include "config/budget.h"
#include "config/config.h"

namespace washboard::fuzz {

inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

inline void check_loaded(const app::Config& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  require(positive(c.vehicle.mass_kg) && positive(c.vehicle.speed_m_s));
  require(positive(c.vehicle.contact_area_m2) && positive(c.vehicle.omega0_rad_s));
  require(non_negative(c.road.initial_amplitude_m));
  require(c.solver.cells >= 8 && c.solver.outputs >= 2);
  require(c.solver.courant > 0 && c.solver.courant <= 1);
  require(positive(c.solver.duration_s) && positive(c.solver.rtol));
  for (const auto& k : c.cases) {
    require(!k.name.empty() && positive(k.wavelength_m) && non_negative(k.damping_kg_s));
    for (double s : k.snapshots_s) require(non_negative(s));
  }
  for (const auto& axis : c.sweep.axes) {
    require(!axis.values.empty());
    for (double v : axis.values) require(non_negative(v));
  }
  try {
    app::check_sim_budget(c, {});
    app::check_sweep_budget(c);
  } catch (const app::ConfigError&) {
  }
}

}  // namespace washboard::fuzz
