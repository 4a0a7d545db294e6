#include "sim/case_json.h"

#include <cmath>
#include <string>

#include "sim/run_plan.h"

namespace washboard::sim {
namespace {

void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw SolverError("case result has a non-finite " + what);
}

nlohmann::json finite_array(const std::vector<double>& v, const std::string& what) {
  for (double x : v) require_finite(x, what);
  return nlohmann::json(v);
}

// The initial profile's parameters beside the others; the sine's wavelength and amplitude
// mean nothing for it and are left out.
void add_road_parameters(const Road& road, nlohmann::json& p) {
  p.erase("wavelength_m");
  p.erase("initial_amplitude_m");
  p["road_initial"] = to_string(road.initial);
  p["n_min_cycles_per_m"] = road.n_min_cycles_per_m;
  p["n_max_cycles_per_m"] = road.n_max_cycles_per_m;
  if (road.initial == RoadInitial::kFile) {
    p["measured_spacing_m"] = road.measured_spacing_m;
    p["measured_points"] = road.measured_height_m.size();
    p["measured_periodic"] = road.measured_periodic;
    return;
  }
  const Roughness& r = road.roughness;
  p["seed"] = r.seed;
  if (r.spectrum == Roughness::Spectrum::kWhite) {
    p["roughness"] = "white";
    p["rms_m"] = r.rms_m;
  } else {
    p["roughness"] = "power-law";
    p["gd_n0_m3"] = r.gd_n0_m3;
    p["waviness"] = r.waviness;
  }
}

// NaN (no peak) is null: JSON has no NaN.
nlohmann::json or_null(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a;
}

nlohmann::json spectra_json(const RoadSpectra& s) {
  nlohmann::json gd = nlohmann::json::array();
  for (const auto& row : s.gd_m3) gd.push_back(finite_array(row, "spectrum gd_m3"));
  return {{"n_cycles_per_m", finite_array(s.n_cycles_per_m, "spectrum n_cycles_per_m")},
          {"bin_cycles_per_m", s.bin_cycles_per_m},
          {"gd_m3", gd},
          {"rms_m", finite_array(s.rms_m, "spectrum rms_m")},
          {"dominant_wavelength_m", or_null(s.dominant_wavelength_m)},
          {"dominant_band_m", {s.band_min_m, s.band_max_m}}};
}

}  // namespace

nlohmann::json calendar_to_json(const CaseCalendar& k) {
  using nlohmann::json;
  json passes = json::array(), days = json::array();
  for (const CalendarTime& t : k.outputs) {
    passes.push_back(t.passes);
    days.push_back(t.days);
  }
  json triggers = json::array();
  for (const NamedTrigger& n : k.triggers) {
    const TriggerTime& r = n.time;
    json entry = {{"name", n.name},
                  {"amplitude_m", r.trigger_m},
                  {"reached", r.reached},
                  {"final_amplitude_m", r.final_amplitude_m},
                  {"last_tenth_change", r.last_tenth_change},
                  {"saturated", r.saturated}};
    if (r.reached) {
      entry["loading_s"] = n.at.loading_s, entry["passes"] = n.at.passes, entry["days"] = n.at.days;
    } else {
      entry["loading_s"] = entry["passes"] = entry["days"] = -1;  // as half_amplitude_time_s
    }
    triggers.push_back(entry);
  }
  json out = {{"vehicles_per_day", k.traffic.vehicles_per_day},
              {"axles_per_vehicle", k.traffic.axles_per_vehicle},
              {"patch_length_m", k.patch_length_m},
              {"loading_s_per_day", k.loading_s_per_day},
              {"passes", passes},
              {"days", days},
              {"triggers", triggers}};
  // Mixed traffic: each class's vehicles a day (one class's is vehicles_per_day itself).
  if (k.class_volumes.size() > 1) out["class_vehicles_per_day"] = k.class_volumes;
  return out;
}

