#include "config/budget.h"
#include "config/config.h"

#include "catch.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace wr = washboard::app;
namespace fs = std::filesystem;

namespace {

std::string write_config(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "config";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    wr::load_config(path, overrides);
  } catch (const wr::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("config: built-in defaults are the paper's values", "[config]") {
  const wr::Config c = wr::load_config("", {});
  CHECK(c.vehicle.mass_kg == 1000.0);
  CHECK(c.vehicle.speed_m_s == 10.0);
  CHECK(c.vehicle.contact_area_m2 == 0.16);
  CHECK(c.vehicle.omega0_rad_s == 100.0);
  CHECK(c.road.initial_amplitude_m == 0.01);
  CHECK(c.road.softness_argument == washboard::sim::SoftnessArgument::kHeight);
  CHECK(c.solver.method == washboard::sim::Method::kMacCormack);
  CHECK(c.solver.cells == 64);
  REQUIRE(c.cases.size() == 2);
  CHECK(c.cases[0].wavelength_m == 1.0);
  CHECK(c.cases[0].damping_kg_s == 2.0e4);
  CHECK(c.cases[1].damping_kg_s == 1.0e5);
  REQUIRE(c.sweep.axes.size() == 2);
  CHECK(c.sweep.axes[0].parameter == "wavelength_m");
  CHECK(c.sweep.axes[0].values.size() == 32);
  CHECK(c.sweep.axes[1].values.front() == 5.0e3);
  CHECK(c.sweep.axes[1].values.back() == 2.0e5);
  CHECK(c.sha256.size() == 64);
}

TEST_CASE("config: samples/paper.toml spells out the built-in defaults", "[config]") {
  const wr::Config file = wr::load_config(WASHBOARD_SOURCE_DIR "/samples/paper.toml", {});
  const wr::Config defaults = wr::load_config("", {});
  CHECK(file.vehicle.mass_kg == defaults.vehicle.mass_kg);
  CHECK(file.road.initial_amplitude_m == defaults.road.initial_amplitude_m);
  CHECK(file.solver.duration_s == defaults.solver.duration_s);
  CHECK(file.solver.outputs == defaults.solver.outputs);
  REQUIRE(file.cases.size() == defaults.cases.size());
  for (std::size_t i = 0; i < file.cases.size(); ++i) {
    CHECK(file.cases[i].name == defaults.cases[i].name);
    CHECK(file.cases[i].snapshots_s == defaults.cases[i].snapshots_s);
  }
  REQUIRE(file.sweep.axes.size() == defaults.sweep.axes.size());
  for (std::size_t i = 0; i < file.sweep.axes.size(); ++i) {
    CHECK(file.sweep.axes[i].values == defaults.sweep.axes[i].values);
  }
  // Paths: relative to the file there, to the current directory for the defaults.
  CHECK(fs::path(file.fit.data_file).filename() == "consolidation_synthetic.csv");
  CHECK(fs::path(file.fit.data_file) ==
        fs::path(WASHBOARD_SOURCE_DIR "/samples/consolidation_synthetic.csv").lexically_normal());
}

TEST_CASE("config: samples/paper.toml and the built-in defaults agree key by key", "[config]") {
  const wr::Config file = wr::load_config(WASHBOARD_SOURCE_DIR "/samples/paper.toml", {});
  const wr::Config defaults = wr::load_config("", {});
  toml::table a = toml::parse(file.effective_toml);
  toml::table b = toml::parse(defaults.effective_toml);
  // The file names its data and recipe; the defaults use the built-in ones (the same bytes).
  a["fit"].as_table()->erase("data");
  a["fit"].as_table()->erase("synth_recipe");
  std::ostringstream ta, tb;
  ta << a;
  tb << b;
  CHECK(ta.str() == tb.str());
  // And the comparison can fail: one changed value shows.
  toml::table c = toml::parse(defaults.effective_toml);
  c["solver"].as_table()->insert_or_assign("cells", 65);
  std::ostringstream tc;
  tc << c;
  CHECK(tc.str() != tb.str());
}

TEST_CASE("config: the built-in [fit] values are fit::FitOptions' defaults", "[config]") {
  const washboard::fit::FitOptions built_in = wr::load_config("", {}).fit.options, defaults;
  CHECK(built_in.methods == defaults.methods);
  CHECK(built_in.exclude_masses_kg == defaults.exclude_masses_kg);
  CHECK(built_in.right_points == defaults.right_points);
  CHECK(built_in.left_points == defaults.left_points);
  CHECK(built_in.monte_carlo_realisations == defaults.monte_carlo_realisations);
  CHECK(built_in.monte_carlo_seed == defaults.monte_carlo_seed);
  // The vehicle pressure is computed from [vehicle] when the fit runs: M g / S.
  CHECK(defaults.vehicle_pressure_Pa == Approx(1000 * 9.80665 / 0.16).epsilon(1e-6));
}

TEST_CASE("config: a key that would be ignored is refused", "[config]") {
  CHECK(error_of("", {"softness.alpha_per_mm=0"}) ==
        "--set softness.alpha_per_mm=0: softness.alpha_per_mm is used only with softness.source "
        "= \"custom\" (source is \"table1\")");
  CHECK(error_of("", {"softness.fit_method=paper"})
            .find("used only with softness.source = "
                  "\"fit\"") != std::string::npos);
  CHECK(error_of("", {"softness.source=custom", "softness.beta_per_mm=3"}).empty());
}

TEST_CASE("config: road.length_m holds whole wavelengths of every case, and of a sweep's",
          "[config]") {
  CHECK(wr::load_config("", {"road.length_m=20.0"}).road.length_m == 20.0);
  const std::string file = write_config("road.toml", "[road]\nlength_m = 2.5\n");
  CHECK(error_of(file) == file +
                              ":2: road.length_m = 2.5 m is not a whole number (1 to 10^6) of case "
                              "\"fig9\"'s wavelength 1 m: the initial sine must close on the loop");
  CHECK(error_of("", {"road.length_m=0.5"}).find("is not a whole number") != std::string::npos);
  CHECK(error_of("", {"road.length_m=0"}).find("must be > 0") != std::string::npos);
  // The default sweep's wavelengths (0.4 to 2 m in 32 steps) do not divide 20 m: a sweep is
  // refused where it would run, not a `sim` of the cases.
  const wr::Config c = wr::load_config("", {"road.length_m=20.0"});
  CHECK_THROWS_WITH(wr::check_sweep_budget(c),
                    Catch::Contains("not a whole number (1 to 10^6) of the swept wavelength"));
  CHECK_NOTHROW(wr::check_sweep_budget(
      wr::load_config("", {"road.length_m=20.0", "sweep.wavelength_m={values=[0.5, 1.0, 2.0]}"})));
}

TEST_CASE("config: fit.methods selects the fit methods and is validated", "[config]") {
  CHECK(wr::load_config("", {}).fit.options.methods ==
        std::vector<std::string>{"paper", "global-ode"});
  CHECK(wr::load_config("", {"fit.methods=[\"paper\"]"}).fit.options.methods ==
        std::vector<std::string>{"paper"});
  CHECK(error_of("", {"fit.methods=[\"global-ode\"]"}).find("must include \"paper\"") !=
        std::string::npos);
  CHECK(error_of("", {"fit.methods=[\"paper\", \"bogus\"]"}).find("fit.methods must hold") !=
        std::string::npos);
  CHECK(error_of("", {"fit.methods=[\"paper\", \"paper\"]"}).find("twice") != std::string::npos);
  // The old, inert key is gone, and the message says where it went.
  CHECK(error_of("", {"fit.method=paper"}).find("did you mean 'fit.methods'?") !=
        std::string::npos);
}

TEST_CASE("config: an unknown key is refused with its line and the nearest valid key", "[config]") {
  const std::string path = write_config("unknown.toml", "[solver]\ncells = 64\ncell = 32\n");
  const std::string e = error_of(path);
  CHECK(e == path + ":3: unknown key 'solver.cell' (did you mean 'solver.cells'?)");
  const std::string top = write_config("unknown_top.toml", "[vehicel]\nmass_kg = 1\n");
  CHECK(error_of(top) == top + ":1: unknown key 'vehicel' (did you mean 'vehicle'?)");
}

TEST_CASE("config: wrong types and out-of-range values are refused, not clamped", "[config]") {
  const std::string wrong = write_config("type.toml", "[vehicle]\nmass_kg = \"heavy\"\n");
  CHECK(error_of(wrong) == wrong + ":2: vehicle.mass_kg must be a number (got a string)");
  CHECK(error_of(write_config("mass.toml", "[vehicle]\nmass_kg = -1\n"))
            .find("vehicle.mass_kg must be > 0 (got -1)") != std::string::npos);
  CHECK(error_of(write_config("damp.toml", "[[case]]\nname='a'\nwavelength_m=1\ndamping_kg_s=-5\n"))
            .find(":4: case.damping_kg_s must be >= 0") != std::string::npos);
  CHECK(error_of(write_config("courant.toml", "[solver]\ncourant = 1.5\n"))
            .find("solver.courant must be in (0, 1]") != std::string::npos);
  CHECK(error_of(write_config("cells.toml", "[solver]\ncells = 4\n"))
            .find("solver.cells must be >= 8 (got 4)") != std::string::npos);
  CHECK(error_of(write_config("cellsf.toml", "[solver]\ncells = 64.5\n"))
            .find("solver.cells must be an integer") != std::string::npos);
  CHECK(error_of(write_config("outputs.toml", "[solver]\noutputs = 1\n"))
            .find("solver.outputs must be >= 2") != std::string::npos);
  CHECK(error_of(write_config("freq.toml", "[vehicle]\nomega0_rad_s = 0\n"))
            .find("omega0_rad_s must be > 0") != std::string::npos);
  CHECK(error_of(write_config("area.toml", "[vehicle]\ncontact_area_m2 = 0\n"))
            .find("contact_area_m2 must be > 0") != std::string::npos);
  CHECK(error_of(write_config("speed.toml", "[vehicle]\nspeed_m_s = nan\n"))
            .find("speed_m_s must be finite") != std::string::npos);
  CHECK(
      error_of(write_config("method.toml", "[solver]\nmethod = \"euler\"\n"))
          .find("solver.method must be one of \"maccormack\", \"heun-central\", \"quasi-static\", "
                "\"characteristics\" (got \"euler\")") != std::string::npos);
  CHECK(error_of(
            write_config("snap.toml",
                         "[[case]]\nname='a'\nwavelength_m=1\ndamping_kg_s=5\nsnapshots_s=[-1]\n"))
            .find("snapshot time -1 s must be >= 0") != std::string::npos);
  CHECK(error_of(write_config("syntax.toml", "[solver\n"))
            .rfind(write_config("syntax.toml", "[solver\n") + ":1:", 0) == 0);
}

TEST_CASE(
    "config: vehicle.contact is bilateral or unilateral, and unilateral runs maccormack "
    "or characteristics",
    "[config]") {
  CHECK(wr::load_config("", {}).vehicle.contact == washboard::sim::Contact::kBilateral);
  CHECK(error_of("", {"vehicle.contact=sticky"}) ==
        "--set vehicle.contact=sticky: vehicle.contact must be one of \"bilateral\", "
        "\"unilateral\" (got \"sticky\")");
  const std::string quasi =
      write_config("contact_qs.toml",
                   "[vehicle]\ncontact = \"unilateral\"\n[solver]\nmethod = \"quasi-static\"\n");
  CHECK(error_of(quasi) == quasi +
                               ":4: vehicle.contact = \"unilateral\" runs with solver.method = "
                               "\"maccormack\" or \"characteristics\" only, not \"quasi-static\" "
                               "(its vehicle never leaves the road)");
  CHECK(error_of("", {"vehicle.contact=unilateral", "solver.method=heun-central"})
            .find("runs with solver.method = \"maccormack\" or \"characteristics\" only") !=
        std::string::npos);
  CHECK(wr::load_config("", {"vehicle.contact=unilateral", "solver.method=characteristics"})
            .solver.method == washboard::sim::Method::kCharacteristics);
  CHECK(error_of("",
                 {"solver.method=characteristics", "vehicle.speed_m_s={mean=10, sd=2, classes=3}"})
            .find("solver.method = \"characteristics\" runs one vehicle, not mixed traffic") !=
        std::string::npos);
  CHECK(error_of("", {"vehicle.contact=unilateral", "vehicle.speed_m_s={mean=10, sd=2, classes=3}"})
            .find("vehicle.contact = \"unilateral\" runs one vehicle, not a speed distribution") !=
        std::string::npos);
  CHECK(error_of(write_config("contact_classes.toml",
                              "[[vehicle]]\nname = \"car\"\ncontact = \"unilateral\"\n"))
            .find("unknown key 'vehicle.contact'") != std::string::npos);
  // The default sweep is quasi-static: a unilateral sweep must say maccormack, the report
  // keeps the paper's contact.
  const wr::Config uni = wr::load_config("", {"vehicle.contact=unilateral"});
  CHECK_THROWS_WITH(wr::require_sweep_contact(uni),
                    "vehicle.contact = \"unilateral\" sweeps with sweep.method = \"maccormack\" "
                    "or \"characteristics\" only, not \"quasi-static\" (its vehicle never "
                    "leaves the road)");
  CHECK_NOTHROW(wr::require_sweep_contact(
      wr::load_config("", {"vehicle.contact=unilateral", "sweep.method=maccormack"})));
  CHECK_NOTHROW(wr::require_sweep_contact(
      wr::load_config("", {"vehicle.contact=unilateral", "sweep.method=characteristics"})));
  CHECK_THROWS_WITH(wr::require_bilateral_contact(uni, "the report"),
                    Catch::StartsWith("the report runs the paper's bilateral contact"));
  CHECK_NOTHROW(wr::require_bilateral_contact(wr::load_config("", {}), "the report"));
}

TEST_CASE("config: the stripes' and the sensitivity runs' designs are refused where absurd",
          "[config]") {
  const std::string step = write_config("stripes_step.toml", "[stripes]\nstep = 0.7\n");
  CHECK(error_of(step) == step + ":2: stripes.step must be in [0.001, 0.5] (got 0.7)");
  const std::string speeds =
      write_config("stripes_speeds.toml", "[stripes]\nspeeds_m_s = [10.0, 8.0]\n");
  CHECK(error_of(speeds) == speeds + ":2: stripes.speeds_m_s must be positive and increasing");
  CHECK(error_of(write_config("stripes_n.toml", "[stripes]\nharmonics = 0\n"))
            .find("stripes.harmonics must be >= 1 (got 0)") != std::string::npos);
  const std::string times =
      write_config("sensitivity_times.toml", "[sensitivity]\ndurations_s = []\n");
  CHECK(error_of(times) == times + ":2: sensitivity.durations_s must not be empty");
  CHECK(error_of(write_config("sensitivity_h0.toml", "[sensitivity]\namplitudes_m = [-1e-3]\n"))
            .find("sensitivity.amplitudes_m must be positive and increasing") != std::string::npos);
}

TEST_CASE("config: the onset map's design is refused where absurd", "[config]") {
  const std::string order =
      write_config("onset_order.toml", "[onset]\nspeed_from_m_s = 10.0\nspeed_to_m_s = 5.0\n");
  CHECK(error_of(order) == order +
                               ":3: onset.speed_to_m_s must be above onset.speed_from_m_s (got 10 "
                               "to 5 m/s)");
  const std::string rows =
      write_config("onset_rows.toml", "[onset]\ndampings = 4\nrefined_rows = 5\n");
  CHECK(error_of(rows) ==
        rows + ":3: onset.refined_rows must be at most onset.dampings (got 5 of 4)");
  // Only the dampings given: the refusal points at the key that is there.
  const std::string few = write_config("onset_few.toml", "[onset]\ndampings = 2\n");
  CHECK(error_of(few) ==
        few + ":2: onset.refined_rows must be at most onset.dampings (got 3 of 2)");
  CHECK(error_of("", {"onset.wavelength_m=0.001"})
            .find("onset.wavelength_m must be in [0.01, 100] m (got 0.001)") != std::string::npos);
  CHECK(error_of("", {"onset.speeds=1"}).find("onset.speeds must be >= 2") != std::string::npos);
  CHECK(error_of("", {"onset.damping_ratio=20.0"}).find("onset.damping_ratio must be in (0, 10]") !=
        std::string::npos);
  CHECK(error_of("", {"onset.speed_to_m_s=150.0"})
            .find("onset.speed_to_m_s must be at most 100 m/s") != std::string::npos);
  CHECK(error_of("", {"onset.speeds=16", "onset.dampings=8"}).empty());
}

TEST_CASE("config: a missing file is refused", "[config]") {
  CHECK(error_of("/nonexistent/washboard.toml") ==
        "/nonexistent/washboard.toml: cannot read the configuration file: No such file or "
        "directory");
}

TEST_CASE("config: --set overrides any key with a TOML value", "[config]") {
  const wr::Config c = wr::load_config(
      "", {"solver.method=\"quasi-static\"", "softness.source=custom", "softness.alpha_per_mm=0",
           "solver.cells=128", "case.fig10.damping_kg_s=5e4", "case.0.snapshots_s=[0, 60]",
           "sweep={damping_kg_s={values=[1e4, 2e4]}}"});
  CHECK(c.solver.method == washboard::sim::Method::kQuasiStatic);
  CHECK(c.softness.custom.alpha_per_mm == 0.0);
  CHECK(c.solver.cells == 128);
  CHECK(c.cases[1].damping_kg_s == 5e4);
  CHECK(c.cases[0].snapshots_s == std::vector<double>{0, 60});
  REQUIRE(c.sweep.axes.size() == 1);
  CHECK(c.sweep.axes[0].values == std::vector<double>{1e4, 2e4});
  CHECK(c.sha256 != wr::load_config("", {}).sha256);
}

TEST_CASE("config: a bad --set names the argument", "[config]") {
  CHECK(error_of("", {"solver.cells=4"}) ==
        "--set solver.cells=4: solver.cells must be >= 8 (got 4)");
  CHECK(error_of("", {"solver.cels=80"})
            .find("unknown key 'solver.cels' (did you mean 'solver.cells'?)") != std::string::npos);
  // A bare word is a string; where the key wants a number, the key is named.
  CHECK(error_of("", {"solver.method=quasi-static"}).empty());
  CHECK(error_of("", {"solver.cells=many"}) ==
        "--set solver.cells=many: solver.cells must be an integer (got a string)");
  CHECK(error_of("", {"solver.cells=[1, 2"})
            .rfind("--set solver.cells=[1, 2: VALUE is not a TOML value", 0) == 0);
  CHECK(error_of("", {"nonsense"}) == "--set nonsense: expected KEY=VALUE");
  CHECK(error_of("", {"case.nosuch.damping_kg_s=1"}) ==
        "--set case.nosuch.damping_kg_s=1: no entry 'nosuch' in 'case'");
}

TEST_CASE("config: sweep axes are checked", "[config]") {
  CHECK(error_of("", {"sweep.wavelength_m={from=1, to=2, count=0}"})
            .find("sweep.wavelength_m.count must be >= 1") != std::string::npos);
  CHECK(error_of("", {"sweep.damping_kg_s={from=0, to=1e5, count=4, spacing=\"log\"}"})
            .find("log spacing needs from > 0 and to > 0") != std::string::npos);
  CHECK(error_of("", {"sweep.wavelength_m={from=-1, to=2, count=3}"})
            .find("sweep.wavelength_m values must be > 0") != std::string::npos);
  CHECK(
      error_of("", {"sweep.gravity={from=1, to=2, count=3}"}).find("unknown key 'sweep.gravity'") !=
      std::string::npos);
  const wr::Config c = wr::load_config(
      "", {"sweep={speed_m_s={from=5, to=15, count=3}, damping_kg_s={values=[1e4]}}"});
  REQUIRE(c.sweep.axes.size() == 2);
  CHECK(c.sweep.axes[0].values == std::vector<double>{5, 10, 15});
}

namespace {

// Each listed key with a valid value that is not its default, and what must then be read
// back: a key the list names but the loader cannot set (or silently drops) fails here, and
// so does a key added to the list without an entry below.
struct KeyProbe {
  std::vector<std::string> overrides;
  std::function<bool(const wr::Config&)> took_effect;
};

std::map<std::string, KeyProbe> key_probes() {
  namespace sim = washboard::sim;
  using C = const wr::Config&;
  const std::string abs = fs::absolute("probe").lexically_normal().string();
  const auto axis = [](C c, const std::string& name, const std::vector<double>& values) {
    return std::any_of(c.sweep.axes.begin(), c.sweep.axes.end(), [&](const sim::SweepAxis& a) {
      return a.parameter == name && a.values == values;
    });
  };
  const auto sweep_probe = [&](const std::string& name) {
    return KeyProbe{{"sweep." + name + "={values=[0.5, 0.75]}"}, [=](C c) {
                      return axis(c, name, {0.5, 0.75});
                    }};
  };
  // A measured profile for the road.initial = "file" keys: 100 points, 1 cm apart, heights in
  // mm (or in m, for profile_z_unit).
  fs::create_directories(WASHBOARD_TEST_OUTPUT_DIR);
  const std::string profile =
      (fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "probe_profile.txt").lexically_normal().string();
  {
    std::ofstream out(profile);
    for (int i = 0; i < 100; ++i) out << 0.01 * i << ' ' << (i % 7) << '\n';
  }
  const std::string uneven =
      (fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "probe_uneven.txt").lexically_normal().string();
  {
    std::ofstream out(uneven);
    for (int i = 0; i < 100; ++i) out << 0.01 * i + (i % 2 ? 0.002 : 0.0) << ' ' << (i % 7) << '\n';
  }
  const std::vector<std::string> random{"road.initial=random", "road.length_m=5.0",
                                        "road.rms_m=1e-3"};
  const auto with_random = [=](std::vector<std::string> more) {
    more.insert(more.begin(), random.begin(), random.end());
    return more;
  };
  const std::vector<std::string> file{"road.initial=file", "road.profile_file=\"" + profile + "\""};
  const auto with_file = [=](std::vector<std::string> more) {
    more.insert(more.begin(), file.begin(), file.end());
    return more;
  };
  return {
      {"road.initial", {random, [](C c) { return c.road.initial == sim::RoadInitial::kRandom; }}},
      {"road.seed",
       {with_random({"road.seed=17"}), [](C c) { return c.road.roughness.seed == 17; }}},
      {"road.rms_m",
       {random,
        [](C c) {
          return c.road.roughness.spectrum == sim::Roughness::Spectrum::kWhite &&
                 c.road.roughness.rms_m == 1e-3;
        }}},
      {"road.iso_class",
       {{"road.initial=random", "road.length_m=5.0", "road.iso_class=C"},
        [](C c) { return c.road.roughness.gd_n0_m3 == 256e-6; }}},
      {"road.gd_n0_m3",
       {{"road.initial=random", "road.length_m=5.0", "road.gd_n0_m3=1e-5"},
        [](C c) { return c.road.roughness.gd_n0_m3 == 1e-5; }}},
      {"road.waviness",
       {{"road.initial=random", "road.length_m=5.0", "road.gd_n0_m3=1e-5", "road.waviness=2.5"},
        [](C c) { return c.road.roughness.waviness == 2.5; }}},
      {"road.n_min_cycles_per_m",
       {with_random({"road.n_min_cycles_per_m=0.5"}),
        [](C c) { return c.road.n_min_cycles_per_m == 0.5; }}},
      {"road.n_max_cycles_per_m",
       {with_random({"road.n_max_cycles_per_m=3.0"}),
        [](C c) { return c.road.n_max_cycles_per_m == 3.0; }}},
      {"road.profile_file",
       {file,
        [](C c) {
          return c.road.initial == sim::RoadInitial::kFile &&
                 c.road.measured_height_m.size() == 100 && c.road.measured_height_m[1] == 1e-3;
        }}},
      {"road.profile_x_unit",
       {with_file({"road.profile_x_unit=mm", "road.n_max_cycles_per_m=4000"}),
        [](C c) { return std::fabs(c.road.measured_spacing_m - 1e-5) < 1e-12; }}},
      {"road.profile_z_unit",
       {with_file({"road.profile_z_unit=m"}),
        [](C c) {
          return c.road.measured_height_m.size() == 100 && c.road.measured_height_m[1] == 1;
        }}},
      {"road.profile_periodic",
       {with_file({"road.profile_periodic=true"}), [](C c) { return c.road.measured_periodic; }}},
      // Refused without it: the file's steps alternate 12 and 8 mm.
      {"road.profile_resample",
       {{"road.initial=file", "road.profile_file=\"" + uneven + "\"", "road.profile_resample=true"},
        [](C c) { return c.road.measured_height_m.size() >= 64; }}},
      {"vehicle.mass_kg",
       {{"vehicle.mass_kg=1500"}, [](C c) { return c.vehicle.mass_kg == 1500; }}},
      {"vehicle.speed_m_s",
       {{"vehicle.speed_m_s=12.5"}, [](C c) { return c.vehicle.speed_m_s == 12.5; }}},
      {"vehicle.contact_area_m2",
       {{"vehicle.contact_area_m2=0.2"}, [](C c) { return c.vehicle.contact_area_m2 == 0.2; }}},
      {"vehicle.omega0_rad_s",
       {{"vehicle.omega0_rad_s=80"}, [](C c) { return c.vehicle.omega0_rad_s == 80; }}},
      {"vehicle.contact",
       {{"vehicle.contact=unilateral"},
        [](C c) { return c.vehicle.contact == sim::Contact::kUnilateral; }}},
      {"uncertainty.enabled",
       {{"uncertainty.enabled=true"}, [](C c) { return c.uncertainty.enabled; }}},
      {"uncertainty.samples",
       {{"uncertainty.samples=8"},
        [](C c) { return c.uncertainty.enabled && c.uncertainty.samples == 8; }}},
      {"uncertainty.source",
       {{"uncertainty.source=\"monte-carlo\""},
        [](C c) { return c.uncertainty.source == "monte-carlo"; }}},
      {"uncertainty.seed", {{"uncertainty.seed=7"}, [](C c) { return c.uncertainty.seed == 7; }}},
      {"uncertainty.points",
       {{"uncertainty.points=5"}, [](C c) { return c.uncertainty.points == 5; }}},
      {"mixed_traffic.enabled",
       {{"mixed_traffic.enabled=true"}, [](C c) { return c.mixed_traffic.enabled; }}},
      {"mixed_traffic.name",
       {{"mixed_traffic.name=\"truck\""}, [](C c) { return c.mixed_traffic.name == "truck"; }}},
      {"mixed_traffic.mass_kg",
       {{"mixed_traffic.mass_kg=2000"}, [](C c) { return c.mixed_traffic.heavy.mass_kg == 2000; }}},
      {"mixed_traffic.speed_m_s",
       {{"mixed_traffic.speed_m_s=9"}, [](C c) { return c.mixed_traffic.heavy.speed_m_s == 9; }}},
      {"mixed_traffic.contact_area_m2",
       {{"mixed_traffic.contact_area_m2=0.3"},
        [](C c) { return c.mixed_traffic.heavy.contact_area_m2 == 0.3; }}},
      {"mixed_traffic.omega0_rad_s",
       {{"mixed_traffic.omega0_rad_s=70"},
        [](C c) { return c.mixed_traffic.heavy.omega0_rad_s == 70; }}},
      {"mixed_traffic.damping_kg_s",
       {{"mixed_traffic.damping_kg_s=5e4"},
        [](C c) { return c.mixed_traffic.damping_kg_s == 5e4; }}},
      {"mixed_traffic.shares",
       {{"mixed_traffic.shares=[0.0, 0.25]"},
        [](C c) {
          return c.mixed_traffic.shares == std::vector<double>{0.0, 0.25};
        }}},
      // The keys of a [[vehicle]] class: an array of inline tables through --set.
      {"vehicle.name",
       {{"vehicle=[{name = \"van\"}]"},
        [](C c) { return c.traffic.size() == 1 && c.traffic[0].name == "van"; }}},
      {"vehicle.damping_kg_s",
       {{"vehicle=[{damping_kg_s = 3e4}]"},
        [](C c) { return c.traffic.size() == 1 && c.traffic[0].damping_kg_s == 3e4; }}},
      {"vehicle.share",
       {{"vehicle=[{name = \"a\", share = 0.25}, {name = \"b\", share = 0.75}]"},
        [](C c) { return c.traffic.size() == 2 && c.traffic[1].share == 0.75; }}},
      {"vehicle.vehicles_per_day",
       {{"vehicle=[{name = \"a\", vehicles_per_day = 150.0}, {name = \"b\", "
         "vehicles_per_day = 50.0, speed_m_s = 5.0}]"},
        [](C c) {
          // Equal patches: shares 150/10 : 50/5, and [traffic]'s total their sum.
          return c.traffic.size() == 2 && c.traffic[1].vehicles_per_day == 50.0 &&
                 std::fabs(c.traffic[0].share - 0.6) < 1e-12 &&
                 c.traffic_clock.traffic.vehicles_per_day == 200;
        }}},
      {"vehicle.speed_m_s.mean",
       {{"vehicle.speed_m_s={mean = 12.0, sd = 2.0}"},
        [](C c) { return c.traffic.size() == 5 && c.traffic[2].vehicle.speed_m_s == Approx(12); }}},
      {"vehicle.speed_m_s.sd",
       {{"vehicle.speed_m_s={mean = 10.0, sd = 3.0}"},
        [](C c) {
          return c.traffic.size() == 5 && c.traffic[4].vehicle.speed_m_s > 10 + 3 * 2.8;
        }}},
      {"vehicle.speed_m_s.classes",
       {{"vehicle.speed_m_s={mean = 10.0, sd = 2.0, classes = 3}"},
        [](C c) { return c.traffic.size() == 3; }}},
      {"road.initial_amplitude_m",
       {{"road.initial_amplitude_m=0.002"},
        [](C c) { return c.road.initial_amplitude_m == 0.002; }}},
      {"road.softness_argument",
       {{"road.softness_argument=settlement"},
        [](C c) { return c.road.softness_argument == sim::SoftnessArgument::kSettlement; }}},
      {"softness.source",
       {{"softness.source=custom"},
        [](C c) { return c.softness.source == wr::SoftnessSource::kCustom; }}},
      {"softness.alpha_per_mm",
       {{"softness.source=custom", "softness.alpha_per_mm=0.25"},
        [](C c) { return c.softness.custom.alpha_per_mm == 0.25; }}},
      {"softness.beta_per_mm",
       {{"softness.source=custom", "softness.beta_per_mm=4.5"},
        [](C c) { return c.softness.custom.beta_per_mm == 4.5; }}},
      {"softness.gamma_a",
       {{"softness.source=custom", "softness.gamma_a=0.125"},
        [](C c) { return c.softness.custom.gamma_a == 0.125; }}},
      {"softness.gamma_b",
       {{"softness.source=custom", "softness.gamma_b=0.375"},
        [](C c) { return c.softness.custom.gamma_b == 0.375; }}},
      {"softness.fit_file",
       {{"softness.source=fit", "softness.fit_file=probe"},
        [=](C c) {
          return c.softness.source == wr::SoftnessSource::kFit && c.softness.fit_file == abs;
        }}},
      {"softness.fit_method",
       {{"softness.source=fit", "softness.fit_file=probe", "softness.fit_method=global-ode"},
        [](C c) { return c.softness.fit_method == "global-ode"; }}},
      {"solver.method",
       {{"solver.method=heun-central"},
        [](C c) { return c.solver.method == sim::Method::kHeunCentral; }}},
      {"solver.cells", {{"solver.cells=96"}, [](C c) { return c.solver.cells == 96; }}},
      {"road.length_m", {{"road.length_m=20.0"}, [](C c) { return c.road.length_m == 20.0; }}},
      {"solver.grid",
       {{"solver.grid=per-wavelength"},
        [](C c) { return c.solver.grid == sim::Grid::kPerWavelength; }}},
      {"solver.resonance_cells",
       {{"solver.resonance_cells=96"}, [](C c) { return c.solver.resonance_cells == 96; }}},
      {"solver.courant", {{"solver.courant=0.25"}, [](C c) { return c.solver.courant == 0.25; }}},
      {"solver.duration_s",
       {{"solver.duration_s=120"}, [](C c) { return c.solver.duration_s == 120; }}},
      {"solver.outputs", {{"solver.outputs=7"}, [](C c) { return c.solver.outputs == 7; }}},
      {"solver.rtol", {{"solver.rtol=1e-8"}, [](C c) { return c.solver.rtol == 1e-8; }}},
      {"case.name", {{"case.0.name=probe"}, [](C c) { return c.cases.at(0).name == "probe"; }}},
      {"case.wavelength_m",
       {{"case.0.wavelength_m=0.8"}, [](C c) { return c.cases.at(0).wavelength_m == 0.8; }}},
      {"case.damping_kg_s",
       {{"case.0.damping_kg_s=3e4"}, [](C c) { return c.cases.at(0).damping_kg_s == 3e4; }}},
      {"case.snapshots_s",
       {{"case.0.snapshots_s=[0, 5]"},
        [](C c) {
          return c.cases.at(0).snapshots_s == std::vector<double>{0, 5};
        }}},
      {"sweep.method",
       {{"sweep.method=maccormack"},
        [](C c) { return c.sweep.method == sim::Method::kMacCormack; }}},
      {"sweep.refine_every",
       {{"sweep.refine_every=2"}, [](C c) { return c.sweep.refine_every == 2; }}},
      {"sweep.solver_check_points",
       {{"sweep.solver_check_points=3"}, [](C c) { return c.sweep.solver_check_points == 3; }}},
      {"sweep.solver_check_low_damping",
       {{"sweep.solver_check_low_damping=0"},
        [](C c) { return c.sweep.solver_check_low_damping == 0; }}},
      {"sweep.wavelength_m", sweep_probe("wavelength_m")},
      {"sweep.damping_kg_s", sweep_probe("damping_kg_s")},
      {"sweep.speed_m_s", sweep_probe("speed_m_s")},
      {"sweep.omega0_rad_s", sweep_probe("omega0_rad_s")},
      {"sweep.mass_kg", sweep_probe("mass_kg")},
      {"sweep.contact_area_m2", sweep_probe("contact_area_m2")},
      {"sweep.initial_amplitude_m", sweep_probe("initial_amplitude_m")},
      {"sweep.share",
       {{"vehicle=[{name=\"car\", share=0.8}, {name=\"slow\", speed_m_s=6.0, share=0.2}]",
         "sweep.share={class=\"slow\", values=[0.0, 0.5]}"},
        [=](C c) {
          return std::any_of(c.sweep.axes.begin(), c.sweep.axes.end(), [](const sim::SweepAxis& a) {
            return a.parameter == "share" && a.vehicle_class == "slow" &&
                   a.values == std::vector<double>{0.0, 0.5};
          });
        }}},
      {"fit.data", {{"fit.data=probe"}, [=](C c) { return c.fit.data_file == abs; }}},
      {"fit.synth_recipe",
       {{"fit.synth_recipe=probe"}, [=](C c) { return c.fit.synth_recipe_file == abs; }}},
      {"fit.methods",
       {{"fit.methods=[\"paper\"]"},
        [](C c) { return c.fit.options.methods == std::vector<std::string>{"paper"}; }}},
      {"fit.exclude_masses_kg",
       {{"fit.exclude_masses_kg=[0.8, 1.6]"},
        [](C c) {
          return c.fit.options.exclude_masses_kg == std::vector<double>{0.8, 1.6};
        }}},
      {"fit.right_points",
       {{"fit.right_points=7"}, [](C c) { return c.fit.options.right_points == 7; }}},
      {"fit.left_points",
       {{"fit.left_points=4"}, [](C c) { return c.fit.options.left_points == 4; }}},
      {"fit.monte_carlo_realisations",
       {{"fit.monte_carlo_realisations=9"},
        [](C c) { return c.fit.options.monte_carlo_realisations == 9; }}},
      {"fit.monte_carlo_seed",
       {{"fit.monte_carlo_seed=42"}, [](C c) { return c.fit.options.monte_carlo_seed == 42; }}},
      {"render.backend", {{"render.backend=egl"}, [](C c) { return c.render.backend == "egl"; }}},
      {"phase.rule",
       {{"phase.rule=\"after_first_minute\""},
        [](C c) { return c.solver.phase_rule.start == sim::PhaseStart::kAfterFirstMinute; }}},
      {"profiles.files",
       {{"profiles.files=[\"a.csv\"]", "profiles.speeds_m_s=[9.0]"},
        [](C c) {
          return c.profiles.files.size() == 1 &&
                 c.profiles.files[0] == fs::absolute("a.csv").lexically_normal().string();
        }}},
      {"profiles.speeds_m_s",
       {{"profiles.files=[\"a.csv\", \"b.csv\"]", "profiles.speeds_m_s=[9.0, 12.5]"},
        [](C c) {
          return c.profiles.speeds_m_s == std::vector<double>{9.0, 12.5};
        }}},
      {"profiles.x_unit",
       {{"profiles.files=[]", "profiles.x_unit=mm"},
        [](C c) { return c.profiles.x_unit == "mm"; }}},
      {"profiles.z_unit",
       {{"profiles.files=[]", "profiles.z_unit=m"}, [](C c) { return c.profiles.z_unit == "m"; }}},
      {"profiles.periodic",
       {{"profiles.files=[]", "profiles.periodic=true"}, [](C c) { return c.profiles.periodic; }}},
      {"profiles.resample",
       {{"profiles.files=[]", "profiles.resample=true"}, [](C c) { return c.profiles.resample; }}},
      {"wavelength_selection.enabled",
       {{"wavelength_selection.enabled=false"},
        [](C c) { return !c.wavelength_selection.enabled; }}},
      {"wavelength_selection.length_m",
       {{"wavelength_selection.length_m=10.0"},
        [](C c) { return c.wavelength_selection.length_m == 10.0; }}},
      {"wavelength_selection.iso_class",
       {{"wavelength_selection.iso_class=C"},
        [](C c) { return c.wavelength_selection.iso_class == "C"; }}},
      {"wavelength_selection.n_min_cycles_per_m",
       {{"wavelength_selection.n_min_cycles_per_m=0.5"},
        [](C c) { return c.wavelength_selection.n_min_cycles_per_m == 0.5; }}},
      {"wavelength_selection.n_max_cycles_per_m",
       {{"wavelength_selection.n_max_cycles_per_m=3.0"},
        [](C c) { return c.wavelength_selection.n_max_cycles_per_m == 3.0; }}},
      {"wavelength_selection.seed",
       {{"wavelength_selection.seed=9"}, [](C c) { return c.wavelength_selection.seed == 9; }}},
      {"wavelength_selection.speeds_m_s",
       {{"wavelength_selection.speeds_m_s=[5.0, 15.0]"},
        [](C c) {
          return c.wavelength_selection.speeds_m_s == std::vector<double>{5, 15};
        }}},
      {"wavelength_selection.snapshots",
       {{"wavelength_selection.snapshots=4"},
        [](C c) { return c.wavelength_selection.snapshots == 4; }}},
      {"traffic.vehicles_per_day",
       {{"traffic.vehicles_per_day=50"},
        [](C c) { return c.traffic_clock.traffic.vehicles_per_day == 50; }}},
      {"traffic.axles_per_vehicle",
       {{"traffic.axles_per_vehicle=3"},
        [](C c) { return c.traffic_clock.traffic.axles_per_vehicle == 3; }}},
      {"traffic.patch_length_m",
       {{"traffic.patch_length_m=0.25"},
        [](C c) { return c.traffic_clock.traffic.patch_length_m == 0.25; }}},
      {"traffic.trigger_depth_m",
       {{"traffic.trigger_depth_m=0.05"},
        [](C c) { return c.traffic_clock.trigger_depth_m == 0.05; }}},
      {"stripes.enabled", {{"stripes.enabled=false"}, [](C c) { return !c.stripes.enabled; }}},
      {"stripes.speeds_m_s",
       {{"stripes.speeds_m_s=[9.0]"},
        [](C c) { return c.stripes.speeds_m_s == std::vector<double>{9}; }}},
      {"stripes.omega0s_rad_s",
       {{"stripes.omega0s_rad_s=[90.0, 110.0]"},
        [](C c) {
          return c.stripes.omega0s_rad_s == std::vector<double>{90, 110};
        }}},
      {"stripes.dampings_kg_s",
       {{"stripes.dampings_kg_s=[6e3]"},
        [](C c) { return c.stripes.dampings_kg_s == std::vector<double>{6e3}; }}},
      {"stripes.step", {{"stripes.step=0.05"}, [](C c) { return c.stripes.step == 0.05; }}},
      {"stripes.harmonics",
       {{"stripes.harmonics=4"}, [](C c) { return c.stripes.harmonics == 4; }}},
      {"sensitivity.enabled",
       {{"sensitivity.enabled=false"}, [](C c) { return !c.sensitivity.enabled; }}},
      {"sensitivity.amplitudes_m",
       {{"sensitivity.amplitudes_m=[0.002]"},
        [](C c) { return c.sensitivity.amplitudes_m == std::vector<double>{0.002}; }}},
      {"sensitivity.durations_s",
       {{"sensitivity.durations_s=[600.0, 1200.0]"},
        [](C c) {
          return c.sensitivity.durations_s == std::vector<double>{600, 1200};
        }}},
      {"onset.enabled", {{"onset.enabled=false"}, [](C c) { return !c.onset.enabled; }}},
      {"onset.wavelength_m",
       {{"onset.wavelength_m=0.8"}, [](C c) { return c.onset.wavelength_m == 0.8; }}},
      {"onset.speed_from_m_s",
       {{"onset.speed_from_m_s=3.0"}, [](C c) { return c.onset.speed_from_m_s == 3.0; }}},
      {"onset.speed_to_m_s",
       {{"onset.speed_to_m_s=20.0"}, [](C c) { return c.onset.speed_to_m_s == 20.0; }}},
      {"onset.speeds", {{"onset.speeds=16"}, [](C c) { return c.onset.speeds == 16; }}},
      {"onset.dampings", {{"onset.dampings=8"}, [](C c) { return c.onset.dampings == 8; }}},
      {"onset.refined_rows",
       {{"onset.refined_rows=2"}, [](C c) { return c.onset.refined_rows == 2; }}},
      {"onset.damping_ratio",
       {{"onset.damping_ratio=0.2"}, [](C c) { return c.onset.damping_ratio == 0.2; }}},
      {"contact.enabled", {{"contact.enabled=false"}, [](C c) { return !c.contact.enabled; }}},
      {"contact.wavelength_m",
       {{"contact.wavelength_m=1.5"}, [](C c) { return c.contact.wavelength_m == 1.5; }}},
      {"contact.duration_s",
       {{"contact.duration_s=120.0"}, [](C c) { return c.contact.duration_s == 120.0; }}},
      {"contact.cells", {{"contact.cells=32"}, [](C c) { return c.contact.cells == 32; }}},
      {"contact.outputs", {{"contact.outputs=30"}, [](C c) { return c.contact.outputs == 30; }}},
      {"contact.dampings", {{"contact.dampings=4"}, [](C c) { return c.contact.dampings == 4; }}},
  };
}

}  // namespace

TEST_CASE("config: every listed valid key is accepted", "[config]") {
  const std::map<std::string, KeyProbe> probes = key_probes();
  const wr::Config defaults = wr::load_config("", {});
  std::set<std::string> listed;
  for (const std::string& key : wr::valid_keys()) {
    INFO("key " << key);
    listed.insert(key);
    const auto probe = probes.find(key);
    REQUIRE(probe != probes.end());
    // The value probed must not be the default, or a key that does nothing would pass.
    CHECK_FALSE(probe->second.took_effect(defaults));
    wr::Config c;
    REQUIRE_NOTHROW(c = wr::load_config("", probe->second.overrides));
    CHECK(probe->second.took_effect(c));
    CHECK(c.sha256 != defaults.sha256);
  }
  // A probe for a key no longer listed is stale: the list is what the documentation shows.
  for (const auto& [key, probe] : probes) {
    INFO("probe " << key);
    CHECK(listed.count(key) == 1);
  }
}

TEST_CASE("config: the synthetic recipe's smooth-minimum width is in log10 c, and says so",
          "[config]") {
  // The width is of log10 c, not a time: the key was smooth_min_s, and is refused now.
  const std::string renamed =
      write_config("recipe_width.toml", "[synth]\nsmooth_min_width_log10c = 0.08\n");
  CHECK(wr::load_synth_recipe(renamed).smooth_min_width_log10c == 0.08);
  const std::string old = write_config("recipe_old_width.toml", "[synth]\nsmooth_min_s = 0.08\n");
  std::string error;
  try {
    wr::load_synth_recipe(old);
  } catch (const wr::ConfigError& e) {
    error = e.what();
  }
  CHECK(error == old +
                     ":2: synth.smooth_min_s is now synth.smooth_min_width_log10c (a width in "
                     "log10 c, not a time)");
}

TEST_CASE("config: a number beyond a double or an integer beyond 64 bits says so", "[config]") {
  const std::string file = write_config("range.toml", "[vehicle]\nmass_kg = 1e400\n");
  CHECK_THAT(error_of(file), Catch::StartsWith(file + ":2: ") &&
                                 Catch::Contains("below about 1.8e308, what a double holds"));
  const std::string seed =
      write_config("seed.toml", "[road]\ninitial = \"random\"\nseed = 18446744073709551615\n");
  CHECK_THAT(error_of(seed),
             Catch::StartsWith(seed + ":3: ") && Catch::Contains("within +-9223372036854775807"));
  // The same through --set: a number out of range, not "a string".
  for (const std::string& over :
       {std::string("vehicle.mass_kg=1e400"), std::string("vehicle.mass_kg=-1.5e309"),
        std::string("road.seed=18446744073709551615")}) {
    INFO(over);
    const std::string e = error_of("", {over});
    CHECK_THAT(
        e, Catch::StartsWith("--set " + over + ": VALUE ") && Catch::Contains("is out of range"));
    CHECK(e.find("string") == std::string::npos);
  }
  // Inside a table or an array VALUE too: out of range, not a hint about quoting strings.
  for (const std::string& over :
       {std::string("road={initial=\"random\", length_m=20.0, seed=18446744073709551615}"),
        std::string("case.fig9.snapshots_s=[0.0, 1e400]")}) {
    INFO(over);
    const std::string e = error_of("", {over});
    CHECK_THAT(e, Catch::StartsWith("--set " + over + ": VALUE is out of range: ") &&
                      (Catch::Contains("within +-9223372036854775807") ||
                       Catch::Contains("below about 1.8e308")));
    CHECK(e.find("string") == std::string::npos);
  }
  // In range, with TOML's digit separators: taken.
  CHECK(error_of("", {"vehicle.mass_kg=1_000.5"}).empty());
}
