// road.length_m through the binary: a loop of whole wavelengths for `sim` and `report`.
#include "catch.h"

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "reduced_report.h"
#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

TEST_CASE("long road cli: sim runs a loop of whole wavelengths and says so in the case JSON",
          "[cli][long_road]") {
  const fs::path dir = fresh_dir("long-road-sim");
  const std::string common =
      " --case fig9 --set solver.method='\"quasi-static\"' --set solver.duration_s=600"
      " --set 'case.fig9.snapshots_s=[600.0]'";
  const auto one = run_washboard("sim --out " + (dir / "one").string() + common);
  const auto three =
      run_washboard("sim --out " + (dir / "three").string() + common + " --set road.length_m=3.0");
  INFO(one.err << three.err);
  REQUIRE(one.status == 0);
  REQUIRE(three.status == 0);
  const json a = json::parse(slurp(dir / "one" / "fig9.json"));
  const json b = json::parse(slurp(dir / "three" / "fig9.json"));
  CHECK(a["parameters"]["road_length_m"] == 1.0);
  CHECK(b["parameters"]["road_length_m"] == 3.0);
  CHECK(b["parameters"]["cells"] == 3 * a["parameters"]["cells"].get<int>());
  CHECK(b["snapshots"][0]["x_m"].size() == 3 * a["snapshots"][0]["x_m"].size());
  CHECK(b["growth_ratio"].get<double>() == Approx(a["growth_ratio"].get<double>()).epsilon(1e-9));
  CHECK(b["phase"] == a["phase"]);
}

TEST_CASE("long road cli: a road that is not whole wavelengths is refused, a report runs",
          "[cli][long_road][slow]") {
  const fs::path dir = fresh_dir("long-road-report");
  const auto refused = run_washboard("sim --out " + (dir / "sim").string() +
                                     " --set road.length_m=2.5 --set case.fig9.wavelength_m=2.0");
  CHECK(refused.status == 2);
  CHECK(count_lines(refused.err) == 1);
  CHECK(refused.err.find("road.length_m = 2.5 m is not a whole number") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "sim"));
  // A report on a 3 m loop: its cases (1 m) and its swept wavelengths (0.5, 1, 1.5 m) fit; its
  // own checks (the linear theory, the paper's two readings) keep their one-wavelength loop.
  std::string args;
  for (const std::string& word :
       washboard::testing::small_report_argv(WASHBOARD_SOURCE_DIR "/samples/paper.toml")) {
    args += " '" + word + "'";
  }
  const auto report =
      run_washboard(args.substr(1) + " --set road.length_m=3.0 --out " + (dir / "report").string() +
                    " --cache-dir " + (dir / "cache").string());
  INFO(report.err);
  REQUIRE(report.status == 0);
  const std::string page = slurp(dir / "report" / "index.html");
  CHECK(page.find("over the road of 3 wavelengths λ = 1 m") != std::string::npos);
}
