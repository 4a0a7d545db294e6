#include "pipeline/sweep.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "config/softness.h"
#include "core/file_cache.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "pipeline/code_identity.h"
#include "pipeline/progress_line.h"
#ifdef WASHBOARD_HAVE_MPI
#include "sim/mpi_sweep.h"
#endif

namespace washboard::app {

namespace {

std::string number(double v) {
  return core::formatted("%.10g", v);
}

// The configured traffic as a sweep sweeps it: each class with its law at its pressure, its
// own damping if it has one or a damping axis of its own, and the law of any other pressure
// a cell gives it. Returns each configured class's softness (phase.json states them).
std::vector<ClassSoftness> add_traffic(const Config& config, sim::SweepInputs& inputs) {
  const auto laws = std::make_shared<const ClassSoftnessLaws>(config);
  std::vector<ClassSoftness> softness;
  for (const TrafficClass& k : config.traffic) {
    softness.push_back(laws->at(k.vehicle));
    sim::SweptClass swept{
        {k.name, k.vehicle, k.damping_kg_s.value_or(0), k.share, softness.back().law},
        k.damping_kg_s.has_value(),
        k.group};
    for (const sim::SweepAxis& axis : config.sweep.axes) {
      swept.own_damping =
          swept.own_damping || (axis.parameter == "damping_kg_s" && k.named(axis.vehicle_class));
    }
    inputs.traffic.push_back(std::move(swept));
  }
  inputs.class_law = [laws](const sim::Vehicle& v) { return laws->at(v).law; };
  return softness;
}

// The farthest outside the fitted loads a cell puts class k's pressure: its mass and
// contact area as configured, or every value of the axes that set them.
double farthest_outside_factor(const Config& config, const ClassSoftnessLaws& laws,
                               const TrafficClass& k) {
  std::vector<double> masses{k.vehicle.mass_kg}, areas{k.vehicle.contact_area_m2};
  for (const sim::SweepAxis& axis : config.sweep.axes) {
    if (!k.named(axis.vehicle_class)) continue;
    if (axis.parameter == "mass_kg") masses = axis.values;
    if (axis.parameter == "contact_area_m2") areas = axis.values;
  }
  double farthest = 1;
  for (double mass : masses) {
    for (double area : areas) {
      sim::Vehicle v = k.vehicle;
      v.mass_kg = mass;
      v.contact_area_m2 = area;
      farthest = std::max(farthest, laws.at(v).outside_factor);
    }
  }
  return farthest;
}

// sim's warning (config/softness.h kFarExtrapolation), once for the whole sweep: each class at
// the farthest pressure its cells give it.
void warn_far_extrapolations(const Config& config) {
  if (config.traffic.empty() || config.softness.source != SoftnessSource::kFit) return;
  const ClassSoftnessLaws laws(config);
  std::vector<std::pair<std::string, double>> factors;
  bool swept = false;
  for (const TrafficClass& k : config.traffic) {
    factors.push_back(
        {k.group.empty() ? k.name : k.group, farthest_outside_factor(config, laws, k)});
    swept = swept || factors.back().second != laws.at(k.vehicle).outside_factor;
  }
  for (const std::string& line : far_extrapolation_warnings(factors, swept))
    std::fprintf(stderr, "washboard: warning: %s\n", line.c_str());
}

}  // namespace

namespace {

sim::SweepInputs sweep_inputs(const Config& config, std::vector<ClassSoftness>& softness) {
  sim::SweepInputs inputs;
  inputs.vehicle = config.vehicle;
  inputs.road = config.road;
  inputs.solver = config.solver;
  inputs.solver.method = config.sweep.method;
  if (config.traffic.empty()) {
    inputs.law = vehicle_softness(config);
  } else {
    softness = add_traffic(config, inputs);
  }
  if (!config.cases.empty()) {
    inputs.base.wavelength_m = config.cases.front().wavelength_m;
    inputs.base.damping_kg_s = config.cases.front().damping_kg_s;
  }
  inputs.axes = config.sweep.axes;
  return inputs;
}

}  // namespace

sim::SweepResult run_sweep_inputs(const sim::SweepInputs& inputs, const SweepRunOptions& options,
                                  const std::string& out_dir, const std::string& what) {
  sim::SweepOptions sweep;
  sweep.jobs = options.jobs;
  sweep.rank = options.rank;
  sweep.ranks = options.ranks;
  sweep.cache_salt = sim_code_identity();
  if (options.use_cache) {
    sweep.cache_dir = core::usable_cache_directory(core::cache_dir_for(options.cache_dir, out_dir),
                                                   options.rank == 0);
  }
  sweep.stop = &core::interrupt_flag();
  sweep.budget = run_control(nullptr);
  // Under MPI only rank 0 shows progress, and of its own share of the cells.
  ProgressLine line(options.ranks > 1 ? what + ", rank 0 of " + std::to_string(options.ranks)
                                      : what);
  if (options.progress) {
    sweep.progress = [&line](std::size_t done, std::size_t total) { line.update(done, total); };
  }
#ifdef WASHBOARD_HAVE_MPI
  sim::SweepResult result =
      options.ranks > 1 ? sim::mpi::run_sweep(inputs, sweep) : sim::run_sweep(inputs, sweep);
#else
  sim::SweepResult result = sim::run_sweep(inputs, sweep);
#endif
  if (result.interrupted) {
    std::size_t done = 0;
    for (bool d : result.done) done += d;
    throw core::Interrupted(
        "interrupted after " + std::to_string(done) + " of " + std::to_string(result.done.size()) +
        " cells" + (what == "sweep" ? "" : " (" + what + ")") +
        (sweep.cache_dir.empty()
             ? "; no cache was kept (--no-cache, or none usable), so running again starts over"
             : "; the finished cells are cached: run the same command again to resume"));
  }
  return result;
}

SweepOutcome compute_sweep(const Config& config, const SweepRunOptions& options,
                           const std::string& out_dir) {
  if (config.sweep.axes.empty()) throw ConfigError("the configuration has no [sweep] axes");
  require_sine_road(config, "a sweep");
  require_sweep_contact(config);
  check_sweep_budget(config);
  if (options.rank == 0) warn_far_extrapolations(config);  // once, not once per cell
  SweepOutcome outcome;
  outcome.inputs = sweep_inputs(config, outcome.traffic_softness);
  for (const auto& axis : config.sweep.axes) {
    outcome.parameters.push_back(axis.label());
    outcome.axis_values.push_back(axis.values);
  }
  outcome.result = run_sweep_inputs(outcome.inputs, options, out_dir, "sweep");
  return outcome;
}

std::string phase_csv(const Config& config, const SweepOutcome& sweep) {
  auto axis_of = [&](const std::string& name) -> int {
    for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
      if (sweep.parameters[a] == name) return static_cast<int>(a);
    }
    return -1;
  };
  const int wavelength_axis = axis_of("wavelength_m");
  const int damping_axis = axis_of("damping_kg_s");
  const double base_wavelength = config.cases.empty() ? 1.0 : config.cases.front().wavelength_m;
  const double base_damping = config.cases.empty() ? 2.0e4 : config.cases.front().damping_kg_s;
  std::ostringstream out;
  out << "wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,half_amplitude_time_s,"
         "trend_ratio";
  for (const auto& p : sweep.parameters) {
    if (p != "wavelength_m" && p != "damping_kg_s") out << ',' << p;
  }
  out << '\n';
  for (const sim::SweepCell& cell : sweep.result.cells) {
    out << number(wavelength_axis >= 0 ? cell.values[wavelength_axis] : base_wavelength) << ','
        << number(damping_axis >= 0 ? cell.values[damping_axis] : base_damping) << ','
        << sim::to_string(cell.phase) << ',' << number(cell.growth_ratio) << ','
        << number(cell.final_amplitude_m) << ',' << number(cell.half_amplitude_time_s) << ','
        << number(cell.trend_ratio);
    for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
      if (static_cast<int>(a) != wavelength_axis && static_cast<int>(a) != damping_axis) {
        out << ',' << number(cell.values[a]);
      }
    }
    out << '\n';
  }
  return out.str();
}

