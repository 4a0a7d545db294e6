// Faults the program must survive without losing or corrupting output: SIGKILL at any
// moment, an output directory that cannot be written (read-only, full, not a directory),
// configurations too large to run, and solver inputs at the edges of the model.
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include "catch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "config/config.h"
#include "reduced_report.h"
#include "run_washboard.h"
#include "sim/run_plan.h"
#include "sim/stability.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::slurp;
namespace fs = std::filesystem;

namespace {

using Outcome = washboard::testing::ArgvResult;
using washboard::testing::check_one_error_line;
using washboard::testing::with;

pid_t spawn(const std::vector<std::string>& args, const fs::path& err_file) {
  return washboard::testing::spawn_washboard(args, err_file);
}

int wait_status(pid_t pid) {
  return washboard::testing::wait_exit_status(pid);
}

Outcome run(const std::vector<std::string>& args) {
  return washboard::testing::run_washboard_argv(args);
}

// Waits for `pid` at most `bound_s`; past that it is killed (unless `kill` is false) and the
// wait counts as a hang (nullopt). A bound on hanging, not a measure of speed.
std::optional<int> wait_bounded(pid_t pid, double bound_s, bool kill = true) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound_s);
  while (std::chrono::steady_clock::now() < until) {
    int raw = 0;
    if (::waitpid(pid, &raw, WNOHANG) == pid) return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (kill) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  return std::nullopt;
}

// A command that must be refused before it starts (some would run for hours if started): it
// must end by itself within a bound generous for a loaded machine, or the wait fails
// (nullopt) and the process is killed. A guard against that hang, not a measure of speed:
// exit 2 with the refusal's message is what shows it did not start.
std::optional<Outcome> run_refused(const std::vector<std::string>& args, const fs::path& err) {
  constexpr double kBound_s = 120;
  const std::optional<int> status = wait_bounded(spawn(args, err), kBound_s);
  if (!status) return std::nullopt;
  return Outcome{*status, "", slurp(err), 0};
}

// A small sweep that takes about a second, so that random kill times cover its compute
// phase and its writes. 8 x 8 = 64 cells.
const std::vector<std::string> kSweepArgs = {
    "sweep",
    "--no-cache",
    "--jobs",
    "2",
    "--set",
    "sweep={method=\"quasi-static\", wavelength_m={from=0.4, to=2.0, count=8}, "
    "damping_kg_s={from=5e3, to=2e5, count=8, spacing=\"log\"}}"};
constexpr std::size_t kSweepCells = 64;

// Either file may be absent (no previous output); a present one must be whole.
void check_sweep_outputs(const fs::path& out, bool must_exist) {
  const fs::path csv = out / "phase.csv", json = out / "phase.json";
  if (must_exist) {
    REQUIRE(fs::exists(csv));
    REQUIRE(fs::exists(json));
  }
  if (fs::exists(csv)) {
    const std::string text = slurp(csv);
    CHECK(text.rfind("wavelength_m,damping_kg_s,phase,", 0) == 0);
    CHECK(count_lines(text) == kSweepCells + 1);
    CHECK(text.back() == '\n');
  }
  if (fs::exists(json)) {
    const nlohmann::json j = nlohmann::json::parse(slurp(json), nullptr, false);
    REQUIRE_FALSE(j.is_discarded());
    CHECK(j["cells"].size() == kSweepCells);
  }
}

// Commands whose outputs must survive SIGKILL. Adding a subcommand is one line here:
// its arguments (without --out) and a check of its complete outputs.
struct KilledCommand {
  std::string name;
  std::vector<std::string> args;
  std::function<void(const fs::path& out, bool must_exist)> check;
};
// A report small enough to be killed ten times in CI (tests/reduced_report.h), uncached.
const std::vector<std::string> kReportArgs =
    with(washboard::testing::small_report_argv(WASHBOARD_SOURCE_DIR "/samples/paper.toml"),
         {"--no-cache"});

