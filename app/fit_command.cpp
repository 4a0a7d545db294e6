#include "app/fit_command.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/owned_files.h"
#include "fit/fit.h"
#include "pipeline/fit.h"

namespace washboard::app {
namespace fs = std::filesystem;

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
