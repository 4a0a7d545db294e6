// [traffic] through the binary: every case JSON's calendar, sim's summary line, and the
// table's refusals (one line, exit 2, nothing written).
#include "catch.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_washboard.h"

using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kShortRun =
    "sim --case fig9 --set 'solver.method=\"quasi-static\"' --set solver.duration_s=600"
    " --set solver.outputs=6 --set 'case.fig9.snapshots_s=[]'";

// Each `--set` refused: exit 2, one line saying `says`, nothing written.
void check_refused(const fs::path& dir,
                   const std::vector<std::pair<std::string, std::string>>& bad) {
  for (const auto& [set, says] : bad) {
    const auto r = run_washboard(kShortRun + " --set " + set + " --out " + (dir / "x").string());
    INFO(set << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("washboard: error: ", 0) == 0);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(dir / "x"));
  }
}

}  // namespace

TEST_CASE("traffic clock cli: the case JSON and the summary line", "[app]") {
  const fs::path dir = fresh_dir("traffic-clock");
  const auto r = run_washboard(kShortRun + " --out " + (dir / "a").string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json calendar = json::parse(slurp(dir / "a" / "fig9.json"))["calendar"];
  const json result = json::parse(slurp(dir / "a" / "fig9.json"));
  // 240 vehicles a day, 2 axles, 20 cm at 10 m/s: 9.6 s of loading a day.
  CHECK(calendar["loading_s_per_day"].get<double>() == Approx(9.6).epsilon(1e-12));
  REQUIRE(calendar["days"].size() == result["t_s"].size());
  CHECK(calendar["days"].back().get<double>() == Approx(600 / 9.6).epsilon(1e-12));
  CHECK(calendar["passes"].back().get<double>() == Approx(600 * 10 / 0.2).epsilon(1e-12));
  REQUIRE(calendar["triggers"].size() == 2);
  const json& depth = calendar["triggers"][0];
  CHECK(depth["name"] == "depth");
  CHECK(depth["amplitude_m"].get<double>() == 0.025);
  // 600 s of loading do not take a 2 cm sine to 25 mm: said, with G(T).
  CHECK_FALSE(depth["reached"].get<bool>());
  CHECK(depth["days"].get<double>() == -1);
  CHECK(depth["final_amplitude_m"].get<double>() == result["amplitude_m"].back().get<double>());
  CHECK(r.out.find("fig9: ") != std::string::npos);
  CHECK(r.out.find(" s of loading = 3e+04 tyre passes = 62.5 days at 240 vehicles a day") !=
        std::string::npos);
  CHECK(r.out.find("25 mm depth not within the run (G(T) = ") != std::string::npos);

  // Twice the traffic: the same road in half the days; a trigger below G(0) at once.
  const auto busy = run_washboard(kShortRun +
                                  " --set traffic.vehicles_per_day=480"
                                  " --set traffic.trigger_depth_m=0.0199 --out " +
                                  (dir / "b").string());
  INFO(busy.err);
  REQUIRE(busy.status == 0);
  const json twice = json::parse(slurp(dir / "b" / "fig9.json"))["calendar"];
  CHECK(twice["days"].back().get<double>() == Approx(600 / 19.2).epsilon(1e-12));
  CHECK(twice["triggers"][0]["reached"].get<bool>());
  CHECK(twice["triggers"][0]["days"].get<double>() == 0);
  CHECK(busy.out.find("19.9 mm depth after 0 days") != std::string::npos);
}

TEST_CASE("traffic clock cli: refusals", "[app]") {
  const fs::path dir = fresh_dir("traffic-clock-bad");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"traffic.vehicles_per_day=0", "traffic.vehicles_per_day"},
      {"traffic.vehicles_per_day=2e6",
       "traffic.vehicles_per_day must be at most 1000000 (got 2000000)"},
      {"traffic.axles_per_vehicle=0", "traffic.axles_per_vehicle"},
      {"traffic.axles_per_vehicle=2.5", "traffic.axles_per_vehicle"},
      {"traffic.patch_length_m=-0.2", "traffic.patch_length_m"},
      {"traffic.trigger_depth_m=2", "traffic.trigger_depth_m must be at most 1"},
      {"traffic.vehicles_a_day=10", "did you mean 'traffic.vehicles_per_day'"},
  };
  check_refused(dir, bad);
}

