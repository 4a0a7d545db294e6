// The report's case runs, from its stage cache when every input is the same (docs/
// architecture.md §6.7): the cases, their checks and the wavelength selection share it.
#pragma once

#include <string>

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// Runs `run` on `config`'s vehicle and road (or takes it from `cache`) and keeps the result.
// Throws what sim::run_case throws.
void run_cached(report::CaseRun& run, const Config& config, const core::FileCache& cache);

// The same with the entries keyed by `code_identity` (run_cached's is sim_code_identity(),
// pipeline/code_identity.h): a run cached under one identity is never another's.
void run_cached(report::CaseRun& run, const Config& config, const core::FileCache& cache,
                const std::string& code_identity);

// The same for a side run, whose failure is a finding: a sim::SolverError is recorded in
// run.outcome instead of thrown.
void run_recorded(report::CaseRun& run, const Config& config, const core::FileCache& cache);

}  // namespace washboard::app
