// The report's doubt (docs/model.md §3.2): vehicle laws drawn from each fit method's
// uncertainty ([uncertainty]), each run on the report's cases and on a coarse phase map.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/file_cache.h"
#include "pipeline/sweep.h"
#include "report/facts.h"

namespace washboard::app {

// The coarse map's axes: `points` values over the range of [sweep]'s wavelength_m and
// damping_kg_s axes with their spacing (linear or log), wavelength first. ConfigError when
// the sweep is not over those two.
std::vector<sim::SweepAxis> uncertainty_axes(const Config& config);

// Throws ConfigError when the runs [uncertainty] asks for (fit methods x samples x (cells of
// the coarse map + cases)) exceed the sweep budget (config/budget.h).
void check_uncertainty_budget(const Config& config);

// Counts, per case and per cell of `axes`, the phases `laws` give (each law one sample) and
// the phases of `point` (the estimate itself); the runs use the sweep's method and the
// configured reading and grid. A sample whose run fails is counted as failed (a whole
// map's sample fails together); core::Interrupted is thrown.
report::UncertaintyMethod count_phases(const Config& config, const std::string& method,
                                       const sim::SoftnessLaw& point,
                                       const std::vector<sim::SoftnessLaw>& laws,
                                       const std::vector<sim::SweepAxis>& axes,
                                       const core::FileCache& cache, const SweepRunOptions& sweep);

// The cells of `inputs` under each of `laws` (inputs.law replaced), their phases counted into
// m.cells; a law whose map fails (sim::SolverError) counts as failed in every cell. `run`
// runs one sweep (in this process, or over MPI ranks); core::Interrupted is thrown.
using SweepRunner = std::function<sim::SweepResult(const sim::SweepInputs&)>;
void count_map_phases(report::UncertaintyMethod& m, sim::SweepInputs inputs,
                      const std::vector<sim::SoftnessLaw>& laws, const SweepRunner& run);

// The seed of a fit method's draws: one per method (paper, global-ode), so that adding a
// method does not change another's samples, and `washboard sweep` draws the report's.
std::uint64_t law_seed(std::uint64_t seed, const std::string& method);

// `washboard sweep` with [uncertainty] (docs/architecture.md §5.12): the sampled laws of the
// fit's method (softness.fit_file, fit_method; source "covariance"), each over every cell of
// the sweep. check_sweep_uncertainty throws ConfigError when the configuration cannot: no
// fitted law, a sweep not over wavelength_m and damping_kg_s, monte-carlo (fit.json keeps
// no refits), mixed traffic, or beyond the sweep budget; sweep_laws when fit.json holds no
// usable covariance. Both before any run. sweep_uncertainty counts the phases, `point` the
// sweep's own cells (the estimate).
void check_sweep_uncertainty(const Config& config);
std::vector<sim::SoftnessLaw> sweep_laws(const Config& config);
report::Uncertainty sweep_uncertainty(const Config& config, const sim::SweepInputs& inputs,
                                      const std::vector<sim::SoftnessLaw>& laws,
                                      const sim::SweepResult& point, const SweepRunner& run);

// Fills data.uncertainty when [uncertainty] is enabled: for each fit method that gave an
// estimate, config.uncertainty.samples laws (fit/law_samples.h), counted by count_phases.
// A method that cannot be sampled (no covariance, too few refits) is recorded as failed.
void stage_uncertainty(report::Facts& data, const Config& config, const core::FileCache& cache,
                       const SweepRunOptions& sweep);

}  // namespace washboard::app
