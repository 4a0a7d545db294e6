#include <algorithm>
#include <cmath>

#include "core/physical_constants.h"
#include "fit/fit.h"

namespace washboard::fit {

namespace {

using nlohmann::json;

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json est(const Estimate& e, const std::optional<double>& mc = std::nullopt) {
  json j{{"value", num(e.value)}, {"sigma", e.sigma ? num(*e.sigma) : json(nullptr)}};
  if (mc) j["sigma_mc"] = num(*mc);
  return j;
}

json matrix(const std::optional<Matrix>& m) {
  if (!m) return nullptr;
  json rows = json::array();
  for (const auto& r : *m) {
    json row = json::array();
    for (double v : r) row.push_back(num(v));
    rows.push_back(row);
  }
  return rows;
}

json stats(const FitStatistics& s) {
  json j{{"status", s.status},
         {"message", s.message},
         {"covariance_scaling", s.covariance_scaling},
         {"points", s.points},
         {"parameters", s.parameters},
         {"iterations", s.iterations},
         {"chi2", num(s.chi2)},
         {"reduced_chi2", num(s.reduced_chi2)},
         {"aic", num(s.aic)},
         {"bic", num(s.bic)}};
  if (!s.parameter_names.empty()) j["parameter_names"] = s.parameter_names;
  j["correlation"] = s.correlation.empty() ? json(nullptr) : matrix(s.correlation);
  return j;
}

json line(const LineFit& l) {
  json j{{"slope", num(l.slope)},
         {"intercept", num(l.intercept)},
         {"dH_min_mm", num(l.dH_min_mm)},
         {"dH_max_mm", num(l.dH_max_mm)},
         {"statistics", stats(l.statistics)}};
  if (l.covariance) {
    const auto& c = *l.covariance;
    j["covariance"] = json::array({json::array({c[0], c[1]}), json::array({c[2], c[3]})});
  } else {
    j["covariance"] = nullptr;
  }
  return j;
}

// A vehicle estimate of `law`'s values, without sigmas (a fit.json's law read back).
VehicleEstimate estimate_of(const law::SoftnessLaw& law) {
  VehicleEstimate out;
  out.alpha.value = law.alpha_per_mm;
  out.beta.value = law.beta_per_mm;
  out.gamma_a.value = law.gamma_a;
  out.gamma_b.value = law.gamma_b;
  return out;
}

json truth_params(const law::SoftnessLaw& t) {
  return {{"alpha", t.alpha_per_mm},
          {"beta", t.beta_per_mm},
          {"gamma_a", t.gamma_a},
          {"gamma_b", t.gamma_b},
          {"dHc_mm", t.crossover_mm()}};
}

json method_json(const MethodResult& m, bool with_points) {
  json j;
  j["description"] = m.description;
  j["status"] = m.status;
  j["failure"] = m.failure.empty() ? json(nullptr) : json(m.failure);
  j["wall_s"] = m.wall_s;
  json loads = json::array();
  for (const LoadResult& l : m.loads) {
    json lj{{"mass_kg", l.mass_kg},      {"pressure_Pa", l.pressure_Pa},
            {"excluded", l.excluded},    {"points", static_cast<int>(l.points.size())},
            {"dropped", l.dropped},      {"alpha", est(l.alpha)},
            {"beta", est(l.beta)},       {"gamma_a", est(l.gamma_a)},
            {"gamma_b", est(l.gamma_b)}, {"dHc_mm", est(l.dHc_mm)}};
    lj["reading_count"] = static_cast<long>(l.readings.size());
    if (with_points) {
      // Columns, not one object per point: a 1 Hz logger gives 10^5 points a load. The
      // readings themselves are the data file's (`source`), not repeated here.
      json dH = json::array(), c = json::array(), interval = json::array();
      json right = json::array(), left = json::array();
      for (std::size_t i = 0; i < l.points.size(); ++i) {
        const SoftnessPoint& p = l.points[i];
        dH.push_back(p.dH_mid_mm);
        c.push_back(p.c_m_per_Pa_s);
        interval.push_back(p.interval);
        if (p.right) right.push_back(i);
        if (p.left) left.push_back(i);
      }
      lj["softness_points"] = {{"dH_mid_mm", std::move(dH)},
                               {"c_m_per_Pa_s", std::move(c)},
                               {"interval", std::move(interval)},
                               {"right", std::move(right)},
                               {"left", std::move(left)}};
      lj["right_fit"] = line(l.right);
      lj["left_fit"] = line(l.left);
    }
    if (!l.model_settlement_mm.empty()) lj["model_settlement_mm"] = l.model_settlement_mm;
    loads.push_back(lj);
  }
  j["loads"] = loads;
  json plaws = json::object();
  for (const PressureLaw& p : m.plaws) {
    json pj{{"coefficients", json::array()},
            {"covariance", matrix(p.covariance_P)},
            {"pressure_scale_Pa", p.pressure_scale_Pa},
            {"coefficients_scaled", json::array()},
            {"covariance_scaled", matrix(p.covariance_p)},
            {"masses_kg", p.masses_kg},
            {"statistics", stats(p.statistics)}};
    for (double c : p.coefficients_P) pj["coefficients"].push_back(num(c));
    for (double c : p.coefficients_p) pj["coefficients_scaled"].push_back(num(c));
    plaws[p.parameter] = pj;
  }
  j["plaws"] = plaws;
  const auto& mc = m.monte_carlo;
  auto mcs = [&](int i) -> std::optional<double> {
    if (!mc) return std::nullopt;
    return mc->sigma[i];
  };
  j["vehicle"] = {{"pressure_Pa", m.vehicle.pressure_Pa},
                  {"alpha", est(m.vehicle.alpha, mcs(0))},
                  {"beta", est(m.vehicle.beta, mcs(1))},
                  {"gamma_a", est(m.vehicle.gamma_a, mcs(2))},
                  {"gamma_b", est(m.vehicle.gamma_b, mcs(3))},
                  {"dHc_mm", est(m.vehicle.dHc_mm, mcs(4))},
                  {"covariance_parameters", {"alpha", "beta", "gamma_a", "gamma_b"}},
                  {"covariance", matrix(m.vehicle.covariance)}};
  j["statistics"] = stats(m.statistics);
  if (mc) {
    json mj{{"realisations", mc->realisations},
            {"failed", mc->failed},
            {"seed", mc->seed},
            {"wall_s", mc->wall_s}};
    const char* names[5] = {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"};
    for (int i = 0; i < 5; ++i)
      mj["vehicle"][names[i]] = {{"mean", num(mc->mean[i])},
                                 {"sigma", num(mc->sigma[i])},
                                 {"sigma_robust", num(mc->sigma_robust[i])}};
    j["monte_carlo"] = mj;
  } else {
    j["monte_carlo"] = nullptr;
  }
  return j;
}

}  // namespace

nlohmann::json to_json(const FitReport& r) {
  json j;
  j["source"] = r.source;
  j["synthetic"] = r.synthetic;
  j["metadata"] = r.metadata;
  j["specimen"] = {{"diameter_m", r.specimen_diameter_m},
                   {"height_m", r.specimen_height_m},
                   {"gravity_m_s2", core::kStandardGravity_m_s2}};
  j["units"] = {{"dH", "mm"},
                {"c", "m/(Pa s)"},
                {"log", "log10 c"},
                {"alpha_beta", "1/mm"},
                {"plaw_coefficients", "lowest power first, in P [Pa]"}};
  j["options"] = {{"exclude_masses_kg", r.options.exclude_masses_kg},
                  {"right_points", r.options.right_points},
                  {"left_points", r.options.left_points},
                  {"vehicle_pressure_Pa", r.options.vehicle_pressure_Pa},
                  {"monte_carlo_realisations", r.options.monte_carlo_realisations},
                  {"monte_carlo_seed", r.options.monte_carlo_seed},
                  {"methods", r.options.methods}};
  json methods = json::object();
  for (const MethodResult& m : r.methods) methods[m.name] = method_json(m, m.name == kMethodPaper);
  j["methods"] = methods;
  if (r.truth) {
    json t;
    t["seed"] = r.truth->seed;
    t["vehicle"] = truth_params(r.truth->vehicle);
    t["vehicle"]["pressure_Pa"] = r.truth->vehicle_pressure_Pa;
    t["loads"] = json::array();
    for (const auto& l : r.truth->loads) {
      json lj = truth_params(l.parameters);
      lj["mass_kg"] = l.mass_kg;
      lj["pressure_Pa"] = l.pressure_Pa;
      t["loads"].push_back(lj);
    }
    j["truth"] = t;
  } else {
    j["truth"] = nullptr;
  }
  return j;
}

std::string compact_number_arrays(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    out += ch;
    if (in_string) {
      if (ch == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (ch == '"') {
        in_string = false;
      }
      continue;
    }
    if (ch == '"') {
      in_string = true;
      continue;
    }
    if (ch != '[') continue;
    const std::size_t end = text.find_first_of("[]{}\"", i + 1);
    if (end == std::string::npos || text[end] != ']') continue;
    // A flat array of numbers (or nulls): one line, "[1, 2, 3]".
    bool space = false;
    for (std::size_t k = i + 1; k < end; ++k) {
      const char d = text[k];
      if (d == ' ' || d == '\n') {
        space = true;
        continue;
      }
      if (space && out.back() == ',') out += ' ';
      space = false;
      out += d;
    }
    out += ']';
    i = end;
  }
  return out;
}

std::string to_json_text(const FitReport& report) {
  return compact_number_arrays(to_json(report).dump(1)) + "\n";
}

law::SoftnessLaw vehicle_law_from_json(const nlohmann::json& fj, const std::string& method,
                                       const std::string& source) {
  auto fail = [&](const std::string& what) -> law::SoftnessLaw {
    throw InputError(source, 0, what);
  };
  if (!fj.is_object() || !fj.contains("methods") || !fj["methods"].is_object())
    return fail("not a fit.json: no 'methods' object");
  const auto& ms = fj["methods"];
  if (!ms.contains(method)) {
    std::string known;
    for (auto it = ms.begin(); it != ms.end(); ++it)
      known += (known.empty() ? "" : ", ") + it.key();
    return fail("fit method '" + method + "' not in the file (it has: " + known + ")");
  }
  const auto& m = ms[method];
  if (!m.is_object() || !m.contains("vehicle") || !m["vehicle"].is_object())
    return fail("methods." + method + ".vehicle is missing");
  const auto& v = m["vehicle"];
  auto get = [&](const char* key) -> double {
    if (!v.contains(key) || !v[key].is_object() || !v[key].contains("value") ||
        !v[key]["value"].is_number())
      throw InputError(source, 0,
                       "methods." + method + ".vehicle." + key +
                           ".value is missing or not a number (the fit may have failed)");
    const double x = v[key]["value"].get<double>();
    if (!std::isfinite(x))
      throw InputError(source, 0, "methods." + method + ".vehicle." + key + ".value is not finite");
    return x;
  };
  return {get("alpha"), get("beta"), get("gamma_a"), get("gamma_b")};
}

VehicleEstimate vehicle_estimate_from_json(const nlohmann::json& fj, const std::string& method,
                                           const std::string& source) {
  VehicleEstimate out = estimate_of(vehicle_law_from_json(fj, method, source));  // checks them
  const auto& v = fj["methods"][method]["vehicle"];
  if (v.contains("pressure_Pa") && v["pressure_Pa"].is_number()) {
    out.pressure_Pa = v["pressure_Pa"].get<double>();
  }
  if (!v.contains("covariance") || v["covariance"].is_null()) return out;
  const auto& c = v["covariance"];
  Matrix m;
  bool ok = c.is_array() && c.size() == 4;
  for (std::size_t i = 0; ok && i < 4; ++i) {
    ok = c[i].is_array() && c[i].size() == 4;
    m.emplace_back();
    for (std::size_t j = 0; ok && j < 4; ++j) {
      ok = c[i][j].is_number() && std::isfinite(c[i][j].get<double>());
      if (ok) m.back().push_back(c[i][j].get<double>());
    }
  }
  if (!ok) {
    throw InputError(source, 0,
                     "methods." + method + ".vehicle.covariance is not a 4 x 4 matrix of numbers");
  }
  out.covariance = std::move(m);
  return out;
}

law::PressureLaws pressure_laws_from_json(const nlohmann::json& fj, const std::string& method,
                                          const std::string& source) {
  // The fields pressure_laws() reads, from the file into a MethodResult.
  MethodResult read;
  read.name = method;
  read.vehicle = estimate_of(vehicle_law_from_json(fj, method, source));  // checks them
  const auto& m = fj["methods"][method];
  const std::string where = "methods." + method;
  auto number = [&](const nlohmann::json& v, const std::string& what) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw InputError(source, 0, where + "." + what + " is missing or not a finite number");
    return v.get<double>();
  };
  read.vehicle.pressure_Pa =
      number(m["vehicle"].value("pressure_Pa", nlohmann::json()), "vehicle.pressure_Pa");
  if (!m.contains("plaws") || !m["plaws"].is_object())
    throw InputError(source, 0, where + ".plaws is missing (the fit has no P-laws)");
  std::vector<double> masses;
  for (const char* name : kParamNames) {
    const nlohmann::json pl = m["plaws"].value(name, nlohmann::json());
    const nlohmann::json coefficients =
        pl.is_object() ? pl.value("coefficients", nlohmann::json()) : nlohmann::json();
    if (!coefficients.is_array() || coefficients.size() != 3)
      throw InputError(source, 0, where + ".plaws." + name + ".coefficients must be 3 numbers");
    PressureLaw& law = read.plaws.emplace_back();
    law.parameter = name;
    for (int a = 0; a < 3; ++a) {
      law.coefficients_P[a] =
          number(coefficients[a], std::string("plaws.") + name + ".coefficients");
    }
    if (pl.contains("masses_kg") && pl["masses_kg"].is_array()) {
      for (const auto& mass : pl["masses_kg"]) law.masses_kg.push_back(number(mass, "masses_kg"));
    }
    masses.insert(masses.end(), law.masses_kg.begin(), law.masses_kg.end());
  }
  for (const auto& load : m.value("loads", nlohmann::json::array())) {
    if (!load.is_object()) throw InputError(source, 0, where + ".loads[] must be objects");
    LoadResult& lr = read.loads.emplace_back();
    lr.mass_kg = number(load.value("mass_kg", nlohmann::json()), "loads[].mass_kg");
    // Only the fitted loads' pressures are needed (and required).
    if (std::find(masses.begin(), masses.end(), lr.mass_kg) == masses.end()) continue;
    lr.pressure_Pa = number(load.value("pressure_Pa", nlohmann::json()), "loads[].pressure_Pa");
  }
  law::PressureLaws out = pressure_laws(read);
  if (out.fitted.empty())
    throw InputError(source, 0, where + ": the loads the P-laws were fitted to are not listed");
  return out;
}

}  // namespace washboard::fit