namespace {

// The swept traffic's classes as configured, each with its pressure and, under fitted laws,
// how far outside the fitted loads it lies (a cell that changes a class's mass or area moves
// its pressure from there).
nlohmann::json traffic_json(const Config& config, const std::vector<ClassSoftness>& softness) {
  nlohmann::json classes = nlohmann::json::array();
  for (std::size_t i = 0; i < config.traffic.size(); ++i) {
    const TrafficClass& k = config.traffic[i];
    nlohmann::json c = {{"name", k.name},
                        {"mass_kg", k.vehicle.mass_kg},
                        {"speed_m_s", k.vehicle.speed_m_s},
                        {"contact_area_m2", k.vehicle.contact_area_m2},
                        {"omega0_rad_s", k.vehicle.omega0_rad_s},
                        {"share", k.share},
                        {"pressure_Pa", softness[i].pressure_Pa}};
    if (!k.group.empty()) c["group"] = k.group;
    c["damping_kg_s"] = k.damping_kg_s ? nlohmann::json(*k.damping_kg_s) : nlohmann::json("case");
    if (softness[i].from_fit) {
      c["outside_fit_factor"] = softness[i].outside_factor;
      c["extrapolated"] = softness[i].extrapolated;
    }
    classes.push_back(c);
  }
  return classes;
}

}  // namespace