TEST_CASE("traffic clock cli: [[vehicle]] classes with their own volumes", "[app]") {
  const fs::path dir = fresh_dir("traffic-clock-volumes");
  // 150 cars at 10 m/s and 50 at 5 m/s, 20 cm patches: 6 s and 4 s of loading a day.
  const std::string classes =
      " --set 'vehicle=[{name = \"fast\", vehicles_per_day = 150.0}, {name = \"slow\", "
      "speed_m_s = 5.0, vehicles_per_day = 50.0}]'";
  const auto r = run_washboard(kShortRun + classes + " --out " + (dir / "a").string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json file = json::parse(slurp(dir / "a" / "fig9.json"));
  const json& calendar = file["calendar"];
  CHECK(calendar["vehicles_per_day"].get<double>() == 200);
  CHECK(calendar["loading_s_per_day"].get<double>() == Approx(10).epsilon(1e-12));
  REQUIRE(calendar["class_vehicles_per_day"].size() == 2);
  CHECK(calendar["class_vehicles_per_day"][0].get<double>() == Approx(150).epsilon(1e-12));
  CHECK(calendar["class_vehicles_per_day"][1].get<double>() == Approx(50).epsilon(1e-12));
  CHECK(calendar["days"].back().get<double>() == Approx(600 / 10.0).epsilon(1e-12));
  // The run's shares are the volumes' loading: 0.6 and 0.4.
  const json& traffic = file["parameters"]["traffic"];
  REQUIRE(traffic.size() == 2);
  CHECK(traffic[0]["share"].get<double>() == Approx(0.6).epsilon(1e-12));
  CHECK(traffic[1]["share"].get<double>() == Approx(0.4).epsilon(1e-12));
  CHECK(r.out.find("62.5 days") == std::string::npos);
  CHECK(r.out.find(" = 60 days at 200 vehicles a day") != std::string::npos);

  // The same traffic by shares and a total: the same run and the same clock.
  const auto s = run_washboard(kShortRun +
                               " --set 'vehicle=[{name = \"fast\", share = 0.6}, {name = \"slow\", "
                               "speed_m_s = 5.0, share = 0.4}]' --set traffic.vehicles_per_day=200"
                               " --out " +
                               (dir / "b").string());
  INFO(s.err);
  REQUIRE(s.status == 0);
  const json by_share = json::parse(slurp(dir / "b" / "fig9.json"));
  CHECK(by_share["calendar"]["loading_s_per_day"].get<double>() == Approx(10).epsilon(1e-12));
  CHECK(by_share["amplitude_m"].back().get<double>() ==
        Approx(file["amplitude_m"].back().get<double>()).epsilon(1e-9));

  // A [traffic] total that agrees is taken; one that contradicts is refused (below).
  const auto same = run_washboard(kShortRun + classes + " --set traffic.vehicles_per_day=200" +
                                  " --out " + (dir / "c").string());
  INFO(same.err);
  CHECK(same.status == 0);
}

TEST_CASE("traffic clock cli: contradictory volumes and shares are refused", "[app]") {
  const fs::path dir = fresh_dir("traffic-clock-volumes-bad");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"'vehicle=[{name = \"a\", vehicles_per_day = 100.0}, {name = \"b\", share = 0.5}]'",
       "vehicle \"b\" needs vehicles_per_day: every [[vehicle]] gives its own volume, or none"},
      {"'vehicle=[{name = \"a\", share = 0.5}, {name = \"b\", vehicles_per_day = 100.0}]'",
       "vehicle \"b\" has vehicles_per_day"},
      {"'vehicle=[{name = \"a\", vehicles_per_day = 100.0, share = 0.5}]'",
       "vehicle \"a\" gives share and vehicles_per_day: give one"},
      {"'vehicle=[{name = \"a\", vehicles_per_day = 100.0}]' --set traffic.vehicles_per_day=300",
       "traffic.vehicles_per_day = 300 contradicts the [[vehicle]] classes' own vehicles_per_day, "
       "which sum to 100"},
      {"'vehicle=[{name = \"a\", vehicles_per_day = 0.0}]'",
       "vehicle.vehicles_per_day must be > 0"},
      {"'vehicle=[{name = \"a\", vehicles_per_day = 2e6}]'",
       "vehicle.vehicles_per_day must be at most 1000000"},
      {"'vehicle=[{name = \"a\", vehicles_per_day = 6e5}, {name = \"b\", vehicles_per_day = 6e5}]'",
       "sum to 1200000, above the 1000000 a day [traffic] allows"},
      {"'vehicle.vehicles_per_day=100.0'",
       "vehicle.vehicles_per_day is a [[vehicle]] class's volume: the one [vehicle]'s is "
       "traffic.vehicles_per_day"},
  };
  check_refused(dir, bad);
}