// The report directory appears whole or not at all: the page, its summary and every
// figure the summary lists.
void check_report_outputs(const fs::path& out, bool must_exist) {
  if (must_exist) REQUIRE(fs::exists(out));
  if (!fs::exists(out)) return;
  REQUIRE(fs::exists(out / "index.html"));
  CHECK(slurp(out / "index.html").find("</html>") != std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"), nullptr, false);
  REQUIRE_FALSE(summary.is_discarded());
  CHECK(summary["figures"].size() >= 11);
  for (const auto& f : summary["figures"]) CHECK(fs::exists(out / f["file"].get<std::string>()));
}

const std::vector<KilledCommand> kKilledCommands = {
    {"sweep", kSweepArgs, check_sweep_outputs},
    {"report", kReportArgs, check_report_outputs},
};

// Restores the mount table whatever the test's outcome.
struct Unmount {
  fs::path at;
  bool mounted = false;
  ~Unmount() {
    if (mounted) ::umount2(at.c_str(), MNT_DETACH);
  }
};

// The number in every JSON value must be finite; nlohmann writes NaN and inf as null.
void check_all_finite(const nlohmann::json& j, const std::string& where) {
  if (j.is_null()) FAIL(where << " is null (a NaN or inf written as null)");
  if (j.is_number_float()) {
    INFO(where);
    CHECK(std::isfinite(j.get<double>()));
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      check_all_finite(j[i], where + "[" + std::to_string(i) + "]");
  }
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) check_all_finite(v, where + "." + k);
  }
}

}  // namespace

TEST_CASE("faults: SIGKILL at random moments leaves the previous whole output or none",
          "[faults][slow]") {
  std::mt19937 random(20240501);  // seeded: a failure is reproducible
  for (const KilledCommand& command : kKilledCommands) {
    INFO("washboard " << command.name);
    const fs::path dir = fresh_dir("faults-kill-" + command.name);
    const fs::path out = dir / "out", err = dir / "err";
    const std::vector<std::string> args = with(command.args, {"--out", out.string()});

    // The time of a whole run sets the range of kill times: up to 1.2x its duration, so
    // that kills land in the computation, in the writes, and (some) after the end.
    const Outcome whole = run(with(command.args, {"--out", (dir / "timing").string()}));
    REQUIRE(whole.status == 0);
    std::uniform_real_distribution<double> when(0.0, 1.2 * whole.seconds);

    int killed = 0;
    for (int round = 0; round < 10; ++round) {
      const double at = when(random);
      const pid_t pid = spawn(args, err);
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
      killed += ::kill(pid, SIGKILL) == 0;
      const int status = wait_status(pid);
      INFO("round " << round << ": killed after " << at << " s, status " << status);
      // Round 0 had no previous output: none or a whole one. Then one whole run, so that
      // every later kill has a previous output to lose.
      command.check(out, round > 0);
      if (round == 0) {
        REQUIRE(run(args).status == 0);
        command.check(out, true);
      }
    }
    CHECK(killed > 0);
    // What the killed writers left behind (temporary files and directories named by their
    // pid) is removed by the next run.
    REQUIRE(run(args).status == 0);
    for (const fs::path& d : {out, out.parent_path()}) {
      for (const auto& e : fs::directory_iterator(d)) {
        const std::string name = e.path().filename().string();
        INFO(name);
        CHECK(name.find(".tmp-") == std::string::npos);
        CHECK(name.find(".old-") == std::string::npos);
      }
    }
  }
}

TEST_CASE("faults: an output path under a regular file or in /proc gives one line and status 1",
          "[faults]") {
  const fs::path dir = fresh_dir("faults-notdir");
  const fs::path file = dir / "a-file";
  std::ofstream(file) << "not a directory\n";
  for (const std::string& out :
       {(file / "sub").string(), std::string("/proc/washboard-faults/out")}) {
    for (const auto& args :
         {std::vector<std::string>{"sim", "--case", "fig9", "--set", "solver.duration_s=10",
                                   "--set", "case.fig9.snapshots_s=[0.0, 10.0]"},
          kSweepArgs}) {
      const Outcome o = run(with(args, {"--out", out}));
      INFO(args[0] << " --out " << out);
      CHECK((o.status == 1 || o.status == 2));
      check_one_error_line(o);
      CHECK(o.err.find(out.substr(0, out.find("/sub"))) != std::string::npos);
    }
  }
  CHECK(slurp(file) == "not a directory\n");
}

