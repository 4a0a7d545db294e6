#include "pipeline/fit.h"

#include <filesystem>
#include <optional>

#include "app/softness.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/owned_files.h"
#include "core/input_file.h"

namespace washboard::app {
namespace fs = std::filesystem;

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

std::string run_fit_command(const Config& config, const std::string& data_file,
                            const std::string& out_dir) {
  const std::string path = (fs::path(out_dir) / "fit.json").string();
  core::check_outputs({path}, core::OutputKind::kChosenName);
  const fit::FitReport report = compute_fit(config, data_file);
  fit::require_success(report);  // a method that did not converge: exit 1, no fit.json
  core::throw_if_interrupted();
  const std::string text = fit::to_json_text(report);
  const core::NewDirectoryGuard new_directory(out_dir);
  core::write_outputs({{path, text}}, core::OutputKind::kChosenName);
  return path;
}

}  // namespace washboard::app
