// The reduced configuration every report test builds with: small enough for CI (a 4 x 3
// sweep, 10 minutes of road time, 20 Monte-Carlo re-fits, a 5 m rough road at 3 speeds, 6
// sampled vehicle laws per fit method over a 3 x 3 map, a van at 0 and 50 % of the traffic, one
// stripes' map of 16 wavelengths at one damping, the sensitivity runs at 5 and 10 minutes, a
// 3 x 6 onset map per reading, the contact comparison's 10 characteristics runs of 60 s on 32
// cells per wavelength, the paper's grid of 64 cells per wavelength: MacCormack's cost grows as
// the square of the cells, and these tests are of the report, not of the grid;
// test_map_checks.cpp runs the grid rule), the paper's cases otherwise. The report's golden
// checksums are of the figures this configuration draws.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace washboard::testing {

// Arguments after `washboard report --out DIR`, with the stage cache in `cache`.
inline std::string reduced_report_args(const std::filesystem::path& cache) {
  return " --config " WASHBOARD_SOURCE_DIR "/samples/paper.toml --quiet --cache-dir " +
         cache.string() +
         " --set solver.duration_s=600 --set 'solver.grid=\"per-wavelength\"'"
         " --set 'case.fig9.snapshots_s=[0, 300, 600]'"
         " --set 'case.fig10.snapshots_s=[0, 600]' --set fit.monte_carlo_realisations=20"
         " --set 'sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=2.0, count=4}, "
         "damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}'"
         " --set 'wavelength_selection={length_m=5.0, n_min_cycles_per_m=0.4, "
         "n_max_cycles_per_m=3.0, speeds_m_s=[8.0, 12.0], snapshots=6}'"
         " --set 'uncertainty={samples=6, points=3}' --set 'mixed_traffic={shares=[0.0, 0.5]}'"
         " --set 'stripes={speeds_m_s=[10.0], omega0s_rad_s=[100.0], dampings_kg_s=[5e3], "
         "step=0.1}' --set 'sensitivity={durations_s=[300.0, 600.0]}'"
         " --set 'onset={speeds=6, dampings=3, refined_rows=2}'"
         " --set 'contact={duration_s=60.0, cells=32, dampings=3, outputs=12}'";
}

// Smaller still, for tests that run the report many times (kills, refusals): a 3 x 3
// sweep, 5 minutes of road time, 5 Monte-Carlo re-fits, no stripes' maps, sensitivity runs,
// onset maps or contact comparison;
// as argv words, with `config`.
inline std::vector<std::string> small_report_argv(const std::string& config) {
  return {"report",
          "--quiet",
          "--config",
          config,
          "--set",
          "solver.duration_s=300",
          "--set",
          "solver.grid=\"per-wavelength\"",
          "--set",
          "case.fig9.snapshots_s=[0, 300]",
          "--set",
          "case.fig10.snapshots_s=[0, 300]",
          "--set",
          "fit.monte_carlo_realisations=5",
          "--set",
          "sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=1.5, count=3}, "
          "damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}",
          "--set",
          "wavelength_selection={length_m=5.0, n_min_cycles_per_m=0.4, n_max_cycles_per_m=3.0, "
          "speeds_m_s=[8.0, 12.0], snapshots=6}",
          "--set",
          "stripes.enabled=false",
          "--set",
          "sensitivity.enabled=false",
          "--set",
          "onset.enabled=false",
          "--set",
          "contact.enabled=false"};
}

}  // namespace washboard::testing
