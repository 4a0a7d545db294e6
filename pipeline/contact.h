// The report's tyres that leave the road (docs/model.md §2.12): the paper's two cases and a
// column of the phase map, each run with the paper's bilateral contact and with unilateral
// contact on the characteristics solver (the one solver that runs hopping vehicles, §2.11),
// short and coarse ([contact]: duration_s of road time on cells per wavelength).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

// The map's column: the index of the wavelength axis value nearest `wavelength_m`, the other
// axis ("damping_kg_s" or "speed_m_s") and the `count` of its cells run (evenly spread, the
// first and the last among them, each once), as grid indices of a two-axis map. Empty cells
// and `missing` set when the map has no such axes.
struct ContactColumn {
  double wavelength_m = 0;
  std::string axis;                // the other axis' parameter
  std::vector<std::size_t> cells;  // grid order, increasing along the other axis
  std::vector<double> values;      // the other axis' value of each
  std::string missing;             // why there is no column
};
ContactColumn contact_column(const std::vector<std::string>& parameters,
                             const std::vector<std::vector<double>>& axis_values,
                             double wavelength_m, std::size_t count);

// Throws ConfigError (bad input, before any work) when the stage's costliest run is over the
// budget (check_sim_budget).
void check_contact_budget(const Config& config);

// Fills data.contact from config.contact (nothing when it is not enabled), after the sweeps
// (it reads the configured reading's map). A run that fails is recorded in its CaseRun;
// core::Interrupted is thrown.
void stage_contact(report::Facts& data, const Config& config, const core::FileCache& cache,
                   int jobs);

}  // namespace washboard::app
