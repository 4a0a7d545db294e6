#include "report/summary_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "report/contact.h"
#include "report/onset.h"
#include "report/stripes.h"
#include "report/uncertainty_data.h"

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

// A map cell's axis values by name.
json cell_place(const PhaseMap& s, std::size_t index) {
  json place = json::object();
  std::size_t rest = index;
  for (std::size_t a = s.axis_values.size(); a-- > 0;) {
    place[s.parameters[a]] = s.axis_values[a][rest % s.axis_values[a].size()];
    rest /= s.axis_values[a].size();
  }
  return place;
}

json check_json(const PhaseMap& s, const MapCheck& check) {
  json out = {{"what", check.what}, {"status", check.outcome.status()}};
  if (check.outcome.failed) {
    out["message"] = check.outcome.message;
    return out;
  }
  const MapCheckSummary m = summarize(check, s.result);
  out["checked"] = m.checked;
  out["changed"] = m.changed;
  out["largest_growth_ratio_change"] = m.largest_change;
  out["largest_at"] = m.checked ? cell_place(s, m.largest_at) : json(nullptr);
  json cells = json::array();
  for (std::size_t i = 0; i < check.runs.size(); ++i) {
    const sim::SweepCell& map_cell = s.result.cells[check.cells[i]];
    cells.push_back({{"at", cell_place(s, check.cells[i])},
                     {"phase", sim::to_string(map_cell.phase)},
                     {"growth_ratio", map_cell.growth_ratio},
                     {"check_phase", sim::to_string(check.runs[i].phase)},
                     {"check_growth_ratio", check.runs[i].growth_ratio}});
  }
  out["cells"] = cells;
  return out;
}

json map_checks_json(const Settings& settings, const PhaseMap& s) {
  json out = {{"grid", sim::to_string(s.grid)},
              {"cells_per_wavelength", settings.solver.cells},
              {"resonance_cells", settings.solver.resonance_cells},
              {"labels", phase_counts(s)},
              {"refined", check_json(s, s.refined)},
              {"solvers", check_json(s, s.solvers)}};
  // The labels the other phase rule gives otherwise (docs/model.md §2.4 d).
  out["other_rule"] = sim::to_string(sim::other_phase_rule(settings.solver.phase_rule).start);
  out["other_rule_changes"] = rule_changes(s);
  // A quasi-static map's cells below its damping domain (§2.4 c), and how many of them the
  // other solver checked.
  if (s.quasi_static_min_gamma > 0) {
    const std::vector<std::size_t> outside = outside_quasi_static_domain(s, settings.vehicle);
    out["quasi_static_domain"] = {
        {"min_gamma", s.quasi_static_min_gamma},
        {"min_damping_kg_s",
         s.quasi_static_min_gamma * 2 * settings.vehicle.mass_kg * settings.vehicle.omega0_rad_s},
        {"cells_outside", outside.size()},
        {"outside_checked", checked_among(s.solvers, outside)}};
  }
  const long long paper = paper_grid_changes(s);
  out["paper_grid_changes"] = paper >= 0 ? json(paper) : json(nullptr);
  if (s.paper_grid_outcome.failed) out["paper_grid_message"] = s.paper_grid_outcome.message;
  json undetermined = json::array();
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    if (s.labels[i] == sim::Phase::kUndetermined) undetermined.push_back(cell_place(s, i));
  }
  out["undetermined"] = undetermined;
  return out;
}

