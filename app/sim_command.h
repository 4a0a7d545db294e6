// `washboard sim`: the configured cases, one JSON file each.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "sim/parameters.h"

namespace washboard::app {

// A case written by `washboard sim`: its file, and its summary line ("fig9: corrugated,
// G(T)/G(0) = 1.0094; 3600 s of loading = 1.8e+05 tyre passes = 37.5 days at 240 vehicles a
// day; 25 mm depth not within the run (G(T) = 20.2 mm, still growing)").
struct SimOutput {
  std::string path, summary;
};

// `washboard sim`: runs `case_names` (all cases when empty) on up to `jobs` threads (0: all
// cores) and writes DIR/<case>.json. Returns the files written. With `progress`, the road
// time each case has reached goes to stderr every few seconds (app/run_progress.h); without
// it, and with `notes`, a case estimated to take more than BudgetLimits::note_cpu_s says so
// in one line on stderr before it starts.
std::vector<SimOutput> run_sim(const Config& config, const std::vector<std::string>& case_names,
                               const std::string& out_dir, int jobs = 0, bool progress = false,
                               bool notes = true);

}  // namespace washboard::app
