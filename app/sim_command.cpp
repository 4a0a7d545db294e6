#include "app/sim_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "app/run_progress.h"
#include "config/softness.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "core/owned_files.h"
#include "core/task_pool.h"
#include "sim/case_json.h"
#include "sim/cost.h"
#include "sim/solver.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

// "; vehicle "truck" has its softness law from the fit extrapolated 3.2 times beyond the
// fitted loads' pressures" for each such class: the likely reason a mixed run failed.
std::string extrapolation_note(const Config& config, const std::vector<ClassSoftness>& softness) {
  std::string note;
  for (std::size_t i = 0; i < softness.size(); ++i) {
    if (!softness[i].extrapolated) continue;
    const std::string factor = core::formatted("%.3g", softness[i].outside_factor);
    note += "; vehicle \"" + config.traffic[i].name + "\" has its softness law from the fit " +
            "extrapolated " + factor + " times beyond the fitted loads' pressures";
  }
  return note;
}

// One warning line per distinct far extrapolation (config/softness.h kFarExtrapolation): the
// classes of one speed distribution share their pressure, so they share one line.
void warn_far_extrapolations(const Config& config, const std::vector<ClassSoftness>& softness) {
  std::vector<std::pair<std::string, double>> factors;
  for (std::size_t i = 0; i < softness.size(); ++i) {
    if (softness[i].from_fit)
      factors.push_back(
          {config.traffic[i].group.empty() ? config.traffic[i].name : config.traffic[i].group,
           softness[i].outside_factor});
  }
  for (const std::string& line : far_extrapolation_warnings(factors, false))
    std::fprintf(stderr, "washboard: warning: %s\n", line.c_str());
}

// Where each class's law came from, and how far its pressure lies outside the fitted loads.
void add_class_softness(const Config& config, const std::vector<ClassSoftness>& softness,
                        nlohmann::json& json) {
  const char* source = config.softness.source == SoftnessSource::kFit      ? "fit"
                       : config.softness.source == SoftnessSource::kCustom ? "custom"
                                                                           : "table1";
  nlohmann::json& classes = json["parameters"]["traffic"];
  for (std::size_t i = 0; i < softness.size(); ++i) {
    classes[i]["softness_source"] = source;
    if (!softness[i].from_fit) continue;
    classes[i]["outside_fit_factor"] = softness[i].outside_factor;
    classes[i]["extrapolated"] = softness[i].extrapolated;
  }
}

}  // namespace

namespace {

std::string case_output_path(const std::string& out_dir, const sim::Case& c) {
  return (fs::path(out_dir) / (c.name + ".json")).string();
}

// "25 mm depth after 12.3 days (2.1e+05 tyre passes)", or "… not within the run (G(T) =
// 20.2 mm, +0.12 % over the last tenth)".
std::string trigger_text(const sim::NamedTrigger& n) {
  const sim::TriggerTime& t = n.time;
  const std::string what =
      n.name == "depth" ? core::formatted("%.3g", 1e3 * t.trigger_m) + " mm depth" : "2 G(0)";
  if (t.reached) {
    return what + " after " + core::formatted("%.3g", n.at.days) + " days (" +
           core::formatted("%.2g", n.at.passes) + " tyre passes)";
  }
  return what +
         " not within the run (G(T) = " + core::formatted("%.3g", 1e3 * t.final_amplitude_m) +
         " mm, " +
         (t.saturated               ? "saturated: "
          : t.last_tenth_change > 0 ? "growing: "
                                    : "falling: ") +
         core::formatted("%+.2g", 100 * t.last_tenth_change) + " % over the last tenth)";
}

// The summary line `washboard sim` prints for a case, from the clock's typed reading.
std::string summary_line(const sim::Case& c, const sim::CaseResult& result,
                         const sim::CaseCalendar& calendar) {
  std::string line = c.name + ": " + sim::to_string(result.phase) +
                     ", G(T)/G(0) = " + core::formatted("%.5g", result.growth_ratio) + "; " +
                     core::formatted("%.4g", result.t_s.back()) +
                     " s of loading = " + core::formatted("%.2g", calendar.outputs.back().passes) +
                     " tyre passes = " + core::formatted("%.3g", calendar.outputs.back().days) +
                     " days at " + core::formatted("%.4g", calendar.traffic.vehicles_per_day) +
                     " vehicles a day";
  for (const sim::NamedTrigger& t : calendar.triggers) line += "; " + trigger_text(t);
  return line;
}

}  // namespace