std::string phase_json(const Config& config, const SweepOutcome& sweep) {
  nlohmann::json j;
  j["solver"] = sim::to_string(config.sweep.method);
  j["softness_argument"] =
      config.road.softness_argument == sim::SoftnessArgument::kHeight ? "height" : "settlement";
  nlohmann::json axes = nlohmann::json::array();
  for (std::size_t a = 0; a < config.sweep.axes.size(); ++a) {
    const sim::SweepAxis& axis = config.sweep.axes[a];
    nlohmann::json ja = {{"parameter", axis.parameter}, {"values", sweep.axis_values[a]}};
    if (!axis.vehicle_class.empty()) ja["class"] = axis.vehicle_class;
    axes.push_back(ja);
  }
  j["axes"] = axes;
  if (!config.traffic.empty()) j["traffic"] = traffic_json(config, sweep.traffic_softness);
  j["grid"] = {{"rule", sim::to_string(config.solver.grid)},
               {"cells_per_wavelength", config.solver.cells},
               {"resonance_cells", config.solver.resonance_cells}};
  nlohmann::json cells = nlohmann::json::array();
  long long updates = 0;
  double compute_s = 0;
  for (const sim::SweepCell& cell : sweep.result.cells) {
    cells.push_back({{"values", cell.values},
                     {"phase", sim::to_string(cell.phase)},
                     {"growth_ratio", cell.growth_ratio},
                     {"final_amplitude_m", cell.final_amplitude_m},
                     {"half_amplitude_time_s", cell.half_amplitude_time_s},
                     {"trend_ratio", cell.trend_ratio},
                     {"steps", cell.steps},
                     {"cell_updates", cell.cell_updates}});
    updates += cell.cell_updates;
    compute_s += cell.wall_s;
  }
  j["cells"] = cells;
  // Timings vary from run to run; everything above this key does not.
  j["timings"] = {{"wall_s", sweep.result.wall_s},
                  {"cell_compute_s", compute_s},
                  {"cells_computed", sweep.result.computed},
                  {"cells_from_cache", sweep.result.cached},
                  {"cell_updates", updates}};
  return j.dump(1) + "\n";
}

}  // namespace washboard::app
