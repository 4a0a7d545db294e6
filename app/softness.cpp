#include "app/softness.h"

#include <nlohmann/json.hpp>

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
  const nlohmann::json fit = read_json_file(path, "the fit results (softness.fit_file)");
  const fit::VehicleLaw law = fit::vehicle_law_from_json(fit, config.softness.fit_method, path);
  return {law.alpha_per_mm, law.beta_per_mm, law.gamma_a, law.gamma_b};
}

}  // namespace washboard::app
