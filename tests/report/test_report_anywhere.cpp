// The default job needs no file: started from any directory without --config, the report
// fits the built-in synthetic data (the bytes of samples/consolidation_synthetic.csv).
#include "catch.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/sha256.h"
#include "fit/synthetic.h"
#include "run_washboard.h"

using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;

TEST_CASE("report anywhere: the default job runs from a directory without samples/", "[report]") {
  const fs::path cwd = fresh_dir("report-anywhere");
  // Small: the built-in configuration with a short run and a 2 x 2 sweep, every path relative;
  // the stages that read no file (stripes, sensitivity, onset, contact) off, the rough road short.
  const auto r = run_washboard(
      "report --quiet --out report --cache-dir cache --set solver.duration_s=300 "
      "--set 'case.fig9.snapshots_s=[0, 300]' --set 'case.fig10.snapshots_s=[0, 300]' "
      "--set fit.monte_carlo_realisations=4 --set 'fit.methods=[\"paper\"]' "
      "--set road.softness_argument=settlement "
      "--set 'sweep={wavelength_m={from=0.8, to=1.2, count=2}, damping_kg_s={values=[2e4, 1e5]}}' "
      "--set 'wavelength_selection={length_m=5.0, n_min_cycles_per_m=0.4, "
      "n_max_cycles_per_m=3.0, speeds_m_s=[8.0, 12.0], snapshots=6}' "
      "--set stripes.enabled=false --set sensitivity.enabled=false --set onset.enabled=false "
      "--set contact.enabled=false",
      "cd " + cwd.string() + " &&");
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(cwd / "report" / "index.html"));
  const auto fit = nlohmann::json::parse(slurp(cwd / "report" / "data" / "fit.json"));
  CHECK(fit["source"] == "built-in synthetic data");
  // fit.methods chose the methods; the page copes with the paper method alone.
  CHECK(fit["methods"].size() == 1);
  CHECK(fit["methods"].contains("paper"));
  // data/phase.json holds the height reading's map, and says so whatever the configuration.
  const auto phase = nlohmann::json::parse(slurp(cwd / "report" / "data" / "phase.json"));
  CHECK(phase["softness_argument"] == "height");
  const std::string sample =
      slurp(fs::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv");
  REQUIRE(washboard::fit::synthesize_csv(washboard::fit::SynthRecipe{}) == sample);
  // The page names the data and the hash of exactly those bytes.
  const std::string html = slurp(cwd / "report" / "index.html");
  CHECK(html.find("built-in synthetic data (SHA-256 " + washboard::core::sha256_hex(sample)) !=
        std::string::npos);
}

TEST_CASE("report anywhere: a missing data file gives the system's reason", "[report]") {
  const fs::path cwd = fresh_dir("report-missing-data");
  const auto r = run_washboard("report --quiet --out report --set fit.data=absent.csv",
                               "cd " + cwd.string() + " &&");
  CHECK(r.status == 2);
  CHECK(r.err.find("absent.csv") != std::string::npos);
  CHECK(r.err.find("No such file or directory") != std::string::npos);
  CHECK_FALSE(fs::exists(cwd / "report"));
}