std::vector<SimOutput> run_sim(const Config& config, const std::vector<std::string>& case_names,
                               const std::string& out_dir, int jobs, bool progress, bool notes) {
  std::vector<const sim::Case*> cases;
  if (case_names.empty()) {
    for (const auto& c : config.cases) cases.push_back(&c);
  } else {
    for (const auto& name : case_names) {
      const sim::Case* c = config.find_case(name);
      if (!c) throw ConfigError("--case " + name + ": no such case in the configuration");
      cases.push_back(c);
    }
  }
  if (cases.empty()) throw ConfigError("the configuration has no [[case]] to run");
  for (const sim::Case* c : cases) check_snapshot_times(config, *c);
  std::map<std::string, double> cpu_s = check_sim_budget(config, case_names);
  std::vector<std::string> paths;
  for (const sim::Case* c : cases) paths.push_back(case_output_path(out_dir, *c));
  core::check_outputs(paths, core::OutputKind::kChosenName);  // before hours of work
  // One [vehicle] runs with the law of the configured source; a traffic (one class or more)
  // with each class's law at its own pressure.
  const bool traffic = !config.traffic.empty();
  const sim::SoftnessLaw law = traffic ? sim::SoftnessLaw{} : vehicle_softness(config);
  const std::vector<ClassSoftness> softness =
      traffic ? traffic_softness(config) : std::vector<ClassSoftness>{};
  warn_far_extrapolations(config, softness);
  // The classes loading the road in a case: the traffic's, or the one vehicle as one class of
  // share 1. One class by the count constructor: g++ 16 takes a braced list's backing array
  // here for a dangling pointer (-Wdangling-pointer), although the vector copies it.
  const auto case_classes = [&](const sim::Case& c) {
    return traffic ? case_traffic(config, softness, c)
                   : std::vector<sim::VehicleClass>(
                         1, sim::VehicleClass{"", config.vehicle, c.damping_kg_s, 1.0, law});
  };
  for (const sim::Case* c : cases) {
    const std::vector<sim::VehicleClass> classes = case_classes(*c);
    const double quasi_static_s =
        check_road_start("case \"" + c->name + "\" (" + sim::to_string(config.solver.method) + ")",
                         sim::quasi_static_start(classes, config.road, config.solver, *c),
                         config.road, config.solver, c->snapshots_s.size(), classes.size());
    cpu_s[c->name] = std::max(cpu_s[c->name], quasi_static_s);
  }
  // A long run says so up front (the estimate, an upper bound), and then says every minute
  // how far it has got, a line each, so that a log shows why it takes minutes and that it
  // moves (--progress: one line rewritten in place every 2 s, for a terminal).
  const BudgetLimits limits;
  bool long_run = false;
  for (const sim::Case* c : cases) {
    if (progress || !notes || !(cpu_s[c->name] > limits.note_cpu_s)) continue;
    long_run = true;
    std::fprintf(stderr,
                 "washboard: note: case \"%s\" (%s) may take up to %s of CPU; a line every "
                 "minute says the road time it has reached (--progress: every 2 s, in place)\n",
                 c->name.c_str(), sim::to_string(config.solver.method),
                 duration_text(cpu_s[c->name]).c_str());
  }

  // Cases are independent: one per thread; every file is written only once all succeeded.
  std::vector<std::pair<std::string, std::string>> outputs(cases.size());
  std::vector<std::string> summaries(cases.size());
  std::vector<std::string> names;
  for (const sim::Case* c : cases) names.push_back(c->name);
  RunProgress shown(names, config.solver.duration_s, progress || long_run,
                    std::chrono::milliseconds(progress ? 2000 : 60000), !progress);
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    tasks.push_back([&, i] {
      const sim::Case& c = *cases[i];
      sim::CaseResult result;
      const std::vector<sim::VehicleClass> classes = case_classes(c);
      sim::RunControl control = run_control(&core::interrupt_flag());
      control.road_time_s = shown.road_time(i);
      try {
        result = traffic
                     ? sim::run_traffic(classes, config.road, config.solver, c, control)
                     : sim::run_case(config.vehicle, config.road, law, config.solver, c, control);
        shown.finished(i);
      } catch (const sim::SolverError& e) {
        throw sim::SolverError("case \"" + c.name + "\" (" + sim::to_string(config.solver.method) +
                               "): " + e.what() + extrapolation_note(config, softness));
      }
      nlohmann::json json =
          traffic ? sim::case_to_json(classes, config.road, config.solver, c, result)
                  : sim::case_to_json(config.vehicle, config.road, law, config.solver, c, result);
      if (config.has_mixed_traffic()) add_class_softness(config, softness, json);
      const sim::CaseCalendar calendar = sim::case_calendar(
          config.traffic_clock.traffic, classes, result.t_s, result.amplitude_m,
          sim::grading_triggers(config.traffic_clock.trigger_depth_m, result.amplitude_m.front()));
      json["calendar"] = sim::calendar_to_json(calendar);
      summaries[i] = summary_line(c, result, calendar);
      outputs[i] = {paths[i], json.dump(1) + "\n"};
    });
  }
  core::run_parallel(tasks, jobs);
  core::throw_if_interrupted();
  const core::NewDirectoryGuard new_directory(out_dir);
  core::write_outputs(outputs, core::OutputKind::kChosenName);
  std::vector<SimOutput> written;
  for (std::size_t i = 0; i < paths.size(); ++i) written.push_back({paths[i], summaries[i]});
  return written;
}

}  // namespace washboard::app
