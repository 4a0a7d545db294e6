#include "app/synth_command.h"

#include <filesystem>
#include <system_error>

#include "config/config.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/owned_files.h"
#include "fit/synthetic.h"

namespace washboard::app {
namespace fs = std::filesystem;

void run_synth_command(const std::string& recipe_file, const std::string& out_csv) {
  std::error_code ec;
  if (!recipe_file.empty() && out_csv != "-" && fs::equivalent(recipe_file, out_csv, ec)) {
    throw ConfigError(out_csv + ": is the recipe file (--config); choose another --out");
  }
  if (out_csv != "-") core::check_outputs({out_csv}, core::OutputKind::kNamedByUser);
  const std::string text = fit::synthesize_csv(load_synth_recipe(recipe_file));
  core::throw_if_interrupted();
  if (out_csv == "-") return core::write_standard_output(text);
  const fs::path out(out_csv);
  const core::NewDirectoryGuard new_directory(out.parent_path().string());
  core::write_outputs({{out_csv, text}}, core::OutputKind::kNamedByUser);
}

}  // namespace washboard::app
