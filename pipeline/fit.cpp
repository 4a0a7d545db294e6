#include "pipeline/fit.h"

#include <optional>

#include "config/softness.h"
#include "core/input_file.h"
#include "core/interrupt.h"

namespace washboard::app {

std::string consolidation_text(const std::string& data_file) {
  if (data_file.empty()) return fit::synthesize_csv(fit::SynthRecipe{});
  return core::read_input_file(data_file, core::kCsvLimitBytes, "the consolidation data");
}

fit::Dataset parse_consolidation_data(const std::string& text, const std::string& data_file) {
  return fit::parse_consolidation_csv(text, data_file.empty() ? kBuiltinDataName : data_file);
}

fit::FitReport compute_fit(const Config& config, const std::string& data_file) {
  return compute_fit(config, parse_consolidation_data(consolidation_text(data_file), data_file));
}

fit::FitReport compute_fit(const Config& config, const fit::Dataset& data) {
  fit::FitOptions options = config.fit.options;
  options.vehicle_pressure_Pa = contact_pressure_Pa(config.vehicle);
  options.stop = &core::interrupt_flag();
  // The truth is known only for data this recipe made: same seed, said so in the header.
  std::optional<fit::SynthRecipe> recipe;
  if (data.synthetic) {
    recipe = load_synth_recipe(config.fit.synth_recipe_file);
    const auto seed = data.metadata.find("seed");
    if (seed == data.metadata.end() || seed->second != std::to_string(recipe->seed)) recipe.reset();
  }
  return fit::fit_consolidation(data, options, recipe ? &*recipe : nullptr);
}

}  // namespace washboard::app
