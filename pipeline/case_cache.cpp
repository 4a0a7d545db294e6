#include "pipeline/case_cache.h"

#include <cstdint>
#include <exception>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "core/interrupt.h"
#include "pipeline/code_identity.h"
#include "sim/case_json.h"
#include "sim/sweep.h"

namespace washboard::app {

void run_cached(report::CaseRun& run, const Config& config, const core::FileCache& cache) {
  run_cached(run, config, cache, sim_code_identity());
}

void run_cached(report::CaseRun& run, const Config& config, const core::FileCache& cache,
                const std::string& code_identity) {
  std::ostringstream key;
  key << "case 4|"
      << sim::cell_key(config.vehicle, config.road, run.softness, run.solver, run.c, code_identity)
      << "|name=" << run.c.name << "|snapshots=";
  for (double s : run.c.snapshots_s) key << s << ',';
  if (auto hit = cache.get(key.str())) {
    try {
      const nlohmann::json json = nlohmann::json::from_msgpack(*hit);
      run.result = sim::case_from_json(json);
      if (json.contains("tensile_fraction"))
        run.result.lifted_fraction = json.at("tensile_fraction").get<std::vector<double>>();
      run.from_cache = true;
      return;
    } catch (const std::exception&) {
      // A damaged entry: compute again.
    }
  }
  run.result = sim::run_case(config.vehicle, config.road, run.softness, run.solver, run.c,
                             run_control(&core::interrupt_flag()));
  nlohmann::json json =
      sim::case_to_json(config.vehicle, config.road, run.softness, run.solver, run.c, run.result);
  // The fraction of cells where 1 + H - Z <= 0 at each output, which a bilateral case file
  // leaves out (sim/case_json.h): a run from the cache says what a fresh one says.
  if (!json.contains("airborne_fraction") && !run.result.lifted_fraction.empty())
    json["tensile_fraction"] = run.result.lifted_fraction;
  // MessagePack, not text: the same numbers bit for bit (binary doubles), in half the bytes,
  // read about six times faster (a warm report reads some 40 MB of these).
  const std::vector<std::uint8_t> packed = nlohmann::json::to_msgpack(json);
  cache.put(key.str(), std::string(packed.begin(), packed.end()));
}

void run_recorded(report::CaseRun& run, const Config& config, const core::FileCache& cache) {
  try {
    run_cached(run, config, cache);
  } catch (const sim::SolverError& e) {
    run.outcome = {true, e.what()};
    run.result = {};
  }
}

}  // namespace washboard::app