TEST_CASE("faults: a read-only output directory gives one line, status 1, old output intact",
          "[faults]") {
  const fs::path dir = fresh_dir("faults-readonly");
  const fs::path out = dir / "out";
  REQUIRE(run(with(kSweepArgs, {"--out", out.string()})).status == 0);
  const std::string csv = slurp(out / "phase.csv"), json = slurp(out / "phase.json");

  Unmount guard{out};
  if (::geteuid() == 0) {
    // Root ignores permission bits: a read-only bind mount is what stops root's writes.
    if (::mount(out.c_str(), out.c_str(), nullptr, MS_BIND, nullptr) != 0) {
      WASHBOARD_SKIP("cannot bind-mount (no mount privilege): read-only case");
    }
    guard.mounted = true;
    if (::mount(nullptr, out.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0) {
      WASHBOARD_SKIP("cannot remount read-only: read-only case");
    }
  } else {
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const Outcome o = run(with(kSweepArgs, {"--out", out.string()}));
  if (!guard.mounted) fs::permissions(out, fs::perms::owner_all);
  CHECK(o.status == 1);
  check_one_error_line(o);
  CHECK(o.err.find(out.string()) != std::string::npos);
  CHECK(slurp(out / "phase.csv") == csv);
  CHECK(slurp(out / "phase.json") == json);
}

TEST_CASE("faults: a full disk gives one line, status 1, old output intact", "[faults]") {
  const fs::path dir = fresh_dir("faults-full");
  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  Unmount guard{disk};
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=256k") != 0) {
    WASHBOARD_SKIP("cannot mount a small tmpfs (needs root and mount privilege): full-disk case");
  }
  guard.mounted = true;
  const fs::path out = disk / "out";
  REQUIRE(run(with(kSweepArgs, {"--out", out.string()})).status == 0);
  const std::string csv = slurp(out / "phase.csv"), json = slurp(out / "phase.json");
  {
    // Fill what is left, to the last byte.
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  {
    std::ofstream filler(disk / "filler2", std::ios::binary);
    while (filler.put('x')) filler.flush();
  }
  for (const auto& args : {kSweepArgs, std::vector<std::string>{
                                           "sim", "--case", "fig9", "--set", "solver.duration_s=10",
                                           "--set", "case.fig9.snapshots_s=[0.0, 10.0]"}}) {
    INFO(args[0]);
    const Outcome o = run(with(args, {"--out", out.string()}));
    CHECK(o.status == 1);
    check_one_error_line(o);
    CHECK(o.err.find("No space left on device") != std::string::npos);
  }
  CHECK(slurp(out / "phase.csv") == csv);
  CHECK(slurp(out / "phase.json") == json);
  CHECK_FALSE(fs::exists(out / "fig9.json"));
}

TEST_CASE("faults: absurd sizes are refused up front with the estimate", "[faults][budget]") {
  const fs::path dir = fresh_dir("faults-budget");
  struct Absurd {
    std::vector<std::string> args;
    std::string estimate;  // what the message must state
  };
  const std::vector<Absurd> cases = {
      {{"sim", "--set", "solver.cells=10000000"}, "1e+07 grid cells"},
      {{"sim", "--set", "solver.duration_s=1e9"}, "steps"},
      {{"sim", "--set", "solver.method=\"quasi-static\"", "--set", "solver.cells=10000000"},
       "1e+07 grid cells"},
      {{"sim", "--set", "solver.method=\"quasi-static\"", "--set", "solver.duration_s=1e9"},
       "1e+09 s of road time"},
      {{"sim", "--set", "solver.outputs=1000000000"}, "1e+09 output samples"},
      {{"sweep", "--set", "sweep.wavelength_m={from=0.4, to=2.0, count=2000}", "--set",
        "sweep.damping_kg_s={from=5e3, to=2e5, count=2000}"},
       "4e+06 grid points"},
      {{"sweep", "--set", "sweep.method=\"maccormack\"", "--set", "solver.duration_s=1e6"},
       "cell updates"},
  };
  for (const Absurd& a : cases) {
    const fs::path out = dir / "out";
    const std::optional<Outcome> refused =
        run_refused(with(a.args, {"--out", out.string()}), dir / "err");
    REQUIRE(refused.has_value());  // refused, not started
    const Outcome& o = *refused;
    INFO(o.err);
    CHECK(o.status == 2);
    check_one_error_line(o);
    CHECK(o.err.find("would take an estimated ") != std::string::npos);
    CHECK(o.err.find(a.estimate) != std::string::npos);
    CHECK(o.err.find("refused before starting") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("faults: the paper's defaults pass the budget with a wide margin", "[faults][budget]") {
  namespace wr = washboard::app;
  for (const std::string& path :
       {std::string(), std::string(WASHBOARD_SOURCE_DIR "/samples/paper.toml")}) {
    const wr::Config c = wr::load_config(path, {});
    CHECK_NOTHROW(wr::check_sim_budget(c, {}));
    CHECK_NOTHROW(wr::check_sweep_budget(c));
    const auto e = washboard::sim::plan_run(c.vehicle, c.road, c.solver, c.cases.front());
    // 3600 s x 10 m/s x 104 cells / (0.5 x 1 m), plus one per output and snapshot time: the
    // grid rule gives lambda = 1 m 104 cells (64 per resonance wavelength 0.628 m).
    CHECK(e.cells == 104);
    CHECK(e.steps == 7488000 + 60 + 4);
    CHECK(e.steps * 25 < wr::BudgetLimits{}.max_steps);
    CHECK(e.cell_updates * 125 < wr::BudgetLimits{}.max_cell_updates);
  }
}

TEST_CASE("faults: the step estimate is the solver's step count", "[faults][budget]") {
  namespace wr = washboard::app;
  const fs::path dir = fresh_dir("faults-estimate");
  const std::vector<std::string> set = {"solver.duration_s=36", "case.fig9.snapshots_s=[0.0]",
                                        "case.fig9.wavelength_m=0.7", "solver.cells=48"};
  std::vector<std::string> args = {"sim", "--case", "fig9", "--out", dir.string()};
  for (const auto& s : set) args.insert(args.end(), {"--set", s});
  REQUIRE(run(args).status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "fig9.json"));
  const wr::Config c = wr::load_config("", set);
  const auto e = washboard::sim::plan_run(c.vehicle, c.road, c.solver, *c.find_case("fig9"));
  // An upper bound, tight to the output and snapshot times the solver lands on.
  const double steps = j["stats"]["steps"].get<double>();
  CHECK(steps <= e.steps);
  CHECK(steps >= e.steps - c.solver.outputs - 2);
  // The budget reads the plan the run marched: its grid, and its time from the plan's updates.
  CHECK(j["parameters"]["cells"].get<int>() == e.cells);
  CHECK(j["stats"]["cell_updates"].get<double>() == steps * e.cells);
  const std::map<std::string, double> cpu_s = wr::check_sim_budget(c, {"fig9"});
  REQUIRE(cpu_s.count("fig9") == 1);
  CHECK(cpu_s.at("fig9") == e.cell_updates * wr::kCellUpdate_s);
}

TEST_CASE("faults: solver inputs at the edges give finite results or one clear error",
          "[faults][edges]") {
  const fs::path dir = fresh_dir("faults-edges");
  // lambda = 2 pi v / w0: the wavelength whose passing frequency is the vehicle's own.
  const std::string resonance = "6.283185307179586e-1";
  struct Edge {
    std::string name;
    std::vector<std::string> args;
  };
  const std::vector<Edge> edges = {
      {"b = 0", {"--wavelength", "1", "--damping", "0"}},
      {"resonance", {"--wavelength", resonance, "--damping", "2e4"}},
      {"h0 = 0", {"--wavelength", "1", "--damping", "2e4", "--set", "road.initial_amplitude_m=0"}},
      {"h0 = 1 m",
       {"--wavelength", "1", "--damping", "2e4", "--set", "road.initial_amplitude_m=1"}},
  };
  for (const std::string method : {"maccormack", "quasi-static"}) {
    for (const Edge& edge : edges) {
      const fs::path out = dir / (method + "-" + std::to_string(&edge - edges.data()));
      std::vector<std::string> args = {"sim",
                                       "--out",
                                       out.string(),
                                       "--set",
                                       "solver.method=\"" + method + "\"",
                                       "--set",
                                       "solver.duration_s=600"};
      args.insert(args.end(), edge.args.begin(), edge.args.end());
      const Outcome o = run(args);
      INFO(method << ", " << edge.name << ": status " << o.status << ", " << o.err);
      if (method == "maccormack" && edge.name == "b = 0") {
        // Unstable at every Courant number (it blew up after 192 s): refused, saying why.
        CHECK(o.status == 2);
        check_one_error_line(o);
        CHECK(o.err.find("unstable at every solver.courant without damping") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
        continue;
      }
      REQUIRE((o.status == 0 || o.status == 1));
      if (o.status == 0) {
        const std::string text = slurp(out / "adhoc.json");
        CHECK(text.find("null") == std::string::npos);
        const nlohmann::json j = nlohmann::json::parse(text);
        check_all_finite(j, "adhoc.json");
      } else {
        check_one_error_line(o);
        CHECK(o.err.find(method) != std::string::npos);
        CHECK_FALSE(fs::exists(out / "adhoc.json"));
      }
    }
  }
}

namespace {

// Waits until the child's stderr holds `text`; false if it exited first or never said it.
bool wait_for_text(pid_t pid, const fs::path& err_file, const std::string& text, double limit_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < until) {
    if (slurp(err_file).find(text) != std::string::npos) return true;
    if (::kill(pid, 0) != 0) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Every file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  }
  return files;
}

// How long a stopped command may take to exit before it counts as hung: the commands poll
// their stop flag every few milliseconds of work; the bound is far beyond that, for a loaded
// 2-core machine and the sanitizer build (a hang guard, not a measure of speed).
constexpr double kStopBound_s = 30;

}  // namespace

TEST_CASE("faults: SIGTERM or SIGINT stops sim and sweep with 130, the old output intact",
          "[faults][interrupt]") {
  const fs::path dir = fresh_dir("faults-interrupt");
  const fs::path out = dir / "out", err = dir / "err";
  struct Long {
    std::string what;
    std::vector<std::string> args;
  };
  // Each would run for a minute or more (the quasi-static one an estimated 77 s: its 3600 s
  // on 2^20 cells, about 11 min, is refused up front); the sims say so in a note line first.
  const std::vector<Long> runs = {
      {"maccormack", {"sim", "--case", "fig9", "--set", "solver.duration_s=36000"}},
      {"heun-central",
       {"sim", "--case", "fig9", "--set", "solver.method=\"heun-central\"", "--set",
        "solver.cells=262144", "--set", "solver.duration_s=0.05", "--set",
        "case.fig9.snapshots_s=[0.0]"}},
      {"quasi-static",
       {"sim", "--case", "fig9", "--set", "solver.method=\"quasi-static\"", "--set",
        "solver.cells=1048576", "--set", "solver.duration_s=60", "--set",
        "case.fig9.snapshots_s=[]"}},
      {"sweep", with(kSweepArgs, {"--set", "solver.cells=8192"})},
  };
  REQUIRE(run({"sim", "--case", "fig9", "--set", "solver.duration_s=10", "--set",
               "case.fig9.snapshots_s=[0.0, 10.0]", "--out", out.string()})
              .status == 0);
  REQUIRE(run(with(kSweepArgs, {"--out", out.string()})).status == 0);
  const auto before = tree(out);
  int signal_number = SIGTERM;
  for (const Long& r : runs) {
    INFO(r.what << ", signal " << signal_number);
    const pid_t pid = spawn(with(r.args, {"--out", out.string()}), err);
    // Well into the run: 700 ms after it catches the signals (its start alone takes over a
    // second on a loaded machine, and a signal before the handlers ends any program).
    const bool catching = washboard::testing::wait_until_catching_stop_signals(pid, kStopBound_s);
    if (catching) std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ::kill(pid, signal_number);
    const std::optional<int> status = wait_bounded(pid, kStopBound_s);
    REQUIRE(catching);
    REQUIRE(status.has_value());  // no hang
    CHECK(*status == 130);
    const std::string error = washboard::testing::without_notes(slurp(err));
    CHECK((error != slurp(err)) == (r.what != "sweep"));
    check_one_error_line({*status, "", error, 0});
    CHECK(error.find("interrupted") != std::string::npos);
    CHECK(tree(out) == before);
    signal_number = signal_number == SIGTERM ? SIGINT : SIGTERM;
  }
}

TEST_CASE("faults: SIGTERM or SIGINT in any stage of the report gives 130, the old report intact",
          "[faults][interrupt][slow]") {
  const fs::path dir = fresh_dir("faults-interrupt-report");
  const fs::path out = dir / "out", err = dir / "err";
  // The small report (tests/reduced_report.h), uncached, without --quiet: its stage lines say
  // when to send the signal. Each of the three stages lasts a few tenths of a second; the
  // signal follows its line by the 5 ms poll, and the check below that the next stage never
  // began holds it to the stage named. (The paper's report took 310 s for this test on a
  // loaded CI machine, and was starved of the 120 s the stage line may take.)
  std::vector<std::string> args =
      washboard::testing::small_report_argv(WASHBOARD_SOURCE_DIR "/samples/paper.toml");
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  args = with(args, {"--no-cache", "--jobs", "2", "--out", out.string()});
  REQUIRE(run(args).status == 0);
  const auto before = tree(out);
  int signal_number = SIGINT;
  const std::vector<std::pair<std::string, std::string>> stages = {
      {"cases", "sweeps"}, {"sweeps", "wavelength selection"}, {"figures and page", ""}};
  for (const auto& [stage, next] : stages) {
    INFO("stage " << stage << ", signal " << signal_number);
    const pid_t pid = spawn(args, err);
    // A hang guard only (the small report reaches its last stage in about 2 s).
    const bool reached = wait_for_text(pid, err, "washboard: " + stage + " ...", 120);
    REQUIRE(reached);
    ::kill(pid, signal_number);
    const std::optional<int> status = wait_bounded(pid, kStopBound_s);
    REQUIRE(status.has_value());  // no hang
    INFO(slurp(err));
    CHECK(*status == 130);
    if (!next.empty()) CHECK(slurp(err).find("washboard: " + next + " ...") == std::string::npos);
    CHECK(slurp(err).find("washboard: error: interrupted") != std::string::npos);
    CHECK(tree(out) == before);
    signal_number = signal_number == SIGTERM ? SIGINT : SIGTERM;
  }
}

TEST_CASE("faults: a stiff softness law runs or ends in bounded time with one line naming the case",
          "[faults][budget][stiff]") {
  struct Variant {
    std::string method, cells;
    int status;
    std::vector<std::string> says;  // the case, the scheme, the time reached, the step, why
  };
  const std::vector<Variant> variants = {
      // Handed over to the implicit integrator: runs the hour (about 7000 steps).
      {"quasi-static", "64", 0, {}},
      // No implicit integrator on finer grids: the collapse of the explicit step is the end.
      {"quasi-static",
       "128",
       1,
       {"case \"fig10\" (quasi-static)", "stopped at t = ", "step size", "collapsed", "stiff"}},
      {"maccormack",
       "64",
       1,
       {"case \"fig10\" (maccormack)", "unstable at t = ", "(step ", "values beyond"}},
  };
  for (const Variant& v : variants) {
    INFO(v.method << " on " << v.cells << " cells");
    const fs::path dir = fresh_dir("faults-stiff");
    const fs::path err = dir / "err";
    // The law of the issue: c grows by 10^1.084 per mm of height, 10^4.8 at the crest.
    const std::vector<std::string> args = {"sim",
                                           "--case",
                                           "fig10",
                                           "--out",
                                           (dir / "out").string(),
                                           "--set",
                                           "solver.method=\"" + v.method + "\"",
                                           "--set",
                                           "solver.cells=" + v.cells,
                                           "--set",
                                           "solver.grid=\"per-wavelength\"",
                                           "--set",
                                           "softness.source=\"custom\"",
                                           "--set",
                                           "softness.alpha_per_mm=1.084",
                                           "--set",
                                           "softness.beta_per_mm=1.277",
                                           "--set",
                                           "softness.gamma_a=-6.078",
                                           "--set",
                                           "softness.gamma_b=-5.223"};
    const pid_t pid = spawn(args, err);
    const std::optional<int> status = wait_bounded(pid, 120);
    REQUIRE(status.has_value());  // before the budget, this ran without end
    const Outcome o{*status, "", slurp(err), 0};
    INFO(o.err);
    CHECK(o.status == v.status);
    if (v.status == 0) {
      const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "fig10.json"));
      check_all_finite(j, "fig10.json");
      CHECK(j["phase"] == "flattened");
      continue;
    }
    check_one_error_line(o);
    for (const std::string& part : v.says) CHECK(o.err.find(part) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

TEST_CASE("faults: a Courant number above maccormack's stability limit is refused, saying why",
          "[faults][courant]") {
  const fs::path dir = fresh_dir("faults-courant");
  namespace wr = washboard::app;
  const wr::Config c = wr::load_config("", {});
  // Measured (1 h runs): fig9 stable at 0.84, blows up at 0.845; fig10 at 0.93 and 0.94.
  CHECK(washboard::sim::maccormack_courant_limit(c.vehicle, 64, 1.0, 2e4) ==
        Approx(0.8426).margin(5e-4));
  CHECK(washboard::sim::maccormack_courant_limit(c.vehicle, 64, 1.0, 1e5) ==
        Approx(0.9350).margin(5e-4));
  struct Refused {
    std::vector<std::string> args;
    std::string says;
  };
  // On the paper's grid, where the limits above were measured.
  const std::string paper_grid = "solver.grid=\"per-wavelength\"";
  const std::vector<Refused> cases = {
      {{"sim", "--case", "fig9", "--set", "solver.courant=0.845", "--set", paper_grid},
       "case \"fig9\" (maccormack): solver.courant = 0.845 is above the scheme's stability "
       "limit 0.842"},
      {{"sim", "--set", "solver.courant=1", "--set", paper_grid}, "stability limit 0.842"},
      {{"sweep", "--set", "sweep.method=\"maccormack\"", "--set", "solver.courant=0.7", "--set",
        paper_grid},
       "the sweep (maccormack) at its least damped, coarsest point: solver.courant = 0.7"},
  };
  for (const Refused& r : cases) {
    const std::optional<Outcome> refused =
        run_refused(with(r.args, {"--out", (dir / "out").string()}), dir / "err");
    REQUIRE(refused.has_value());  // refused, not started
    const Outcome& o = *refused;
    INFO(o.err);
    CHECK(o.status == 2);
    check_one_error_line(o);
    CHECK(o.err.find(r.says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  // Below the limit the same case runs; the step-count hint offers only a stable raise.
  CHECK(run({"sim", "--case", "fig9", "--set", "solver.courant=0.84", "--set", paper_grid, "--set",
             "solver.duration_s=60", "--set", "case.fig9.snapshots_s=[0.0]", "--out",
             (dir / "ok").string()})
            .status == 0);
  const Outcome hint = run({"sim", "--set", "solver.duration_s=1e6", "--set", paper_grid, "--out",
                            (dir / "out").string()});
  CHECK(hint.err.find("raise solver.courant (up to 0.842, its stability limit here)") !=
        std::string::npos);
  const Outcome at_limit =
      run({"sim", "--case", "fig9", "--set", "solver.courant=0.84", "--set", paper_grid, "--set",
           "solver.duration_s=1e6", "--out", (dir / "out").string()});
  CHECK(at_limit.status == 2);
  CHECK(at_limit.err.find("raise solver.courant") == std::string::npos);
}

TEST_CASE("faults: snapshot times out of order or repeated are refused", "[faults][snapshots]") {
  const fs::path dir = fresh_dir("faults-snapshots");
  for (const std::string times : {"[0.0, 1800.0, 600.0]", "[0.0, 600.0, 600.0]"}) {
    for (const std::string command : {"sim", "report"}) {
      const Outcome o = run(
          {command, "--set", "case.fig9.snapshots_s=" + times, "--out", (dir / "out").string()});
      INFO(command << " " << times << ": " << o.err);
      CHECK(o.status == 2);
      check_one_error_line(o);
      CHECK(o.err.find("case \"fig9\": snapshots_s must increase strictly, but 600 s follows ") !=
            std::string::npos);
      CHECK_FALSE(fs::exists(dir / "out"));
    }
  }
}

TEST_CASE("faults: a second SIGTERM ends a command that has not stopped yet, output intact",
          "[faults][interrupt]") {
  const fs::path dir = fresh_dir("faults-interrupt-twice");
  const fs::path out = dir / "out", err = dir / "err";
  const std::string data = WASHBOARD_SOURCE_DIR "/samples/consolidation_synthetic.csv";
  REQUIRE(run({"fit", "--data", data, "--out", out.string()}).status == 0);
  const auto before = tree(out);
  // 10^5 Monte-Carlo re-fits: minutes of work in one loop.
  const pid_t pid = spawn({"fit", "--data", data, "--set", "fit.monte_carlo_realisations=100000",
                           "--out", out.string()},
                          err);
  // 700 ms after it catches the signal: one before its handlers would end it as -1 too, and
  // the first signal would not be tested.
  if (!washboard::testing::wait_until_catching_stop_signals(pid, kStopBound_s)) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL("it ended or did not catch SIGINT and SIGTERM within 30 s");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(pid, SIGTERM);
  // Where the loop polls the flag the first signal is enough (130); where it does not, the
  // second ends the process as SIGTERM would without a handler.
  std::optional<int> status = wait_bounded(pid, 1.0, false);
  if (!status) {
    ::kill(pid, SIGTERM);
    status = wait_bounded(pid, kStopBound_s);
  }
  REQUIRE(status.has_value());  // no hang
  INFO(slurp(err));
  CHECK((*status == 130 || *status == -1));
  CHECK(tree(out) == before);
}
