#include "config/softness.h"

#include <cstdio>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/input_file.h"
#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/input_error.h"

namespace washboard::app {

namespace {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::string text;
  try {
    text = core::read_input_file(path, core::kJsonLimitBytes, what);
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

law::SoftnessLaw vehicle_softness(const Config& config) {
  switch (config.softness.source) {
    case SoftnessSource::kTable1:
      return law::SoftnessLaw{};
    case SoftnessSource::kCustom:
      return config.softness.custom;
    case SoftnessSource::kFit:
      break;
  }
  const std::string& path = config.softness.fit_file;
  return fit::vehicle_law_from_json(read_fit_json(path), config.softness.fit_method, path);
}

double paper_extrapolation_factor() {
  return law::paper_vehicle_pressure_Pa() / fit::pressure_Pa(6.4, 0.06);
}

FitExtrapolation fit_extrapolation(const law::PressureRange& fitted, double pressure_Pa) {
  FitExtrapolation e;
  e.factor = fitted.outside_factor(pressure_Pa);
  // The paper's own vehicle is exactly at the paper's factor: not beyond it.
  e.beyond_paper = e.factor > paper_extrapolation_factor() * (1 + 1e-9);
  return e;
}

std::string far_extrapolation_warning(const std::string& names, double factor, bool up_to) {
  char text[400];
  std::snprintf(text, sizeof text,
                "vehicle %s: its softness law is the fit's P-laws %s%.3g times beyond the fitted "
                "loads' pressures (more than %.0f times: an extrapolation the data do not "
                "support; the paper's own vehicle is at %.3g)",
                names.c_str(), up_to ? "up to " : "", factor, kFarExtrapolation,
                paper_extrapolation_factor());
  return text;
}

std::vector<std::string> far_extrapolation_warnings(
    const std::vector<std::pair<std::string, double>>& factors, bool up_to) {
  std::vector<std::pair<double, std::string>> lines;  // factor, quoted names
  for (const auto& [name, factor] : factors) {
    if (!(factor > kFarExtrapolation)) continue;
    const std::string quoted = "\"" + name + "\"";
    if (!lines.empty() && lines.back().first == factor) {
      const std::string& names = lines.back().second;
      const bool again = names.size() >= quoted.size() &&
                         names.compare(names.size() - quoted.size(), quoted.size(), quoted) == 0;
      if (!again) lines.back().second += ", " + quoted;
    } else {
      lines.push_back({factor, quoted});
    }
  }
  std::vector<std::string> out;
  for (const auto& [factor, names] : lines)
    out.push_back(far_extrapolation_warning(names, factor, up_to));
  return out;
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
      s.law = laws_->at(s.pressure_Pa);
      s.from_fit = true;
      const FitExtrapolation e = fit_extrapolation(laws_->fitted, s.pressure_Pa);
      s.outside_factor = e.factor;
      s.extrapolated = e.beyond_paper;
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
