#include "app/synth_command.h"

#include <filesystem>
#include <system_error>

#include "app/config.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "fit/synthetic.h"

namespace washboard::app {
namespace fs = std::filesystem;

void run_synth_command(const std::string& recipe_file, const std::string& out_csv) {
  const std::string text = fit::synthesize_csv(load_synth_recipe(recipe_file));
  core::throw_if_interrupted();
  if (out_csv == "-") return core::write_standard_output(text);
  std::error_code ec;
  if (!recipe_file.empty() && fs::equivalent(recipe_file, out_csv, ec)) {
    throw ConfigError(out_csv + ": is the recipe file (--config); choose another --out");
  }
  const fs::path out(out_csv);
  const core::NewDirectoryGuard new_directory(out.parent_path().string());
  if (out.has_parent_path()) core::ensure_directory(out.parent_path().string());
  core::write_file_atomic(out_csv, text);
}

}  // namespace washboard::app
