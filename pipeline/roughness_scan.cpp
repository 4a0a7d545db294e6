#include "pipeline/roughness_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "config/budget.h"
#include "config/softness.h"
#include "core/task_pool.h"
#include "pipeline/case_cache.h"
#include "sim/cost.h"
#include "sim/road_profile.h"

namespace washboard::app {

namespace {

// The rms of the road's relief at Gd(n0) = 1 m^3: the realisation's heights scale as the
// square root of Gd(n0) (the same seed draws the same normals), so rms = this * sqrt(Gd).
double rms_per_root_gd(sim::Road road) {
  road.roughness.gd_n0_m3 = 1.0;
  const sim::RoadModes modes = sim::random_road_modes(road);
  double sum = 0;  // Parseval: each harmonic's variance is (a^2 + b^2) / 2
  for (std::size_t i = 0; i < modes.cos_m.size(); ++i)
    sum += modes.cos_m[i] * modes.cos_m[i] + modes.sin_m[i] * modes.sin_m[i];
  return std::sqrt(sum / 2);
}

std::string run_name(double rms_m, double v, sim::SoftnessArgument a) {
  char text[64];
  std::snprintf(text, sizeof text, "roughness-%gum-v%04.1f-%s", rms_m * 1e6, v,
                report::reading_name(a));
  return text;
}

std::vector<double> scan_speeds(const Config& config) {
  const std::vector<double>& list = config.wavelength_selection.speeds_m_s;
  std::vector<double> v = {list.front(), config.vehicle.speed_m_s, list.back()};
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// The run's configuration: the vehicle at its speed on the scaled road, the modest grid.
Config run_config(const Config& config, const sim::Road& road, const report::RoughnessRun& r) {
  Config c = config;
  c.road = road;
  c.road.softness_argument = r.reading;
  c.vehicle.speed_m_s = r.speed_m_s;
  c.solver.method = sim::Method::kQuasiStatic;
  c.solver.cells = kRoughnessCells;
  c.solver.resonance_cells = kRoughnessCells;
  return c;
}

// The model's own check of the road at t = 0 (what `washboard sim` refuses): the refusal's
// message in r.refused, and the grid's cells.
void check_start(const Config& c, report::RoughnessRun& r) {
  const std::vector<sim::VehicleClass> classes = {
      {"", c.vehicle, r.run.c.damping_kg_s, 1.0, r.run.softness}};
  const sim::QuasiStaticStart start = sim::quasi_static_start(classes, c.road, c.solver, r.run.c);
  r.cells = start.cells;
  try {
    check_road_start(r.run.name, start, c.road, c.solver, 0, 1);
  } catch (const ConfigError& e) {
    r.refused = e.what();
  }
}

}  // namespace

void stage_roughness_scan(report::Facts& data, const Config& config, const core::FileCache& cache,
                          int jobs) {
  if (!data.wavelength.ran) return;
  report::RoughnessScan& s = data.roughness;
  const sim::Road base = data.wavelength.road;
  const double per_root_gd = rms_per_root_gd(base);
  s.rms_levels_m.assign(std::begin(kRoughnessLevels_m), std::end(kRoughnessLevels_m));
  s.speeds_m_s = scan_speeds(config);
  s.readings = {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement};
  const sim::SoftnessLaw law = vehicle_softness(config);
  sim::SolverOptions solver = config.solver;
  solver.method = sim::Method::kQuasiStatic;
  solver.cells = solver.resonance_cells = kRoughnessCells;
  const double damping = config.cases.front().damping_kg_s;
  for (double rms : s.rms_levels_m)
    for (double v : s.speeds_m_s)
      for (sim::SoftnessArgument a : s.readings) {
        report::RoughnessRun r{rms, v, a, 0, "", {}};
        const std::string name = run_name(rms, v, a);
        r.run = {name, "vehicle law", law, solver, {name, 0.0, damping, {}}, {}, false};
        s.runs.push_back(std::move(r));
      }
  std::vector<Config> configs;
  configs.reserve(s.runs.size());
  std::vector<std::function<void()>> tasks;
  for (report::RoughnessRun& r : s.runs) {
    sim::Road road = base;
    road.roughness.gd_n0_m3 = std::pow(r.rms0_m / per_root_gd, 2);
    configs.push_back(run_config(config, road, r));
    check_start(configs.back(), r);
    if (r.refused.empty())
      tasks.push_back([&r, &c = configs.back(), &cache] { run_recorded(r.run, c, cache); });
  }
  core::run_parallel(tasks, jobs);
  s.ran = true;
}

}  // namespace washboard::app
