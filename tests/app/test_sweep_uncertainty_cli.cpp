// `washboard sweep` with [uncertainty] (pipeline/uncertainty.h sweep_uncertainty): the fit's
// sampled vehicle laws over every cell of the sweep, phase_uncertainty.csv/.json beside
// phase.csv; refusals one line, exit 2, nothing written.
#include "catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::sample_fit_json;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A 3 x 3 sweep of the fitted paper law, 10 min, 6 samples.
const std::string kSweep =
    " --set 'softness={source=\"fit\", fit_file=\"FIT\", fit_method=\"paper\"}'"
    " --set 'sweep={method=\"quasi-static\", wavelength_m={from=0.6, to=1.4, count=3},"
    " damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}'"
    " --set solver.duration_s=600 --set 'uncertainty={samples=6}'";

std::string sweep_args(const fs::path& fit) {
  std::string s = kSweep;
  s.replace(s.find("FIT"), 3, fit.string());
  return s;
}

}  // namespace

TEST_CASE("sweep uncertainty: every cell's counts add up and carry the binomial error",
          "[cli][uncertainty]") {
  const fs::path dir = fresh_dir("sweep-uncertainty");
  const fs::path fit = sample_fit_json(dir);
  const auto r =
      run_washboard("sweep --no-cache --out " + (dir / "out").string() + sweep_args(fit));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(count_lines(r.out) == 4);  // phase and phase_uncertainty, csv and json
  const json u = json::parse(slurp(dir / "out" / "phase_uncertainty.json"));
  const json p = json::parse(slurp(dir / "out" / "phase.json"));
  REQUIRE(u["methods"].size() == 1);
  const json& m = u["methods"][0];
  CHECK(m["method"] == "paper");
  REQUIRE(m["cells"].size() == 9);
  int mixed = 0;
  for (std::size_t k = 0; k < 9; ++k) {
    const json& c = m["cells"][k];
    CHECK(c["point_phase"] == p["cells"][k]["phase"]);  // the estimate is the sweep itself
    const int ran = 6 - c["failed"].get<int>();
    int total = 0;
    for (const char* phase : {"corrugated", "flattened", "marginal"}) {
      const int n = c["phases"][phase]["count"].get<int>();
      total += n;
      if (ran == 0) continue;
      const double q = static_cast<double>(n) / ran;
      CHECK(c["phases"][phase]["p"].get<double>() == Approx(q));
      CHECK(c["phases"][phase]["se"].get<double>() == Approx(std::sqrt(q * (1 - q) / ran)));
      mixed += n > 0 && n < ran;
    }
    CHECK(total == ran);
  }
  INFO("cells where the samples disagree: " << mixed);
  CHECK(count_lines(slurp(dir / "out" / "phase_uncertainty.csv")) == 10);
}

TEST_CASE("sweep uncertainty: a law without doubt gives the estimate's phase with P = 1",
          "[cli][uncertainty]") {
  const fs::path dir = fresh_dir("sweep-uncertainty-exact");
  json fj = json::parse(slurp(sample_fit_json(dir)));
  for (auto& row : fj["methods"]["paper"]["vehicle"]["covariance"]) {
    for (auto& v : row) v = 0.0;
  }
  std::ofstream(dir / "exact.json") << fj.dump();
  const auto r = run_washboard("sweep --no-cache --out " + (dir / "out").string() +
                               sweep_args(dir / "exact.json"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json u = json::parse(slurp(dir / "out" / "phase_uncertainty.json"));
  for (const json& c : u["methods"][0]["cells"]) {
    const std::string point = c["point_phase"];
    for (const char* phase : {"corrugated", "flattened", "marginal"}) {
      CHECK(c["phases"][phase]["p"].get<double>() == (point == phase ? 1.0 : 0.0));
    }
  }
}

TEST_CASE("sweep uncertainty: what it cannot sample is refused before any run",
          "[cli][uncertainty]") {
  const fs::path dir = fresh_dir("sweep-uncertainty-refused");
  const fs::path fit = sample_fit_json(dir);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {" --set 'softness={source=\"custom\"}'", "needs softness.source = \"fit\""},
      {" --set uncertainty.source=\"monte-carlo\"", "fit.json keeps the refits' spread"},
      {" --set 'sweep.speed_m_s={values=[8.0,10.0]}'", "exactly those two axes"},
      {" --set uncertainty.samples=100000 --set 'sweep.wavelength_m={from=0.4,to=2.0,count=100}'",
       "beyond the sweep budget"},
      // The report's coarse map: a sweep has its own axes, and would ignore it.
      {" --set uncertainty.points=4", "uncertainty.points sets the report's coarse map"},
  };
  for (const auto& [extra, says] : bad) {
    INFO(extra);
    const auto r =
        run_washboard("sweep --no-cache --out " + (dir / "out").string() + sweep_args(fit) + extra);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  // A fit.json without the covariance: refused before the sweep's cells run.
  json fj = json::parse(slurp(fit));
  fj["methods"]["paper"]["vehicle"]["covariance"] = nullptr;
  std::ofstream(dir / "nocov.json") << fj.dump();
  const auto r = run_washboard("sweep --no-cache --progress --out " + (dir / "out").string() +
                               sweep_args(dir / "nocov.json"));
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("has no covariance of its vehicle law") != std::string::npos);
  CHECK(r.err.find("sweep:") == std::string::npos);  // no progress line: no cell ran
  CHECK_FALSE(fs::exists(dir / "out"));
}
