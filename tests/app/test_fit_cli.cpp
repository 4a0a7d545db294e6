// washboard synth and washboard fit as a user runs them: exit codes, messages, files.
#include "catch.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "fit/synthetic.h"
#include "fit_fixtures.h"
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

namespace {

// The shipped recipe read by a logger once a second for 6 h: 21 600 readings a load.
std::string dense_csv() {
  washboard::fit::SynthRecipe recipe;
  recipe.times_s.clear();
  for (int t = 1; t <= 21600; ++t) recipe.times_s.push_back(t);
  return washboard::fit::synthesize_csv(recipe);
}

using washboard::testing::runaway_csv;

}  // namespace

TEST_CASE("fit cli: dense data (a 1 Hz logger) are fitted with every reading", "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-dense");
  std::ofstream(dir / "dense.csv") << dense_csv();
  const auto r = run_washboard("fit --data " + (dir / "dense.csv").string() + " --out " +
                               (dir / "out").string() + " --set fit.monte_carlo_realisations=0");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());  // no glog lines either
  const auto fit = nlohmann::json::parse(slurp(dir / "out" / "fit.json"));
  const auto& global = fit["methods"]["global-ode"];
  CHECK(global["status"] == "ok");
  CHECK(global["failure"].is_null());
  CHECK(global["statistics"]["points"] == 4 * 21600);  // the 0.4 kg load is excluded
  CHECK(global["statistics"]["chi2"].is_number());
  CHECK(global["statistics"]["chi2"].get<double>() > 0);
  CHECK(global["loads"][4]["reading_count"] == 21600);
  CHECK(global["loads"][4]["model_settlement_mm"].size() == 21600);
  // 86 400 readings pin the vehicle law down: beta within 4 sigma of the recipe's truth.
  const washboard::law::SoftnessLaw truth = washboard::fit::truth_at(
      washboard::fit::SynthRecipe{}, washboard::law::paper_vehicle_pressure_Pa());
  const double beta = global["vehicle"]["beta"]["value"].get<double>();
  const double sigma = global["vehicle"]["beta"]["sigma"].get<double>();
  CHECK(std::fabs(beta - truth.beta_per_mm) < 4 * sigma);
  // fit.json grows with the data no faster than the data file does.
  CHECK(fs::file_size(dir / "out" / "fit.json") < 3 * fs::file_size(dir / "dense.csv"));
}

TEST_CASE("fit cli: a method that does not converge is exit 1, says which and why", "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-not-converged");
  std::ofstream(dir / "runaway.csv") << runaway_csv();
  const auto r = run_washboard("fit --data " + (dir / "runaway.csv").string() + " --out " +
                               (dir / "out").string());
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.rfind("washboard: error: " + (dir / "runaway.csv").string() +
                        ": fit method global-ode: did not converge in 200 iterations (Ceres: "
                        "Maximum number of iterations reached",
                    0) == 0);
  CHECK_FALSE(fs::exists(dir / "out" / "fit.json"));

  // Settlement at a constant rate: every line fits exactly, no line has an uncertainty, so
  // the paper method has no P-laws and global-ode no starting point.
  std::string constant = "mass_kg,time_s,settlement_mm\n";
  for (const char* m : {"0.4", "0.8", "1.6", "3.2", "6.4"})
    for (int t = 1; t <= 19; ++t)
      constant +=
          std::string(m) + "," + std::to_string(t * 60) + ",-" + std::to_string(t) + ".000\n";
  std::ofstream(dir / "constant.csv") << constant;
  const auto c = run_washboard("fit --data " + (dir / "constant.csv").string() + " --out " +
                               (dir / "out").string());
  INFO(c.err);
  CHECK(c.status == 1);
  CHECK(count_lines(c.err) == 1);
  CHECK(c.err.find(": fit method paper: only 0 included loads have line fits with an "
                   "uncertainty") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "fit.json"));
}

TEST_CASE("fit cli: an interrupted fit is exit 130 and writes nothing", "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-interrupt");
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // 10^5 Monte-Carlo re-fits: minutes, so the interrupt lands in them.
    const std::string command =
        "exec " WASHBOARD_BINARY " fit --data " + kSample + " --out " + (dir / "out").string() +
        " --set fit.monte_carlo_realisations=100000 >/dev/null 2>" + (dir / "err").string();
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // 2 s after it catches the signal (a signal before its handlers ends it as any program).
  if (!washboard::testing::wait_until_catching_stop_signals(pid, 30)) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL("it ended or did not catch SIGINT and SIGTERM within 30 s");
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  const std::string err = slurp(dir / "err");
  INFO(err);
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 130);
  CHECK(err == "washboard: error: the fit was interrupted\n");
  CHECK_FALSE(fs::exists(dir / "out" / "fit.json"));
}

TEST_CASE("fit cli: counts in messages agree with their nouns", "[fit][cli]") {
  const fs::path dir = fresh_dir("fit-plural");
  std::ofstream(dir / "one.csv") << "mass_kg,time_s,settlement_mm\n3.2,6,-0.1\n3.2,9,-0.2\n";
  const auto one = run_washboard("fit --data " + (dir / "one.csv").string() + " --out " +
                                 (dir / "out").string());
  CHECK(one.status == 2);
  CHECK(one.err.find("the data have 1 load, 1 of them") != std::string::npos);
  std::string three = "mass_kg,time_s,settlement_mm\n";
  for (const char* m : {"0.8", "1.6", "3.2"})
    three += std::string(m) + ",6,-0.1\n" + m + ",9,-0.1\n";
  std::ofstream(dir / "three.csv") << three;
  const auto point = run_washboard("fit --data " + (dir / "three.csv").string() + " --out " +
                                   (dir / "out").string());
  CHECK(point.status == 2);
  CHECK(point.err.find(":2: load 0.8 kg gives 1 softness point (1 interval did not settle)") !=
        std::string::npos);
}
