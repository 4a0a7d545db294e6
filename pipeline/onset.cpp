#include "pipeline/onset.h"

#include <algorithm>

#include "config/budget.h"
#include "report/onset.h"
#include "sim/solver.h"

namespace washboard::app {

namespace {

// One map's configuration: the configuration's vehicle and grid rule, the loop of one
// wavelength `onset.wavelength_m`, quasi-static, the reading given, the damping (slowest)
// and the speed swept.
Config onset_config(const Config& config, sim::SoftnessArgument reading,
                    const std::vector<double>& dampings) {
  const OnsetConfig& design = config.onset;
  Config c = config;
  c.road.length_m = 0;
  c.road.softness_argument = reading;
  c.sweep.method = sim::Method::kQuasiStatic;
  c.cases.resize(1);
  c.cases.front().wavelength_m = design.wavelength_m;
  c.cases.front().snapshots_s.clear();
  c.sweep.axes = {
      {"damping_kg_s", dampings, {}},
      {"speed_m_s",
       sim::spaced_values(design.speed_from_m_s, design.speed_to_m_s, design.speeds, false),
       {}}};
  c.sweep.spacing = {"log", "linear"};
  return c;
}

// The same rows on the grid refined by 2.
Config refined_config(const Config& map, const std::vector<double>& dampings,
                      const std::vector<std::size_t>& rows) {
  Config c = map;
  c.solver.cells *= 2;
  c.solver.resonance_cells *= 2;
  std::vector<double> chosen;
  for (std::size_t r : rows) chosen.push_back(dampings[r]);
  c.sweep.axes[0].values = chosen;
  return c;
}

std::vector<sim::SweepCell> run_map(const Config& c, const SweepRunOptions& options,
                                    const std::string& out_dir, report::Outcome& outcome) {
  try {
    return compute_sweep(c, options, out_dir).result.cells;
  } catch (const ConfigError& e) {
    outcome = {true, e.what()};
  } catch (const sim::SolverError& e) {
    outcome = {true, e.what()};
  }
  return {};
}

}  // namespace

std::vector<double> onset_dampings(const Config& config) {
  double from = 5.0e3, to = 2.0e5;
  for (const sim::SweepAxis& axis : config.sweep.axes) {
    if (axis.parameter != "damping_kg_s" || !axis.vehicle_class.empty()) continue;
    const auto [lo, hi] = std::minmax_element(axis.values.begin(), axis.values.end());
    from = *lo;
    to = *hi;
  }
  if (config.onset.dampings == 1 || !(from > 0) || !(to > from)) {
    return sim::spaced_values(from > 0 ? from : to, to, config.onset.dampings, false);
  }
  return sim::spaced_values(from, to, config.onset.dampings, true);
}

std::vector<std::size_t> onset_refined_rows(std::size_t rows, std::size_t count) {
  std::vector<std::size_t> out;
  if (rows == 0 || count == 0) return out;
  count = std::min(count, rows);
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(count == 1 ? (rows - 1) / 2 : (k * (rows - 1) + (count - 1) / 2) / (count - 1));
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void check_onset_budget(const Config& config) {
  if (!config.onset.enabled) return;
  const std::vector<double> dampings = onset_dampings(config);
  const Config map = onset_config(config, sim::SoftnessArgument::kHeight, dampings);
  check_sweep_budget(map);
  // The refined rows at most: the evenly spread ones and the quoted one.
  std::vector<std::size_t> rows =
      onset_refined_rows(dampings.size(), static_cast<std::size_t>(config.onset.refined_rows));
  rows.push_back(0);
  check_sweep_budget(refined_config(map, dampings, rows));
}

void stage_onset(report::Facts& data, const Config& config, const SweepRunOptions& options,
                 const std::string& out_dir) {
  const OnsetConfig& design = config.onset;
  if (!design.enabled) return;
  report::Onset& o = data.onset;
  o.wavelength_m = design.wavelength_m;
  o.dampings_kg_s = onset_dampings(config);
  o.speeds_m_s =
      sim::spaced_values(design.speed_from_m_s, design.speed_to_m_s, design.speeds, false);
  o.quoted_damping_ratio = design.damping_ratio;
  std::vector<std::size_t> rows =
      onset_refined_rows(o.dampings_kg_s.size(), static_cast<std::size_t>(design.refined_rows));
  rows.push_back(report::quoted_row(o, config.vehicle));
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    report::OnsetMap m;
    m.reading = reading;
    const Config map = onset_config(config, reading, o.dampings_kg_s);
    m.cells = run_map(map, options, out_dir, m.outcome);
    if (!rows.empty()) {
      m.refined_rows = rows;
      m.refined =
          run_map(refined_config(map, o.dampings_kg_s, rows), options, out_dir, m.refined_outcome);
    }
    o.maps.push_back(std::move(m));
  }
  o.ran = true;
}

}  // namespace washboard::app
