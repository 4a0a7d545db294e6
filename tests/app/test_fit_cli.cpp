// washboard synth and washboard fit as a user runs them: exit codes, messages, files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;

namespace {

const std::string kSample = WASHBOARD_SOURCE_DIR "/samples/consolidation_synthetic.csv";

}  // namespace

TEST_CASE("synth cli: the shipped recipe regenerates the shipped data byte for byte",
          "[fit][cli]") {
  const fs::path dir = fresh_dir("synth-cli");
  const auto with_recipe =
      run_washboard("synth --config " WASHBOARD_SOURCE_DIR "/samples/synthetic.toml --out " +
                    (dir / "a.csv").string());
  const auto builtin = run_washboard("synth --out " + (dir / "b.csv").string());
  REQUIRE(with_recipe.status == 0);
  REQUIRE(builtin.status == 0);
  CHECK(slurp(dir / "a.csv") == slurp(kSample));
  CHECK(slurp(dir / "b.csv") == slurp(kSample));
  // Another seed, other bytes: the seed is the recipe's.
  std::ofstream(dir / "seed.toml") << "[synth]\nseed = 7\n";
  REQUIRE(run_washboard("synth --config " + (dir / "seed.toml").string() + " --out " +
                        (dir / "c.csv").string())
              .status == 0);
  CHECK(slurp(dir / "c.csv") != slurp(kSample));
  CHECK(slurp(dir / "c.csv").find("# seed: 7\n") != std::string::npos);
  // A bad recipe key is refused like any configuration key.
  std::ofstream(dir / "bad.toml") << "[synth]\nnoise_sigma = 0.1\n";
  const auto bad = run_washboard("synth --config " + (dir / "bad.toml").string() + " --out " +
                                 (dir / "d.csv").string());
  CHECK(bad.status == 2);
  CHECK(bad.err.find(
            "bad.toml:2: unknown key 'synth.noise_sigma' (did you mean 'synth.noise_sigma_mm'?)") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "d.csv"));
}

TEST_CASE("fit cli: synth then fit writes a whole fit.json", "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-cli");
  REQUIRE(run_washboard("synth --out " + (dir / "data.csv").string()).status == 0);
  const auto r = run_washboard("fit --data " + (dir / "data.csv").string() + " --out " +
                               (dir / "out").string() + " --set fit.monte_carlo_realisations=10");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto fit = nlohmann::json::parse(slurp(dir / "out" / "fit.json"));
  CHECK(fit["methods"].contains("paper"));
  CHECK(fit["methods"].contains("global-ode"));
  CHECK(fit["methods"]["paper"]["loads"].size() == 5);
  CHECK(fit["methods"]["paper"]["vehicle"]["pressure_Pa"].get<double>() ==
        Approx(61291.6).epsilon(1e-6));
  // The fitted vehicle law then drives the road model.
  const auto sim =
      run_washboard("sim --case fig9 --out " + (dir / "sim").string() +
                    " --set solver.method='\"quasi-static\"' --set softness.source='\"fit\"'"
                    " --set softness.fit_file='\"" +
                    (dir / "out" / "fit.json").string() +
                    "\"'"
                    " --set softness.fit_method=global-ode");
  INFO(sim.err);
  REQUIRE(sim.status == 0);
  const auto run = nlohmann::json::parse(slurp(dir / "sim" / "fig9.json"));
  CHECK(run["parameters"]["beta_per_mm"].get<double>() ==
        fit["methods"]["global-ode"]["vehicle"]["beta"]["value"].get<double>());
}

TEST_CASE("fit cli: every kind of bad data is refused with its line, and nothing is written",
          "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-bad");
  const std::string header = "mass_kg,time_s,settlement_mm\n";
  struct Bad {
    std::string name, text, fragment;
  };
  const std::vector<Bad> cases = {
      {"empty", "", ""},
      {"column", "mass_kg,time,settlement_mm\n0.4,6,-0.1\n", ":1:"},
      {"missing", "mass_kg,time_s\n0.4,6\n", ":1:"},
      {"number", header + "0.4,6,-0.1\n0.4,nine,-0.2\n", ":3:"},
      {"nan", header + "0.4,6,-0.1\n0.4,9,nan\n", ":3:"},
      {"inf", header + "0.4,6,-0.1\n0.4,9,inf\n", ":3:"},
      {"order", header + "0.4,9,-0.1\n0.4,6,-0.2\n", ":3:"},
      {"duplicate", header + "0.4,6,-0.1\n0.4,6,-0.1\n", ":3:"},
      {"cells", header + "0.4,6,-0.1,7\n", ":2:"},
      {"positive", header + "0.4,6,0.5\n", ":2:"},
      {"metadata", "# specimen_diameter_m: -1\n" + header + "0.4,6,-0.1\n", ":1:"},
  };
  for (const Bad& b : cases) {
    const fs::path file = dir / (b.name + ".csv");
    std::ofstream(file) << b.text;
    const fs::path out = dir / ("out-" + b.name);
    const auto r = run_washboard("fit --data " + file.string() + " --out " + out.string());
    INFO(b.name << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.rfind("washboard: error: " + file.string() + (b.fragment.empty() ? "" : b.fragment),
                      0) == 0);
    CHECK_FALSE(fs::exists(out / "fit.json"));
  }
  // Too few loads for the quadratic P-laws once the lightest are excluded.
  const auto few = run_washboard("fit --data " + kSample + " --out " + (dir / "out-few").string() +
                                 " --set 'fit.exclude_masses_kg=[0.4, 0.8, 1.6]'");
  CHECK(few.status == 2);
  CHECK(few.err.find("load") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out-few" / "fit.json"));
}