json figures_json(const std::vector<DrawnFigure>& figures) {
  json out = json::array();
  for (const DrawnFigure& e : figures) {
    out.push_back({{"file", e.file},
                   {"number", e.number},
                   {"caption", e.caption},
                   {"pixel_sha256", e.pixel_sha256},
                   {"width", e.width},
                   {"height", e.height},
                   {"layout_overlaps", e.overlaps}});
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

json wavelength_run_json(const WavelengthRun& r) {
  const double l = r.selected_m();
  const double ratio = r.rms_ratio();
  json entry = {{"speed_m_s", r.speed_m_s},
                {"lambda_star_m", r.lambda_star_m},
                {"rms_ratio", std::isfinite(ratio) ? json(ratio) : json(nullptr)},
                {"selected_wavelength_m", std::isfinite(l) ? json(l) : json(nullptr)},
                {"status", r.run.outcome.status()}};
  if (r.run.outcome.failed) entry["message"] = r.run.outcome.message;
  const sim::RoadSpectra& s = r.run.result.spectra;
  if (!s.rms_m.empty()) {
    entry["rms_m"] = {s.rms_m.front(), s.rms_m.back()};  // at t = 0 and at the end
  }
  return entry;
}

// The wavelength selection (docs/model.md §2.8), or null when the report left it out.
// The doubt's summary: data/phase_uncertainty.json without its per-cell list, each method's
// count of cells that are corrugated for some sampled laws and not for others instead.
json uncertainty_json(const Facts& d) {
  const Uncertainty& u = d.uncertainty;
  if (!u.ran) return nullptr;
  json j = uncertainty_document(u);
  for (std::size_t i = 0; i < u.methods.size(); ++i) {
    const UncertaintyMethod& m = u.methods[i];
    json& jm = j["methods"][i];
    if (m.outcome.failed) continue;
    jm.erase("cells");
    int uncertain = 0;
    for (std::size_t k = 0; k < m.point.size(); ++k) {
      uncertain += m.cells[k][0] > 0 && m.cells[k][0] < m.samples - m.failed[k];
    }
    jm["uncertain_cells"] = uncertain;
    jm["map_cells"] = m.point.size();
  }
  j["file"] = "data/phase_uncertainty.json";
  return j;
}

json traffic_json(const Facts& d) {
  const MixedTraffic& t = d.traffic;
  json methods = json::array();
  for (const TrafficMethod& m : t.methods) {
    json jm{{"method", m.method}, {"status", m.outcome.status()}};
    if (m.outcome.failed) {
      jm["message"] = m.outcome.message;
      methods.push_back(jm);
      continue;
    }
    auto law = [](const sim::SoftnessLaw& l) {
      return json{{"alpha_per_mm", l.alpha_per_mm},
                  {"beta_per_mm", l.beta_per_mm},
                  {"gamma_a", l.gamma_a},
                  {"gamma_b", l.gamma_b}};
    };
    jm["vehicle_law"] = law(m.car_law);
    jm["heavy_law"] = law(m.heavy_law);
    jm["outside_fit_factor"] = m.outside_factor;
    jm["extrapolated"] = m.extrapolated;
    json cases = json::array();
    for (std::size_t i = 0; i < t.case_names.size(); ++i) {
      json runs = json::array();
      for (const TrafficRun& r : m.cases[i]) {
        json jr{{"share", r.share}, {"status", r.outcome.status()}};
        if (r.outcome.failed) {
          jr["message"] = r.outcome.message;
        } else {
          jr["phase"] = sim::to_string(r.phase);
          jr["growth_ratio"] = r.growth_ratio;
        }
        runs.push_back(jr);
      }
      cases.push_back({{"case", t.case_names[i]}, {"runs", runs}});
    }
    jm["cases"] = cases;
    methods.push_back(jm);
  }
  return {{"heavy",
           {{"name", t.heavy_name},
            {"mass_kg", t.heavy.mass_kg},
            {"speed_m_s", t.heavy.speed_m_s},
            {"contact_area_m2", t.heavy.contact_area_m2},
            {"omega0_rad_s", t.heavy.omega0_rad_s},
            {"damping_kg_s", t.heavy_damping_kg_s},
            {"pressure_Pa", t.heavy_pressure_Pa}}},
          {"vehicle_pressure_Pa", t.car_pressure_Pa},
          {"fitted_max_pressure_Pa", t.fitted.max_Pa},
          {"paper_extrapolation_factor", t.paper_factor},
          {"outside_fit_factor", t.outside_factor},
          {"far_extrapolation", t.far_extrapolated},
          {"far_extrapolation_limit", t.far_limit},
          {"solver", sim::to_string(t.method)},
          {"shares", t.shares},
          {"methods", methods}};
}

json wavelength_json(const Facts& d) {
  const WavelengthSelection& w = d.wavelength;
  if (!w.ran) return nullptr;
  json speeds = json::array();
  for (const WavelengthRun& r : w.speeds) speeds.push_back(wavelength_run_json(r));
  json measured = json::array();
  for (const MeasuredProfile& m : w.measured) {
    const WavelengthRun* model = w.at(m.speed_m_s);
    const double l = model ? model->selected_m() : std::nan("");
    json entry = {
        {"file", m.name},
        {"speed_m_s", m.speed_m_s},
        {"length_m", m.length_m},
        {"spacing_m", m.spacing_m},
        {"rms_m", m.rms_m},
        {"dominant_band_m", {m.band_min_m, m.band_max_m}},
        {"dominant_wavelength_m", std::isfinite(m.dominant_m) ? json(m.dominant_m) : json(nullptr)},
        {"model_wavelength_m", std::isfinite(l) ? json(l) : json(nullptr)},
        {"iso8608_class", m.iso_class.empty() ? json(nullptr) : json(m.iso_class)}};
    if (!std::isfinite(m.dominant_m)) entry["dominant_wavelength_reason"] = m.reason;
    measured.push_back(entry);
  }
  return {{"road_length_m", w.road.length_m},
          {"iso_class", w.iso_class},
          {"gd_n0_m3", w.road.roughness.gd_n0_m3},
          {"seed", w.road.roughness.seed},
          {"n_min_cycles_per_m", w.road.n_min_cycles_per_m},
          {"n_max_cycles_per_m", w.road.n_max_cycles_per_m},
          {"damping_kg_s", w.at_speed.run.c.damping_kg_s},
          {"field_range_m", {w.field_min_m, w.field_max_m}},
          {"at_speed", wavelength_run_json(w.at_speed)},
          {"speeds", speeds},
          {"measured_profiles", measured}};
}

// Each map's rows with their flattened cells, and the stripes located on it.
json stripes_json(const Stripes& s) {
  json maps = json::array();
  for (const StripeMap& m : s.maps) {
    json entry = {{"speed_m_s", m.speed_m_s},         {"omega0_rad_s", m.omega0_rad_s},
                  {"resonance_m", m.resonance_m},     {"wavelengths_m", m.wavelengths_m},
                  {"dampings_kg_s", m.dampings_kg_s}, {"status", m.outcome.status()}};
    if (m.outcome.failed) {
      entry["message"] = m.outcome.message;
      maps.push_back(entry);
      continue;
    }
    entry["flattened"] = flattened_counts(m);
    json stripes = json::array();
    for (const Stripe& st : locate_stripes(m, s.step)) {
      stripes.push_back({{"wavelength_m", m.wavelengths_m[st.row]},
                         {"from_m", m.wavelengths_m[st.first]},
                         {"to_m", m.wavelengths_m[st.last]},
                         {"flattened", st.flattened},
                         {"n", st.n},
                         {"offset_steps", st.offset_steps},
                         {"follows", st.follows()}});
    }
    entry["stripes"] = stripes;
    maps.push_back(entry);
  }
  return {{"step", s.step}, {"harmonics", s.harmonics}, {"maps", maps}};
}

json sensitivity_json(const Sensitivity& s) {
  json cells = json::array();
  for (const SensitivityCell& c : s.cells) {
    json entry = {{"name", c.name},
                  {"softness_argument", reading_name(c.reading)},
                  {"damping_kg_s", c.damping_kg_s},
                  {"initial_amplitude_m", c.amplitude_m},
                  {"duration_s", c.duration_s},
                  {"stated_phase", sim::to_string(c.stated)},
                  {"status", c.outcome.status()}};
    if (c.outcome.failed) {
      entry["message"] = c.outcome.message;
    } else {
      entry["phase"] = sim::to_string(c.phase);
      entry["growth_ratio"] = c.growth_ratio;
    }
    cells.push_back(entry);
  }
  return {{"amplitudes_m", s.amplitudes_m}, {"durations_s", s.durations_s}, {"cells", cells}};
}

// The roughness scan (docs/model.md §2.8), or null when the report left it out.
json roughness_json(const Facts& d) {
  const RoughnessScan& s = d.roughness;
  if (!s.ran) return nullptr;
  json runs = json::array();
  for (const RoughnessRun& r : s.runs) {
    const double ratio = r.rms_ratio();
    json entry = {{"rms0_m", r.rms0_m},
                  {"speed_m_s", r.speed_m_s},
                  {"reading", reading_name(r.reading)},
                  {"cells", r.cells},
                  {"status", !r.refused.empty() ? "refused" : r.run.outcome.status()},
                  {"rms_ratio", std::isfinite(ratio) ? json(ratio) : json(nullptr)}};
    if (!r.refused.empty()) entry["message"] = r.refused;
    if (r.run.outcome.failed) entry["message"] = r.run.outcome.message;
    runs.push_back(entry);
  }
  return {{"rms_levels_m", s.rms_levels_m}, {"speeds_m_s", s.speeds_m_s}, {"runs", runs}};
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
  summary["phase_map_checks"] = {{"height", map_checks_json(d.settings, d.sweep_height)},
                                 {"settlement", map_checks_json(d.settings, d.sweep_settlement)}};
  summary["softness_readings"] = readings_json(d);
  summary["heun_central"] = {{"status", d.heun.outcome.status()},
                             {"blew_up", d.heun.blew_up},
                             {"message", d.heun.message}};
  summary["linear_theory"] = linear_json(d);
  summary["wavelength_selection"] = wavelength_json(d);
  summary["roughness_scan"] = roughness_json(d);
  if (d.uncertainty.ran) summary["uncertainty"] = uncertainty_json(d);
  if (d.traffic.ran) summary["mixed_traffic"] = traffic_json(d);
  if (d.stripes.ran) summary["stripes"] = stripes_json(d.stripes);
  if (d.sensitivity.ran) summary["sensitivity"] = sensitivity_json(d.sensitivity);
  if (d.onset.ran) summary["onset"] = onset_json(d);
  if (d.contact.ran) summary["contact"] = contact_json(d);
  return summary.dump(1) + "\n";
}

}  // namespace washboard::report
