// Consolidation data made for tests of the fit's failure paths.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace washboard::testing {

// Settlement that accelerates towards a blow-up just after the last reading, at a different
// rate per load: no quadratic P-law fits it, and global-ode runs out of iterations on it
// (the paper method does not).
inline std::string runaway_csv() {
  const double times[] = {6,   9,    15,   30,   60,   90,   120,  180,   300,  420,
                          600, 1200, 1800, 2400, 3600, 5400, 7200, 10800, 21600};
  const struct {
    double mass_kg, blowup_s, k;
  } loads[] = {{0.4, 21700, 1}, {0.8, 60000, 3}, {1.6, 21650, 0.5}, {3.2, 1e5, 2}, {6.4, 21610, 1}};
  std::string csv = "mass_kg,time_s,settlement_mm\n";
  char line[96];
  for (const auto& l : loads) {
    for (double t : times) {
      std::snprintf(line, sizeof line, "%g,%g,%.6f\n", l.mass_kg, t,
                    std::log10(1 - t / l.blowup_s) / l.k);
      csv += line;
    }
  }
  return csv;
}

}  // namespace washboard::testing
