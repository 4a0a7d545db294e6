#include "report/summary_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

namespace washboard::report {
namespace {

using nlohmann::json;

json estimate_json(const fit::Estimate& e) {
  return {{"value", e.value}, {"sigma", e.sigma ? json(*e.sigma) : json(nullptr)}};
}

json versions_json(const Provenance& p) {
  return {{"program", p.program_version},     {"git_commit", p.git_commit},
          {"git_dirty", p.git_dirty},         {"ceres", p.ceres_version},
          {"mesa_renderer", p.mesa_renderer}, {"gl_version", p.gl_version},
          {"freetype", p.freetype_version},   {"gl_backend", p.gl_backend}};
}

json figures_json(const std::vector<DrawnFigure>& figures) {
  json out = json::array();
  for (const DrawnFigure& e : figures) {
    out.push_back({{"file", e.file},
                   {"number", e.number},
                   {"caption", e.caption},
                   {"pixel_sha256", e.pixel_sha256},
                   {"width", e.width},
                   {"height", e.height}});
  }
  return out;
}

// A run's phase and growth ratio, null when it failed (then with its message).
void add_result(json& entry, const CaseRun& run) {
  entry["status"] = run.outcome.status();
  if (run.outcome.failed) {
    entry["message"] = run.outcome.message;
    entry["phase"] = nullptr;
    entry["growth_ratio"] = nullptr;
  } else {
    entry["phase"] = sim::to_string(run.result.phase);
    entry["growth_ratio"] = run.result.growth_ratio;
  }
}

json cases_json(const Facts& d) {
  json out = json::array();
  for (const auto* list : {&d.cases, &d.cases_quasi, &d.cases_fitted}) {
    for (const CaseRun& run : *list) {
      json entry = {
          {"name", run.name}, {"solver", sim::to_string(run.solver.method)}, {"softness", run.law}};
      add_result(entry, run);
      out.push_back(entry);
    }
  }
  return out;
}

json readings_json(const Facts& d) {
  json out = json::array();
  for (const ReadingRun& r : d.readings) {
    json entry = {{"name", r.run.name},
                  {"softness_argument", reading_name(r.reading)},
                  {"wavelength_m", r.run.c.wavelength_m},
                  {"damping_kg_s", r.run.c.damping_kg_s},
                  {"solver", sim::to_string(r.run.solver.method)},
                  {"softness", r.run.law},
                  {"stated_phase", sim::to_string(r.stated)}};
    add_result(entry, r.run);
    out.push_back(entry);
  }
  return out;
}

json vehicle_json(const Facts& d) {
  json vehicle;
  vehicle["pressure_Pa"] = paper_method(d).vehicle.pressure_Pa;
  json table = json::object();
  for (int k = 0; k < 5; ++k) table[kVehicleKeys[k]] = table1(k);
  vehicle["table1"] = table;
  if (d.fit.truth) {
    json truth = json::object();
    for (int k = 0; k < 5; ++k) truth[kVehicleKeys[k]] = truth_of(d.fit.truth->vehicle, k);
    vehicle["truth"] = truth;
  }
  json methods = json::object();
  for (const fit::MethodResult& m : d.fit.methods) {
    json entry = {{"status", m.failure.empty() ? "ok" : "failed"}, {"fit_status", m.status}};
    if (!m.failure.empty()) entry["message"] = m.failure;
    for (int k = 0; k < 5; ++k) {
      json e = estimate_json(param_of(m.vehicle, k));
      if (m.monte_carlo) e["monte_carlo_sigma"] = m.monte_carlo->sigma[k];
      entry[kVehicleKeys[k]] = e;
    }
    methods[m.name] = entry;
  }
  vehicle["methods"] = methods;
  return vehicle;
}

json linear_json(const Facts& d) {
  json out = json::array();
  for (const LinearCheck& r : d.linear) {
    auto rate = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json entry = {{"wavelength_m", r.wavelength_m},
                  {"damping_kg_s", r.damping_kg_s},
                  {"status", r.outcome.status()},
                  {"analytic_per_s", r.analytic_per_s},
                  {"maccormack_per_s", rate(r.maccormack_per_s)},
                  {"quasi_static_per_s", rate(r.quasi_static_per_s)}};
    if (r.outcome.failed) entry["message"] = r.outcome.message;
    out.push_back(entry);
  }
  return out;
}

}  // namespace

std::string summary_json(const Facts& d, const std::vector<DrawnFigure>& figures) {
  json summary;
  summary["versions"] = versions_json(d.provenance);
  summary["built_utc"] = d.provenance.built_utc;
  summary["config_sha256"] = d.settings.sha256;
  json timings = json::object();
  for (const auto& [stage, s] : d.timings) timings[stage] = s;
  summary["timings"] = timings;
  summary["figures"] = figures_json(figures);
  summary["cases"] = cases_json(d);
  summary["vehicle"] = vehicle_json(d);
  json phases = json::object();
  phases["height"] = phase_counts(d.sweep_height);
  phases["settlement"] = phase_counts(d.sweep_settlement);
  summary["phase_diagrams"] = phases;
  summary["softness_readings"] = readings_json(d);
  summary["heun_central"] = {{"status", d.heun.outcome.status()},
                             {"blew_up", d.heun.blew_up},
                             {"message", d.heun.message}};
  summary["linear_theory"] = linear_json(d);
  return summary.dump(1) + "\n";
}

}  // namespace washboard::report