namespace {

// The file of one vehicle (`plan` its run's, or the traffic's whose first class it is).
nlohmann::json case_json(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                         const SolverOptions& options, const Case& c, const RunPlan& plan,
                         const CaseResult& result) {
  using nlohmann::json;
  json parameters = {
      {"mass_kg", vehicle.mass_kg},
      {"speed_m_s", vehicle.speed_m_s},
      {"contact_area_m2", vehicle.contact_area_m2},
      {"omega0_rad_s", vehicle.omega0_rad_s},
      {"initial_amplitude_m", road.initial_amplitude_m},
      {"road_length_m", plan.road_length_m},
      {"softness_argument",
       road.softness_argument == SoftnessArgument::kHeight ? "height" : "settlement"},
      {"alpha_per_mm", law.alpha_per_mm},
      {"beta_per_mm", law.beta_per_mm},
      {"gamma_a", law.gamma_a},
      {"gamma_b", law.gamma_b},
      {"wavelength_m", c.wavelength_m},
      {"damping_kg_s", c.damping_kg_s},
      {"grid", to_string(options.grid)},
      {"cells_per_wavelength", options.cells},
      {"resonance_cells", options.resonance_cells},
      {"cells", plan.cells},
      {"courant", options.courant},
      {"duration_s", options.duration_s},
      {"outputs", options.outputs},
      {"rtol", options.rtol},
  };
  if (road.initial != RoadInitial::kSine) add_road_parameters(road, parameters);
  // Only where it is not the paper's: bilateral case files stay as they were.
  if (vehicle.contact == Contact::kUnilateral) parameters["contact"] = to_string(vehicle.contact);
  for (const auto& [key, value] : parameters.items()) {
    if (value.is_number()) require_finite(value.get<double>(), "parameter " + key);
  }
  json snapshots = json::array();
  for (const Snapshot& s : result.snapshots) {
    require_finite(s.t_s, "snapshot time");
    snapshots.push_back({{"t_s", s.t_s},
                         {"x_m", finite_array(s.x_m, "snapshot x_m")},
                         {"H_m", finite_array(s.H_m, "snapshot H_m")},
                         {"Z_m", finite_array(s.Z_m, "snapshot Z_m")}});
  }
  require_finite(result.growth_ratio, "growth_ratio");
  require_finite(result.trend_ratio, "trend_ratio");
  require_finite(result.stats.wall_s, "wall_s");
  json out{
      {"case", result.case_name},
      {"solver", to_string(result.method)},
      {"parameters", parameters},
      {"t_s", finite_array(result.t_s, "t_s")},
      {"amplitude_m", finite_array(result.amplitude_m, "amplitude_m")},
      {"mean_height_m", finite_array(result.mean_height_m, "mean_height_m")},
      {"phase", to_string(result.phase)},
      {"growth_ratio", result.growth_ratio},
      {"trend_ratio", result.trend_ratio},
      {"half_amplitude_time_s", result.half_amplitude_time_s},
      {"snapshots", snapshots},
      {"stats",
       {{"steps", result.stats.steps},
        {"cell_updates", result.stats.cell_updates},
        {"wall_s", result.stats.wall_s}}},
  };
  if (!result.spectra.empty()) out["spectrum"] = spectra_json(result.spectra);
  if (vehicle.contact == Contact::kUnilateral) {
    out["airborne_fraction"] = finite_array(result.lifted_fraction, "airborne_fraction");
  }
  return out;
}

}  // namespace

nlohmann::json case_to_json(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                            const SolverOptions& options, const Case& c, const CaseResult& result) {
  return case_json(vehicle, road, law, options, c, plan_run(vehicle, road, options, c), result);
}

