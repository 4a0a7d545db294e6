#include "app/sweep_command.h"

#include <filesystem>
#include <optional>

#include "core/file_cache.h"
#include "core/owned_files.h"
#include "pipeline/uncertainty.h"
#include "report/uncertainty_data.h"

namespace washboard::app {
namespace fs = std::filesystem;

std::vector<std::string> run_sweep_command(const Config& config, const SweepRunOptions& options,
                                           const std::string& out_dir) {
  check_sweep_uncertainty(config);
  // Each CSV before its JSON, as printed.
  std::vector<std::string> paths;
  for (const char* stem : {"phase", "phase_uncertainty"}) {
    if (std::string(stem) == "phase_uncertainty" && !config.uncertainty.enabled) continue;
    paths.push_back((fs::path(out_dir) / (std::string(stem) + ".csv")).string());
    paths.push_back((fs::path(out_dir) / (std::string(stem) + ".json")).string());
  }
  core::check_outputs(paths, core::OutputKind::kChosenName);  // before any cell runs
  if (options.use_cache && options.rank == 0)
    core::trim_cache(core::cache_dir_for(options.cache_dir, out_dir), options.cache_limit_bytes);
  const std::vector<sim::SoftnessLaw> laws =
      config.uncertainty.enabled ? sweep_laws(config) : std::vector<sim::SoftnessLaw>{};
  const SweepOutcome sweep = compute_sweep(config, options, out_dir);
  // Every rank runs the sampled laws' sweeps too (collective calls); rank 0 counts them.
  std::optional<report::Uncertainty> doubt;
  if (config.uncertainty.enabled) {
    int sample = 0;
    doubt = sweep_uncertainty(
        config, sweep.inputs, laws, sweep.result, [&](const sim::SweepInputs& in) {
          return run_sweep_inputs(in, options, out_dir,
                                  "uncertainty, law " + std::to_string(++sample) + " of " +
                                      std::to_string(config.uncertainty.samples));
        });
  }
  if (options.rank != 0) return {};  // MPI: rank 0 has every cell and writes the files
  std::vector<std::pair<std::string, std::string>> files = {{paths[0], phase_csv(config, sweep)},
                                                            {paths[1], phase_json(config, sweep)}};
  if (doubt) {
    files.push_back({paths[2], report::uncertainty_csv(*doubt)});
    files.push_back({paths[3], report::uncertainty_json(*doubt)});
  }
  core::write_outputs(files, core::OutputKind::kChosenName);
  return paths;
}

}  // namespace washboard::app
