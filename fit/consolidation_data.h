#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/physical_constants.h"

namespace washboard::fit {

struct Reading {
  double time_s;
  double settlement_mm;  // <= 0, downward
  int line;              // 1-based line in the source, 0 for generated data
};

struct Load {
  double mass_kg;
  double pressure_Pa;
  std::vector<Reading> readings;  // time strictly increasing; t = 0, dH = 0 is implied
  int first_line = 0;
};

struct Dataset {
  std::string source;                           // file name, for messages
  std::map<std::string, std::string> metadata;  // every "# key: value" line, verbatim
  double specimen_diameter_m = 0.06, specimen_height_m = 0.02;
  bool synthetic = false;
  std::vector<Load> loads;  // in file order
};

// P = m g / (pi (d/2)^2)
double pressure_Pa(double mass_kg, double specimen_diameter_m,
                   double gravity_m_s2 = core::kStandardGravity_m_s2);

// Strict reader of the consolidation CSV (docs/architecture.md §6.1). Every defect throws
// InputError naming the file and line.
Dataset read_consolidation_csv(const std::string& path);
Dataset parse_consolidation_csv(std::string_view text, const std::string& name);

}  // namespace washboard::fit
