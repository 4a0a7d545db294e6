#include "pipeline/contact.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "config/budget.h"
#include "config/softness.h"
#include "core/task_pool.h"
#include "pipeline/case_cache.h"
#include "pipeline/onset.h"
#include "report/paper_cases.h"
#include "sim/sweep.h"

namespace washboard::app {

namespace {

// A run of the stage: the configuration's vehicle (at `speed_m_s`) and reading, the loop of
// one wavelength, the contact given.
Config contact_config(const Config& config, sim::Contact contact, double speed_m_s) {
  Config c = config;
  c.road.length_m = 0;
  c.vehicle.contact = contact;
  c.vehicle.speed_m_s = speed_m_s;
  return c;
}

// The characteristics solver on [contact]'s grid, road time and outputs; the phase rule the
// configuration's (the map's).
sim::SolverOptions contact_solver(const Config& config) {
  sim::SolverOptions s = config.solver;
  s.method = sim::Method::kCharacteristics;
  s.grid = sim::Grid::kPerWavelength;
  s.cells = config.contact.cells;
  s.duration_s = config.contact.duration_s;
  s.outputs = config.contact.outputs;
  return s;
}

struct Pending {
  Config config;
  report::CaseRun* run;
};

}  // namespace

ContactColumn contact_column(const std::vector<std::string>& parameters,
                             const std::vector<std::vector<double>>& axis_values,
                             double wavelength_m, std::size_t count) {
  ContactColumn out;
  if (parameters.size() != 2 || axis_values.size() != 2) {
    out.missing = "the phase map has " + std::to_string(parameters.size()) + " axes, not two";
    return out;
  }
  const auto w = std::find(parameters.begin(), parameters.end(), "wavelength_m");
  if (w == parameters.end()) {
    out.missing = "the phase map has no wavelength_m axis";
    return out;
  }
  const std::size_t iw = static_cast<std::size_t>(w - parameters.begin()), io = 1 - iw;
  if (parameters[io] != "damping_kg_s" && parameters[io] != "speed_m_s") {
    out.missing =
        "the phase map's other axis is " + parameters[io] + ", not damping_kg_s or speed_m_s";
    return out;
  }
  const std::vector<double>& lambdas = axis_values[iw];
  const std::vector<double>& others = axis_values[io];
  if (lambdas.empty() || others.empty()) {
    out.missing = "the phase map has an empty axis";
    return out;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < lambdas.size(); ++i)
    if (std::abs(lambdas[i] - wavelength_m) < std::abs(lambdas[best] - wavelength_m)) best = i;
  out.wavelength_m = lambdas[best];
  out.axis = parameters[io];
  const std::size_t n1 = axis_values[1].size();
  for (std::size_t k : onset_refined_rows(others.size(), count)) {
    out.cells.push_back(iw == 0 ? best * n1 + k : k * n1 + best);
    out.values.push_back(others[k]);
  }
  return out;
}

void check_contact_budget(const Config& config) {
  if (!config.contact.enabled) return;
  // Its costliest run: unilateral, the fastest vehicle of the map's speeds (the step is
  // dx / v, so the steps grow with v), on the longest wavelength (the same cells per
  // wavelength: the cost does not depend on it).
  double speed = config.vehicle.speed_m_s;
  for (const sim::SweepAxis& axis : config.sweep.axes)
    if (axis.parameter == "speed_m_s" && axis.vehicle_class.empty())
      speed = std::max(speed, *std::max_element(axis.values.begin(), axis.values.end()));
  Config c = contact_config(config, sim::Contact::kUnilateral, speed);
  c.solver = contact_solver(config);
  c.cases.clear();
  for (const report::PaperCase& p : report::paper_cases())
    c.cases.push_back({p.name, p.wavelength_m, p.damping_kg_s, {}});
  check_sim_budget(c, {});
}

void stage_contact(report::Facts& data, const Config& config, const core::FileCache& cache,
                   int jobs) {
  const ContactConfig& design = config.contact;
  if (!design.enabled) return;
  report::ContactComparison& o = data.contact;
  o.duration_s = design.duration_s;
  o.cells = design.cells;
  o.outputs = design.outputs;
  o.reading = config.road.softness_argument;
  o.map_duration_s = config.solver.duration_s;
  const sim::SoftnessLaw law = vehicle_softness(config);
  const sim::SolverOptions solver = contact_solver(config);
  for (const report::PaperCase& p : report::paper_cases()) {
    report::ContactRun row;
    row.name = p.name;
    row.wavelength_m = p.wavelength_m;
    row.damping_kg_s = p.damping_kg_s;
    row.speed_m_s = config.vehicle.speed_m_s;
    row.stated = p.stated;
    o.cases.push_back(std::move(row));
  }
  const report::PhaseMap& map =
      o.reading == sim::SoftnessArgument::kHeight ? data.sweep_height : data.sweep_settlement;
  const ContactColumn column =
      design.dampings > 0 ? contact_column(map.parameters, map.axis_values, design.wavelength_m,
                                           static_cast<std::size_t>(design.dampings))
                          : ContactColumn{0, "", {}, {}, "contact.dampings = 0"};
  o.column_missing = column.missing;
  o.column_wavelength_m = column.wavelength_m;
  o.column_axis = column.axis;
  for (std::size_t k = 0; k < column.cells.size(); ++k) {
    report::ContactRun row;
    row.wavelength_m = column.wavelength_m;
    const bool damping_axis = column.axis == "damping_kg_s";
    row.damping_kg_s = damping_axis
                           ? column.values[k]
                           : (config.cases.empty() ? report::paper_cases().front().damping_kg_s
                                                   : config.cases.front().damping_kg_s);
    row.speed_m_s = damping_axis ? config.vehicle.speed_m_s : column.values[k];
    row.map_cell = column.cells[k];
    if (row.map_cell < map.result.cells.size())
      row.map_phase = map.result.cells[row.map_cell].phase;
    o.column.push_back(std::move(row));
  }
  std::vector<Pending> pending;
  for (auto* list : {&o.cases, &o.column}) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      report::ContactRun& row = (*list)[i];
      const std::string name = row.name.empty() ? "column-" + std::to_string(i) : row.name;
      const sim::Case c{name, row.wavelength_m, row.damping_kg_s, {}};
      row.bilateral = {name, "contact", law, solver, c, {}, false};
      row.unilateral = row.bilateral;
      pending.push_back(
          {contact_config(config, sim::Contact::kBilateral, row.speed_m_s), &row.bilateral});
      pending.push_back(
          {contact_config(config, sim::Contact::kUnilateral, row.speed_m_s), &row.unilateral});
    }
  }
  // The unilateral runs first: each costs about 1.35 times a bilateral one.
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.config.vehicle.contact == sim::Contact::kUnilateral &&
           b.config.vehicle.contact != sim::Contact::kUnilateral;
  });
  std::vector<std::function<void()>> tasks;
  for (Pending& p : pending)
    tasks.push_back([&p, &cache] { run_recorded(*p.run, p.config, cache); });
  core::run_parallel(tasks, jobs);
  o.ran = true;
}

}  // namespace washboard::app
