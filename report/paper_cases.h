// The paper's two cases and the phase it states for each: what the report runs in both
// readings of c's argument (pipeline/report.cpp) and what its findings hold the runs against.
#pragma once

#include <string>
#include <vector>

#include "sim/phase.h"

namespace washboard::report {

// What the paper states for its two cases (section III.D; docs/model.md §2.7): at
// λ = 1.0 m, b = 2.0·10⁴ kg/s is corrugated and b = 1.0·10⁵ kg/s flattened. The report runs
// these in both readings of c's argument (Facts::readings).
struct PaperCase {
  std::string name;
  double wavelength_m, damping_kg_s;
  sim::Phase stated;
};
const std::vector<PaperCase>& paper_cases();

}  // namespace washboard::report