nlohmann::json case_to_json(const std::vector<VehicleClass>& traffic, const Road& road,
                            const SolverOptions& options, const Case& c, const CaseResult& result) {
  const VehicleClass& first = traffic.front();
  Case with_damping = c;
  with_damping.damping_kg_s = first.damping_kg_s;
  // The traffic's grid (its envelope's: sim/grid.h envelope_vehicle), as the run had it.
  nlohmann::json out = case_json(first.vehicle, road, first.law, options, with_damping,
                                 plan_run(traffic, road, options, c), result);
  if (traffic.size() == 1) return out;
  nlohmann::json& p = out["parameters"];
  for (const char* key : {"mass_kg", "speed_m_s", "contact_area_m2", "omega0_rad_s", "damping_kg_s",
                          "alpha_per_mm", "beta_per_mm", "gamma_a", "gamma_b"}) {
    p.erase(key);
  }
  nlohmann::json classes = nlohmann::json::array();
  for (const VehicleClass& k : traffic) {
    const Vehicle& v = k.vehicle;
    classes.push_back({{"name", k.name},
                       {"share", k.share},
                       {"mass_kg", v.mass_kg},
                       {"speed_m_s", v.speed_m_s},
                       {"contact_area_m2", v.contact_area_m2},
                       {"omega0_rad_s", v.omega0_rad_s},
                       {"damping_kg_s", k.damping_kg_s},
                       {"pressure_Pa", contact_pressure_Pa(v)},
                       {"alpha_per_mm", k.law.alpha_per_mm},
                       {"beta_per_mm", k.law.beta_per_mm},
                       {"gamma_a", k.law.gamma_a},
                       {"gamma_b", k.law.gamma_b}});
  }
  p["traffic"] = classes;
  return out;
}

CaseResult case_from_json(const nlohmann::json& json) {
  CaseResult r;
  r.case_name = json.at("case").get<std::string>();
  const std::string solver = json.at("solver").get<std::string>();
  bool known = false;
  for (Method m : {Method::kMacCormack, Method::kHeunCentral, Method::kQuasiStatic,
                   Method::kCharacteristics}) {
    if (solver == to_string(m)) r.method = m, known = true;
  }
  if (!known) throw std::runtime_error("case result: unknown solver \"" + solver + "\"");
  r.t_s = json.at("t_s").get<std::vector<double>>();
  r.amplitude_m = json.at("amplitude_m").get<std::vector<double>>();
  r.mean_height_m = json.at("mean_height_m").get<std::vector<double>>();
  if (r.amplitude_m.empty() || r.t_s.size() != r.amplitude_m.size()) {
    throw std::runtime_error("case result: t_s and amplitude_m differ in length");
  }
  const std::string phase = json.at("phase").get<std::string>();
  known = false;
  for (Phase p : {Phase::kCorrugated, Phase::kFlattened, Phase::kMarginal, Phase::kUndetermined}) {
    if (phase == to_string(p)) r.phase = p, known = true;
  }
  if (!known) throw std::runtime_error("case result: unknown phase \"" + phase + "\"");
  r.growth_ratio = json.at("growth_ratio").get<double>();
  r.final_amplitude_m = r.amplitude_m.back();
  // Derived, as the solver derives it (sim/solver.cpp).
  const std::vector<double>& G = r.amplitude_m;
  r.trend_ratio = G.size() > 1 && G[1] > 0 ? G.back() / G[1] : 0.0;
  r.half_amplitude_time_s = json.value("half_amplitude_time_s", -1.0);
  if (json.contains("airborne_fraction")) {
    r.lifted_fraction = json.at("airborne_fraction").get<std::vector<double>>();
  }
  for (const auto& s : json.at("snapshots")) {
    r.snapshots.push_back({s.at("t_s").get<double>(), s.at("x_m").get<std::vector<double>>(),
                           s.at("H_m").get<std::vector<double>>(),
                           s.at("Z_m").get<std::vector<double>>()});
  }
  if (json.contains("spectrum")) {
    const auto& s = json.at("spectrum");
    RoadSpectra& sp = r.spectra;
    sp.n_cycles_per_m = s.at("n_cycles_per_m").get<std::vector<double>>();
    sp.bin_cycles_per_m = s.at("bin_cycles_per_m").get<double>();
    sp.gd_m3 = s.at("gd_m3").get<std::vector<std::vector<double>>>();
    sp.rms_m = s.at("rms_m").get<std::vector<double>>();
    for (const auto& d : s.at("dominant_wavelength_m"))
      sp.dominant_wavelength_m.push_back(d.is_null() ? std::nan("") : d.get<double>());
    sp.band_min_m = s.at("dominant_band_m").at(0).get<double>();
    sp.band_max_m = s.at("dominant_band_m").at(1).get<double>();
  }
  const auto& stats = json.at("stats");
  r.stats.steps = stats.at("steps").get<long long>();
  r.stats.cell_updates = stats.at("cell_updates").get<long long>();
  r.stats.wall_s = stats.at("wall_s").get<double>();
  return r;
}

}  // namespace washboard::sim
