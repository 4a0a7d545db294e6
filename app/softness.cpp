#include "app/softness.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/physical_constants.h"
#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/input_error.h"
#include "fit/input_file.h"

namespace washboard::app {

namespace {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::string text;
  try {
    text = fit::read_input_file(path, fit::kJsonLimitBytes, what);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(path + ": " + what + " is not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

nlohmann::json read_fit_json(const std::string& path) {
  return read_json_file(path, "the fit results (softness.fit_file)");
}

sim::SoftnessLaw vehicle_softness(const Config& config) {
  switch (config.softness.source) {
    case SoftnessSource::kTable1:
      return sim::SoftnessLaw{};
    case SoftnessSource::kCustom:
      return config.softness.custom;
    case SoftnessSource::kFit:
      break;
  }
  const std::string& path = config.softness.fit_file;
  const nlohmann::json fit = read_fit_json(path);
  const fit::VehicleLaw law = fit::vehicle_law_from_json(fit, config.softness.fit_method, path);
  return {law.alpha_per_mm, law.beta_per_mm, law.gamma_a, law.gamma_b};
}

double contact_pressure_Pa(const sim::Vehicle& vehicle) {
  return vehicle.mass_kg * core::kStandardGravity_m_s2 / vehicle.contact_area_m2;
}

sim::SoftnessLaw fitted_vehicle_law(const fit::MethodResult& m) {
  return {m.vehicle.alpha.value, m.vehicle.beta.value, m.vehicle.gamma_a.value,
          m.vehicle.gamma_b.value};
}

double paper_extrapolation_factor() {
  const double vehicle = contact_pressure_Pa(sim::Vehicle{});  // 1000 kg on 0.16 m^2
  return vehicle / fit::pressure_Pa(6.4, 0.06);
}

ClassSoftnessLaws::ClassSoftnessLaws(const Config& config)
    : source_(config.softness.source), custom_(config.softness.custom) {
  if (source_ != SoftnessSource::kFit) return;
  const std::string& path = config.softness.fit_file;
  const nlohmann::json fit = read_fit_json(path);
  try {
    laws_ = fit::pressure_laws_from_json(fit, config.softness.fit_method, path);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  }
}

ClassSoftness ClassSoftnessLaws::at(const sim::Vehicle& vehicle) const {
  ClassSoftness s;
  s.pressure_Pa = contact_pressure_Pa(vehicle);
  switch (source_) {
    case SoftnessSource::kTable1:  // at the paper's pressure only (load_config checks)
      break;
    case SoftnessSource::kCustom:
      s.law = custom_;
      break;
    case SoftnessSource::kFit: {
      const fit::VehicleLaw v = laws_->at(s.pressure_Pa);
      s.law = {v.alpha_per_mm, v.beta_per_mm, v.gamma_a, v.gamma_b};
      s.from_fit = true;
      s.outside_factor = std::max(
          {1.0, s.pressure_Pa / laws_->fitted_max_Pa, laws_->fitted_min_Pa / s.pressure_Pa});
      // The paper's own vehicle is exactly at the paper's factor: not beyond it.
      s.extrapolated = s.outside_factor > paper_extrapolation_factor() * (1 + 1e-9);
      break;
    }
  }
  return s;
}

std::vector<ClassSoftness> traffic_softness(const Config& config) {
  const ClassSoftnessLaws laws(config);
  std::vector<ClassSoftness> out;
  for (const TrafficClass& k : config.traffic) out.push_back(laws.at(k.vehicle));
  return out;
}

std::vector<sim::VehicleClass> case_traffic(const Config& config,
                                            const std::vector<ClassSoftness>& softness,
                                            const sim::Case& c) {
  std::vector<sim::VehicleClass> out;
  for (std::size_t i = 0; i < config.traffic.size(); ++i) {
    const TrafficClass& k = config.traffic[i];
    out.push_back(
        {k.name, k.vehicle, k.damping_kg_s.value_or(c.damping_kg_s), k.share, softness[i].law});
  }
  return out;
}

}  // namespace washboard::app
