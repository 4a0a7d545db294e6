// road.initial = "random" | "file" through the binary: the road's spectrum in the case JSON,
// every refusal one line with exit 2 and nothing written.
#include "catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reduced_report.h"
#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kRandomRoad =
    " --set 'road.initial=\"random\"' --set road.length_m=10.0"
    " --set 'road.iso_class=\"B\"' --set road.n_min_cycles_per_m=0.5"
    " --set road.n_max_cycles_per_m=3.0 --set 'solver.method=\"quasi-static\"'"
    " --set solver.duration_s=600 --set solver.outputs=6 --set 'case.fig9.snapshots_s=[]'";
const std::string kRandom = " --case fig9" + kRandomRoad;

// A refused input: `args` after `--out DIR`, and what the one line must say.
struct Bad {
  std::string args, says;
};

// Each is one line on stderr, exit 2, and no output directory.
void check_refused(const std::string& command, const fs::path& dir, const std::vector<Bad>& bad) {
  for (const Bad& b : bad) {
    INFO(b.args);
    const auto r = run_washboard(command + " --out " + (dir / "out").string() + " " + b.args);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(b.says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

}  // namespace

TEST_CASE("rough road cli: random roughness, seeded, with its spectrum in the case JSON",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("rough-road-random");
  const auto a =
      run_washboard("sim --out " + (dir / "a").string() + kRandom + " --set road.seed=4");
  const auto b =
      run_washboard("sim --out " + (dir / "b").string() + kRandom + " --set road.seed=4");
  const auto c =
      run_washboard("sim --out " + (dir / "c").string() + kRandom + " --set road.seed=5");
  INFO(a.err << b.err << c.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  REQUIRE(c.status == 0);
  json ja = json::parse(slurp(dir / "a" / "fig9.json"));
  json jb = json::parse(slurp(dir / "b" / "fig9.json"));
  const json jc = json::parse(slurp(dir / "c" / "fig9.json"));
  const json& p = ja["parameters"];
  CHECK(p["road_initial"] == "random");
  CHECK(p["roughness"] == "power-law");
  CHECK(p["gd_n0_m3"].get<double>() == Approx(64e-6));  // class B's centre
  CHECK(p["seed"] == 4);
  CHECK_FALSE(p.contains("wavelength_m"));  // the sine's, not this road's
  CHECK(p["cells"] == 64 * 10 * 3);         // 64 cells per 1 / n_max, over 10 m
  const json& s = ja["spectrum"];
  CHECK(s["n_cycles_per_m"].size() == 64 * 10 * 3 / 2);
  CHECK(s["bin_cycles_per_m"].get<double>() == Approx(0.1));
  CHECK(s["gd_m3"].size() == 7);  // t = 0 and the 6 outputs
  CHECK(s["rms_m"].size() == 7);
  CHECK(s["dominant_band_m"][0].get<double>() == Approx(1 / 3.0));
  CHECK(s["dominant_band_m"][1].get<double>() == Approx(2.0));
  // The initial road's spectrum holds the band only: sum Gd dn over it is rms^2.
  double variance = 0;
  for (double g : s["gd_m3"][0]) variance += g * 0.1;
  CHECK(std::sqrt(variance) == Approx(s["rms_m"][0].get<double>()).epsilon(1e-9));
  // The same seed: the same file but for the time measured; another seed: another road.
  ja["stats"].erase("wall_s");
  jb["stats"].erase("wall_s");
  CHECK(ja == jb);
  CHECK(jc["spectrum"]["rms_m"][0] != s["rms_m"][0]);
}

TEST_CASE("rough road cli: a measured profile is the road, its length the profile's",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("rough-road-file");
  {
    std::ofstream out(dir / "track.csv");
    out.precision(17);
    out << "distance_m,height_mm\n";
    for (int i = 0; i < 1000; ++i) {
      const double x = 0.01 * i;
      out << x << ',' << 2.0 * std::sin(2 * std::numbers::pi * x / 0.5) << '\n';
    }
  }
  const std::string args =
      " --case fig9 --set 'road.initial=\"file\"' --set 'road.profile_file=\"" +
      (dir / "track.csv").string() +
      "\"' --set road.profile_periodic=true --set 'solver.method=\"quasi-static\"'"
      " --set solver.duration_s=60 --set solver.outputs=2"
      " --set 'case.fig9.snapshots_s=[0.0]'";
  const auto run = run_washboard("sim --out " + (dir / "out").string() + args);
  INFO(run.err);
  REQUIRE(run.status == 0);
  const json j = json::parse(slurp(dir / "out" / "fig9.json"));
  CHECK(j["parameters"]["road_initial"] == "file");
  CHECK(j["parameters"]["road_length_m"].get<double>() == Approx(10.0));
  CHECK(j["parameters"]["measured_points"] == 1000);
  // 2 mm amplitude at 0.5 m: rms sqrt(2) mm, the dominant wavelength 0.5 m.
  CHECK(j["spectrum"]["rms_m"][0].get<double>() == Approx(2e-3 / std::sqrt(2.0)).epsilon(1e-9));
  CHECK(j["spectrum"]["dominant_wavelength_m"][0].get<double>() == Approx(0.5).epsilon(1e-6));
  CHECK(j["snapshots"][0]["H_m"][0].get<double>() == Approx(0).margin(1e-12));
}

TEST_CASE("rough road cli: an unevenly spaced profile names the key that resamples it",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("rough-road-uneven");
  {
    std::ofstream out(dir / "uneven.csv");
    out.precision(17);
    for (int i = 0; i < 1000; ++i) {
      const double x = 0.01 * i + (i % 2 ? 0.002 : 0.0);  // steps of 12 and 8 mm
      out << x << ',' << 2.0 * std::sin(2 * std::numbers::pi * x / 0.5) << '\n';
    }
  }
  const std::string args =
      " --case fig9 --set 'road.initial=\"file\"' --set 'road.profile_file=\"" +
      (dir / "uneven.csv").string() +
      "\"' --set 'solver.method=\"quasi-static\"' --set solver.duration_s=60"
      " --set solver.outputs=2 --set 'case.fig9.snapshots_s=[0.0]'";
  const auto refused = run_washboard("sim --out " + (dir / "out").string() + args);
  INFO(refused.err);
  CHECK(refused.status == 2);
  CHECK(count_lines(refused.err) == 1);
  CHECK(refused.err.find("road.profile_resample = true interpolates") != std::string::npos);
  CHECK(refused.err.find("--resample") == std::string::npos);  // sim has no such option
  CHECK_FALSE(fs::exists(dir / "out"));
  const auto resampled = run_washboard("sim --out " + (dir / "out").string() + args +
                                       " --set road.profile_resample=true");
  INFO(resampled.err);
  CHECK(resampled.status == 0);
}

TEST_CASE("rough road cli: bad roughness is one line, exit 2, nothing written",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("rough-road-refused");
  const std::vector<Bad> bad = {
      {"--set 'road.iso_class=\"J\"'", "road.iso_class must be one of \"A\""},
      {"--set road.seed=1.5", "road.seed must be an integer"},
      {"--set road.seed=-1", "road.seed must be >= 0"},
      {"--set road.n_min_cycles_per_m=2.95 --set road.n_max_cycles_per_m=2.99",
       "holds no harmonic of the 10 m loop"},
      {"--set road.n_min_cycles_per_m=4", "must be below road.n_max_cycles_per_m"},
      {"--set road.rms_m=1e-3", "exactly one of road.iso_class"},
      {"--set road.initial_amplitude_m=0.02", "road.initial_amplitude_m is the sine's"},
      {"--set 'road.profile_file=\"x.csv\"'", "used only with road.initial = \"file\""},
      {"--set case.fig9.wavelength_m=1.0", "wavelength_m is the sine's"},
  };
  check_refused("sim" + kRandom, dir, bad);
  const auto no_length = run_washboard("sim --out " + (dir / "out").string() +
                                       " --set 'road.initial=\"random\"' --set road.rms_m=1e-3");
  CHECK(no_length.status == 2);
  CHECK(no_length.err.find("needs road.length_m") != std::string::npos);
  for (const char* command : {"report", "sweep"}) {
    INFO(command);
    const auto r =
        run_washboard(std::string(command) + " --out " + (dir / "out").string() + kRandomRoad);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find("runs with `washboard sim`") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

TEST_CASE("rough road cli: a road the model cannot carry is refused before any run, saying why",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("rough-road-domain");
  const std::string loop =
      " --case fig9 --set 'road.initial=\"random\"' --set road.length_m=20.0"
      " --set 'solver.method=\"quasi-static\"' --set solver.duration_s=20"
      " --set solver.outputs=4 --set 'case.fig9.snapshots_s=[]'";
  // Classes F-H on a 20 m loop stopped at t = 0 with "step size underflow"; the seed-3 road
  // of 4 km (1.02e6 cells) "went unstable at t = 1.1e-14 s (step 1)". Their heights give
  // the softness law settlement rates far beyond the vehicle's response.
  std::vector<Bad> bad;
  for (const char* iso : {"D", "F", "G", "H"}) {
    bad.push_back({loop + " --set 'road.iso_class=\"" + iso + "\"'", "too rough for the model"});
  }
  bad.push_back(
      {" --case fig9 --set 'road.initial=\"random\"' --set road.length_m=4000.0"
       " --set 'road.iso_class=\"B\"' --set road.seed=3"
       " --set 'solver.method=\"quasi-static\"' --set solver.duration_s=20"
       " --set solver.outputs=4 --set 'case.fig9.snapshots_s=[]'",
       "too rough for the model"});
  // A relief of 1e-300 m ran to growth 0, "marginal": it is lost in the contact force's
  // rounding.
  bad.push_back({loop + " --set road.rms_m=1e-300",
                 "is below 2.16e-13 m, what double precision carries through the contact force"});
  bad.push_back({loop + " --set road.rms_m=1e-300 --set 'solver.method=\"maccormack\"'",
                 "what double precision carries"});
  check_refused("sim", dir, bad);
  // What the refusal says: the heights, the slopes, the rate, against its limit.
  const auto r =
      run_washboard("sim --out " + (dir / "out").string() + loop + " --set 'road.iso_class=\"F\"'");
  CHECK(r.err.find("case \"fig9\" (quasi-static): the road is too rough for the model: at its "
                   "heights (up to ") != std::string::npos);
  CHECK(r.err.find(" static deflections g / omega0^2 per response time 1 / omega0") !=
        std::string::npos);
  // Class C on that loop is inside the model (0.048 m/s), and runs; D is not (4.85 m/s).
  const auto e = run_washboard("sim --out " + (dir / "e").string() + loop +
                               " --set solver.duration_s=1 --set 'road.iso_class=\"C\"'");
  INFO(e.err);
  CHECK(e.status == 0);
}

TEST_CASE("rough road cli: a bad wavelength selection is one line, exit 2, nothing written",
          "[cli][rough_road]") {
  const fs::path dir = fresh_dir("wavelength-selection-refused");
  const std::vector<Bad> bad = {
      {"--set wavelength_selection.iso_class='\"Z\"'",
       "wavelength_selection.iso_class must be one of"},
      {"--set 'wavelength_selection.speeds_m_s=[8.0, 6.0]'", "must be positive and increasing"},
      {"--set 'wavelength_selection.speeds_m_s=[]'", "needs at least one speed"},
      {"--set wavelength_selection.snapshots=1", "wavelength_selection.snapshots must be >= 2"},
      {"--set wavelength_selection.n_max_cycles_per_m=0.1", "must be below n_max_cycles_per_m"},
      {"--set wavelength_selection.length_m=-1", "wavelength_selection.length_m must be > 0"},
      {"--set wavelength_selection.speed=3", "unknown key 'wavelength_selection.speed'"},
  };
  check_refused("report", dir, bad);
}

namespace {

// A measured open stretch: 30 m at 1 cm, a 3 mm corrugation of 0.6 m pitch on a gentle slope.
fs::path write_washboard_profile(const fs::path& dir) {
  const fs::path path = dir / "washboard.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "x_m,z_mm\n";
  for (int i = 0; i < 3000; ++i) {
    const double x = 0.01 * i;
    out << x << ',' << 3.0 * std::sin(2 * std::numbers::pi * x / 0.6) + 0.1 * x << '\n';
  }
  return path;
}

}  // namespace

TEST_CASE("rough road cli: a measured profile beside the model in the report",
          "[cli][rough_road][slow]") {
  const fs::path dir = fresh_dir("profiles-report");
  const fs::path profile = write_washboard_profile(dir);
  const auto r =
      run_washboard("report --out " + (dir / "report").string() +
                    washboard::testing::reduced_report_args(dir / "cache") +
                    " --set 'profiles={files=[\"" + profile.string() + "\"], speeds_m_s=[9.0]}'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json summary = json::parse(slurp(dir / "report" / "summary.json"));
  const json& w = summary["wavelength_selection"];
  REQUIRE(w["measured_profiles"].size() == 1);
  const json& m = w["measured_profiles"][0];
  CHECK(m["file"] == "washboard.csv");
  CHECK(m["speed_m_s"] == 9.0);
  CHECK(m["dominant_wavelength_m"].get<double>() == Approx(0.6).epsilon(0.01));
  // The profile's speed joins the model's speeds (8, 9, 12; the vehicle's 10 m/s is its own
  // run), and the model's wavelength there is that run's.
  REQUIRE(w["speeds"].size() == 3);
  CHECK(w["speeds"][1]["speed_m_s"] == 9.0);
  CHECK(m["model_wavelength_m"] == w["speeds"][1]["selected_wavelength_m"]);
  const std::string html = slurp(dir / "report" / "index.html");
  CHECK(html.find("<h3>Measured profiles</h3>") != std::string::npos);
  CHECK(html.find("The measured profile washboard.csv (v = 9 m/s") != std::string::npos);
}

TEST_CASE("rough road cli: bad measured profiles are refused before any run", "[cli][rough_road]") {
  const fs::path dir = fresh_dir("profiles-refused");
  const fs::path good = write_washboard_profile(dir);
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "x_m,z_mm\n0,1\n0.01,nan\n";
  }
  const std::vector<Bad> bad = {
      {"--set 'profiles={files=[\"" + (dir / "bad.csv").string() + "\"], speeds_m_s=[9.0]}'",
       "bad.csv:3:"},
      {"--set 'profiles={files=[\"" + good.string() + "\"], speeds_m_s=[]}'",
       "one speed per file (1 files, 0 speeds)"},
      {"--set 'profiles={files=[\"" + good.string() + "\"], speeds_m_s=[-1.0]}'",
       "profiles.speeds_m_s must be > 0"},
      {"--set 'profiles={files=[\"" + good.string() +
           "\"], speeds_m_s=[9.0]}' --set wavelength_selection.enabled=false",
       "wavelength_selection.enabled = false leaves out"},
  };
  check_refused("report", dir, bad);
}
