// road.length_m through the binary: a loop of whole wavelengths for `sim` and `report`.
#include "catch.h"

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <signal.h>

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

namespace {

const std::string kLongRough =
    " --case fig9 --set 'road.initial=\"random\"' --set 'road.iso_class=\"B\"'"
    " --set 'solver.method=\"quasi-static\"' --set solver.outputs=4"
    " --set 'case.fig9.snapshots_s=[]'";

// The case JSON without its wall-clock time.
std::string without_wall_time(const std::string& text) {
  json j = json::parse(text);
  j["stats"].erase("wall_s");
  return j.dump();
}

}  // namespace

TEST_CASE(
    "long road cli: a quasi-static run beyond the budget is refused up front, with the "
    "estimate",
    "[cli][long_road][budget]") {
  const fs::path dir = fresh_dir("long-road-budget");
  // 4 km of class B from 0.5 cycles/m (1.02e6 cells, inside the model): 20 s of road time
  // took 273 steps (estimated 411); 10 h would need an estimated 8.5e3, 6 cell evaluations
  // each per cell: 5.2e10, 35 min of CPU (2 ns per evaluation and log2 of the cells).
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_washboard("sim --out " + (dir / "out").string() + kLongRough +
                               " --set road.length_m=4000.0 --set road.n_min_cycles_per_m=0.5"
                               " --set solver.duration_s=36000");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("case \"fig9\" (quasi-static) would take an estimated 8.46e+03 steps (5.2e+10 "
                   "cell evaluations of dH/dt on 1024000 cells, about 35 min of CPU; its stiffest "
                   "cell relaxes at 0.604 /s") != std::string::npos);
  CHECK(r.err.find("(limit 300 s of CPU): refused before starting; lower solver.duration_s") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(wall_s < 20);  // up front: about a second (the road at t = 0), not the run's minutes
}

TEST_CASE(
    "long road cli: 4 km of sine over 10 h quasi-static is refused up front by its estimated "
    "CPU time",
    "[cli][long_road][budget]") {
  const fs::path dir = fresh_dir("long-road-budget-sine");
  // 416 000 cells: its 1.64e10 cell evaluations pass the evaluation limit (2e10) but not the
  // time limit (5 min): 1.64e10 x log2(416 000) x 2 ns = 612 s. It ran about 10 min of CPU
  // (t = 1679 s in 19 CPU-s at 6.6 s a step, the stability bound of 7.09 s).
  const std::string sine =
      " --case fig9 --set 'solver.method=\"quasi-static\"' --set road.length_m=4000.0"
      " --set 'case.fig9.snapshots_s=[]'";
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_washboard("sim --out " + (dir / "out").string() + sine +
                               " --set solver.duration_s=36000");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("case \"fig9\" (quasi-static) would take an estimated 6.56e+03 steps (1.64e+10 "
                   "cell evaluations of dH/dt on 416000 cells, about 10 min of CPU;") !=
        std::string::npos);
  CHECK(r.err.find("(limit 300 s of CPU): refused before starting; lower solver.duration_s, or "
                   "shorten the road") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(wall_s < 20);
}

TEST_CASE("long road cli: a run estimated beyond 10 s says so in one line before it starts",
          "[cli][long_road][budget]") {
  const fs::path dir = fresh_dir("long-road-note");
  // 4 km of sine over 600 s: about 70 s of CPU estimated (an upper bound: it takes about 20).
  // The note comes before the first step; the run is then interrupted.
  const pid_t pid = washboard::testing::spawn_washboard(
      {"sim", "--out", (dir / "out").string(), "--case", "fig9", "--set",
       "solver.method=\"quasi-static\"", "--set", "road.length_m=4000.0", "--set",
       "case.fig9.snapshots_s=[]", "--set", "solver.duration_s=600"},
      dir / "err");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string err;
  while (err.find('\n') == std::string::npos && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    err = slurp(dir / "err");
  }
  ::kill(pid, SIGINT);
  const int status = washboard::testing::wait_exit_status(pid);
  err = slurp(dir / "err");
  INFO(err);
  CHECK(status == 130);
  CHECK(count_lines(err) == 2);
  CHECK(err.rfind(
            "washboard: note: case \"fig9\" (quasi-static) may take up to about 70 s of "
            "CPU; a line every minute says the road time it has reached (--progress: every 2 s, "
            "in place)\n",
            0) == 0);
  CHECK(err.find("washboard: error: interrupted") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "fig9.json"));
  // A short run says nothing.
  const auto quick = run_washboard("sim --out " + (dir / "quick").string() +
                                   " --case fig9 --set "
                                   "solver.duration_s=60 --set 'case.fig9.snapshots_s=[]'");
  INFO(quick.err);
  CHECK(quick.status == 0);
  CHECK(quick.err.empty());
}

TEST_CASE("long road cli: --progress shows the road time reached and changes no output",
          "[cli][long_road]") {
  const fs::path dir = fresh_dir("long-road-progress");
  const std::string run = kLongRough + " --set road.length_m=20.0 --set solver.duration_s=3600";
  const auto quiet = run_washboard("sim --out " + (dir / "quiet").string() + run);
  const auto shown = run_washboard("sim --progress --out " + (dir / "shown").string() + run);
  INFO(quiet.err << shown.err);
  REQUIRE(quiet.status == 0);
  REQUIRE(shown.status == 0);
  CHECK(quiet.err.empty());  // not a terminal, no --progress
  CHECK(without_wall_time(slurp(dir / "quiet" / "fig9.json")) ==
        without_wall_time(slurp(dir / "shown" / "fig9.json")));
  // The first line comes after 2 s: only a run that long shows one.
  const double wall_s = json::parse(slurp(dir / "shown" / "fig9.json"))["stats"]["wall_s"];
  if (wall_s > 2.5) {
    CHECK(shown.err.find("\rwashboard: sim: fig9 at t = ") != std::string::npos);
    CHECK(shown.err.find(" of 3.6e+03 s (") != std::string::npos);
    CHECK(shown.err.back() == '\n');
  }
}
