// One table of every subcommand against every hostile --out and against an interrupt, so that
// a command added later cannot skip the rules the others keep (docs/architecture.md §9, §10):
// the table must name every subcommand `washboard --help` lists, or the first test fails.
//
// Each command writes either a directory it replaces whole (report, compare), files of names
// it chooses into a directory that may hold anything else (sim, sweep, fit, profile), or the
// one file it is given (synth). What each hostile --out must give follows from that kind.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "catch.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "reduced_report.h"
#include "render/image.h"
#include "run_washboard.h"

namespace fs = std::filesystem;
using washboard::testing::fresh_dir;
using washboard::testing::slurp;
using washboard::testing::with;
using Outcome = washboard::testing::ArgvResult;

namespace {

enum class Kind {
  kWholeDirectory,  // report, compare: --out replaced whole, only if it is theirs
  kChosenNames,     // sim, sweep, fit, profile: their own names inside --out
  kNamedFile,       // synth: --out is the file
};

// The inputs every command reads, made once per test process.
struct Inputs {
  fs::path dir;           // the inputs' directory
  fs::path config, data;  // paper.toml, the consolidation CSV
  fs::path recipe, road;  // synthetic.toml, a road profile
  fs::path reports;       // holds a/ and b/, two copies of one small report
};

std::string fast_sim_case() {
  return "case.fig9.snapshots_s=[0.0, 10.0]";
}

void write_road_profile(const fs::path& path, int points) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f);
  std::fprintf(f, "x_m,z_mm\n");
  for (int i = 0; i < points; ++i) {
    const double x = 0.01 * i;
    std::fprintf(f, "%.4f,%.6f\n", x, 2.0 * std::sin(2 * M_PI * x / 0.8) + 0.3 * std::sin(7.1 * x));
  }
  std::fclose(f);
}

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    const fs::path root = fresh_dir("every-command-inputs-" + std::to_string(::getpid()));
    i.dir = root / "inputs";
    fs::create_directories(i.dir);
    i.config = i.dir / "paper.toml";
    i.data = i.dir / "consolidation_synthetic.csv";
    i.recipe = i.dir / "synthetic.toml";
    i.road = i.dir / "road.csv";
    fs::copy_file(WASHBOARD_SOURCE_DIR "/samples/paper.toml", i.config);
    fs::copy_file(WASHBOARD_SOURCE_DIR "/samples/consolidation_synthetic.csv", i.data);
    fs::copy_file(WASHBOARD_SOURCE_DIR "/samples/synthetic.toml", i.recipe);
    write_road_profile(i.road, 2000);
    i.reports = root / "reports";
    const Outcome r = washboard::testing::run_washboard_argv(
        with(washboard::testing::small_report_argv(i.config.string()),
             {"--out", (i.reports / "a").string()}));
    INFO(r.err);
    REQUIRE(r.status == 0);
    fs::copy(i.reports / "a", i.reports / "b", fs::copy_options::recursive);
    return i;
  }();
  return in;
}

struct Command {
  std::string name;
  Kind kind;
  // The arguments with --out `out` (for synth: the file).
  std::function<std::vector<std::string>(const std::string& out)> args;
  fs::path input;           // one file or directory it reads, for the "--out is an input" rows
  std::string output_name;  // kChosenNames: one file it writes into --out
  // The same command made to run for minutes, for the interrupt row (setup may write files).
  std::function<std::vector<std::string>(const std::string& out, const fs::path& work)> slow;
};

std::vector<Command> commands() {
  const Inputs& in = inputs();
  const std::string config = in.config.string();
  return {
      {"report", Kind::kWholeDirectory,
       [=](const std::string& out) {
         return with(washboard::testing::small_report_argv(config), {"--no-cache", "--out", out});
       },
       in.config, "",
       [=](const std::string& out, const fs::path&) {
         return std::vector<std::string>{"report", "--quiet", "--no-cache", "--config",
                                         config,   "--out",   out};
       }},
      {"sim", Kind::kChosenNames,
       [=](const std::string& out) {
         return std::vector<std::string>{
             "sim",   "--config",      config,  "--case", "fig9", "--set", "solver.duration_s=10",
             "--set", fast_sim_case(), "--out", out};
       },
       in.config, "fig9.json",
       [=](const std::string& out, const fs::path&) {
         return std::vector<std::string>{
             "sim",   "--config", config, "--case", "fig9", "--set", "solver.duration_s=36000",
             "--out", out};
       }},
      {"sweep", Kind::kChosenNames,
       [=](const std::string& out) {
         return std::vector<std::string>{
             "sweep",
             "--config",
             config,
             "--no-cache",
             "--set",
             "sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=1.5, count=2}, "
             "damping_kg_s={from=1e4, to=1e5, count=2, spacing=\"log\"}}",
             "--out",
             out};
       },
       in.config, "phase.csv",
       [=](const std::string& out, const fs::path&) {
         return std::vector<std::string>{
             "sweep",
             "--config",
             config,
             "--no-cache",
             "--set",
             "solver.cells=8192",
             "--set",
             "sweep={method=\"quasi-static\", wavelength_m={from=0.4, to=2.0, count=8}, "
             "damping_kg_s={from=5e3, to=2e5, count=8, spacing=\"log\"}}",
             "--out",
             out};
       }},
      {"fit", Kind::kChosenNames,
       [=](const std::string& out) {
         return std::vector<std::string>{
             "fit",   "--data", in.data.string(), "--set", "fit.monte_carlo_realisations=0",
             "--out", out};
       },
       in.data, "fit.json",
       [=](const std::string& out, const fs::path&) {
         return std::vector<std::string>{
             "fit",   "--data", in.data.string(), "--set", "fit.monte_carlo_realisations=100000",
             "--out", out};
       }},
      {"synth", Kind::kNamedFile,
       [=](const std::string& out) {
         return std::vector<std::string>{"synth", "--config", in.recipe.string(), "--out", out};
       },
       in.recipe, "",
       [=](const std::string& out, const fs::path& work) {
         // A recipe of 200 000 loads: minutes of truth curves.
         std::string masses;
         for (int i = 0; i < 200000; ++i)
           masses += (i ? ", " : "") + std::to_string(0.4 + i * 1e-5);
         std::string recipe = slurp(in.recipe);
         const auto at = recipe.find("masses_kg = [");
         recipe.replace(at, recipe.find(']', at) - at + 1, "masses_kg = [" + masses + "]");
         std::ofstream(work / "many.toml") << recipe;
         return std::vector<std::string>{"synth", "--config", (work / "many.toml").string(),
                                         "--out", out};
       }},
      {"profile", Kind::kChosenNames,
       [=](const std::string& out) {
         return std::vector<std::string>{"profile", "--data", in.road.string(), "--out", out};
       },
       in.road, "profile.json",
       [=](const std::string& out, const fs::path& work) {
         write_road_profile(work / "long.csv", 3'000'000);
         return std::vector<std::string>{"profile", "--data", (work / "long.csv").string(), "--out",
                                         out};
       }},
      {"compare", Kind::kWholeDirectory,
       [=](const std::string& out) {
         return std::vector<std::string>{"compare", (in.reports / "a").string(),
                                         (in.reports / "b").string(), "--out", out};
       },
       in.reports / "a", "",
       [=](const std::string& out, const fs::path& work) {
         // Two reports whose every figure is a 4000 x 4000 picture, all pixels changed.
         for (const char* name : {"big-a", "big-b"})
           fs::copy(in.reports / "a", work / name, fs::copy_options::recursive);
         washboard::render::Image a(4000, 4000), b(4000, 4000);
         for (std::size_t i = 0; i < b.rgba.size(); i += 4)
           b.rgba[i] = static_cast<std::uint8_t>(i);
         const std::string pa = a.png_bytes("a"), pb = b.png_bytes("b");
         for (const auto& e : fs::directory_iterator(work / "big-a" / "figures")) {
           std::ofstream(e.path(), std::ios::binary) << pa;
           std::ofstream(work / "big-b" / "figures" / e.path().filename(), std::ios::binary) << pb;
         }
         return std::vector<std::string>{"compare", (work / "big-a").string(),
                                         (work / "big-b").string(), "--out", out};
       }},
  };
}

// Every entry below `dir` (links not followed) with its type and bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> entries;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().lexically_relative(dir).string();
    const fs::file_status s = e.symlink_status();
    if (fs::is_symlink(s))
      entries[name] = "link " + fs::read_symlink(e.path()).string();
    else if (fs::is_regular_file(s))
      entries[name] = "file " + slurp(e.path());
    else
      entries[name] = "type " + std::to_string(static_cast<int>(s.type()));
  }
  return entries;
}

// The entries of `before` are all still there, unchanged (new ones may have been added).
bool kept(const std::map<std::string, std::string>& before, const fs::path& dir) {
  const auto now = snapshot(dir);
  for (const auto& [name, what] : before) {
    const auto it = now.find(name);
    if (it == now.end() || it->second != what) {
      UNSCOPED_INFO("changed or gone: " << name);
      return false;
    }
  }
  return true;
}

// A directory of a user's own files.
fs::path user_files(const fs::path& at) {
  fs::create_directories(at / "src");
  std::ofstream(at / "thesis.tex") << "\\section{Results}\n";
  std::ofstream(at / "src" / "a.c") << "int main(void) { return 0; }\n";
  return at;
}

// Runs `args` in `cwd` with a bound on how long it may take (a hang guard, not a measure of
// speed: a FIFO opened for writing with no reader would block forever).
Outcome run_bounded(const std::vector<std::string>& args, const fs::path& cwd = {}) {
  const fs::path io = fresh_dir("every-command-io-" + std::to_string(::getpid()));
  const pid_t pid = washboard::testing::spawn_washboard(args, io / "err", io / "out", cwd);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  Outcome o;
  while (std::chrono::steady_clock::now() < until) {
    int raw = 0;
    if (::waitpid(pid, &raw, WNOHANG) == pid) {
      o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      o.err = slurp(io / "err");
      o.out = slurp(io / "out");
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  o.status = -2;  // hung
  o.err = slurp(io / "err");
  return o;
}

void check_refused(const Outcome& o) {
  INFO(o.err);
  CHECK(o.status == 2);
  washboard::testing::check_one_error_line(o);
}

// The --out given for a command whose --out names a directory, or a file in it (synth).
std::string out_in(const Command& c, const fs::path& dir) {
  return c.kind == Kind::kNamedFile ? (dir / "data.csv").string() : dir.string();
}

}  // namespace

TEST_CASE("every command: the table names every subcommand", "[safety][every]") {
  const Outcome help = washboard::testing::run_washboard_argv({"--help"});
  REQUIRE(help.status == 0);
  std::set<std::string> listed;
  std::istringstream lines(help.out);
  bool in_subcommands = false;
  for (std::string line; std::getline(lines, line);) {
    // "Subcommands:" before CLI11 2.5, "SUBCOMMANDS:" (and a trailing space) from 2.5 on.
    const std::string heading = line.substr(0, line.find_last_not_of(' ') + 1);
    if (heading == "Subcommands:" || heading == "SUBCOMMANDS:") {
      in_subcommands = true;
    } else if (in_subcommands && line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') {
      listed.insert(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  std::set<std::string> tabled;
  for (const Command& c : commands()) tabled.insert(c.name);
  CHECK(listed.size() >= 7);
  CHECK(listed == tabled);
}

TEST_CASE("every command: hostile --out is refused or leaves the user's files intact",
          "[safety][every][slow]") {
  for (const Command& c : commands()) {
    const fs::path work = fresh_dir("every-command-" + c.name);
    const bool whole = c.kind == Kind::kWholeDirectory;
    SECTION(c.name) {
      {
        INFO(c.name << ": --out a directory of the user's files");
        const fs::path user = user_files(work / "user");
        const auto before = snapshot(user);
        const Outcome o = run_bounded(c.args(out_in(c, user)));
        if (whole) {
          check_refused(o);
          CHECK(snapshot(user) == before);
        } else {
          INFO(o.err);
          CHECK(o.status == 0);
          CHECK(kept(before, user));
        }
      }
      {
        INFO(c.name << ": --out . in a directory of the user's files");
        const fs::path user = user_files(work / "dot");
        const auto before = snapshot(user);
        const Outcome o =
            run_bounded(c.args(c.kind == Kind::kNamedFile ? "./data.csv" : "."), user);
        if (whole) {
          check_refused(o);
          CHECK(snapshot(user) == before);
        } else {
          INFO(o.err);
          CHECK(o.status == 0);
          CHECK(kept(before, user));
        }
      }
      {
        INFO(c.name << ": --out is its input");
        const auto before = snapshot(c.input.parent_path());
        check_refused(run_bounded(c.args(c.input.string())));
        CHECK(snapshot(c.input.parent_path()) == before);
      }
      if (whole) {
        INFO(c.name << ": --out holds its input");
        const auto before = snapshot(c.input.parent_path());
        const Outcome o = run_bounded(c.args(c.input.parent_path().string()));
        check_refused(o);
        CHECK(o.err.find("the input") != std::string::npos);
        CHECK(snapshot(c.input.parent_path()) == before);
      }
      {
        INFO(c.name << ": --out /");
        std::set<std::string> root_before;
        for (const auto& e : fs::directory_iterator("/")) root_before.insert(e.path().string());
        check_refused(run_bounded(c.args("/")));
        std::set<std::string> root_after;
        for (const auto& e : fs::directory_iterator("/")) root_after.insert(e.path().string());
        CHECK(root_after == root_before);
      }
      {
        INFO(c.name << ": --out a symbolic link to nothing");
        fs::create_directory_symlink(work / "nowhere", work / "dangling");
        const std::string out = c.kind == Kind::kNamedFile ? (work / "dangling").string()
                                                           : (work / "dangling").string();
        check_refused(run_bounded(c.args(out)));
        CHECK(fs::is_symlink(work / "dangling"));
        CHECK_FALSE(fs::exists(work / "nowhere"));
      }
      {
        INFO(c.name << ": a forged marker or ledger");
        const fs::path user = user_files(work / "forged");
        if (whole) {
          const std::string marker =
              c.name == "report" ? ".washboard-report" : ".washboard-compare";
          const std::string line = c.name == "report" ? "washboard report directory, format 2"
                                                      : "washboard compare directory, format 1";
          std::ofstream(user / marker) << line << "\n"
                                       << std::string(64, 'a') << " 19 thesis.tex\n"
                                       << std::string(64, 'b') << " 29 src/a.c\n";
        } else {
          const fs::path file =
              c.kind == Kind::kNamedFile ? user / "data.csv" : user / c.output_name;
          std::ofstream(file) << "the user's own " << c.output_name << "\n";
          std::ofstream(user / ".washboard-outputs")
              << "washboard outputs, format 1\n"
              << std::string(64, 'c') << " " << fs::file_size(file) << " "
              << file.filename().string() << "\n";
        }
        const auto before = snapshot(user);
        check_refused(run_bounded(c.args(out_in(c, user))));
        CHECK(snapshot(user) == before);
      }
      if (c.kind != Kind::kNamedFile) {
        INFO(c.name << ": a FIFO at one of its names");
        const fs::path dir = work / "fifo";
        fs::create_directories(dir);
        const std::string name = whole ? "index.html" : c.output_name;
        REQUIRE(::mkfifo((dir / name).c_str(), 0600) == 0);
        const Outcome o = run_bounded(c.args(dir.string()));
        check_refused(o);
        CHECK(fs::is_fifo(dir / name));
      }
    }
  }
}

TEST_CASE("every command: SIGINT or SIGTERM gives 130, the previous output intact",
          "[safety][every][interrupt][slow]") {
  int signal_number = SIGINT;
  for (const Command& c : commands()) {
    SECTION(c.name) {
      const fs::path work = fresh_dir("every-command-signal-" + c.name);
      const std::string out = out_in(c, work / "out");
      const Outcome first = run_bounded(c.args(out));
      INFO(first.err);
      REQUIRE(first.status == 0);
      const fs::path watched = c.kind == Kind::kNamedFile ? work / "out" : fs::path(out);
      const auto before = snapshot(watched);
      const std::vector<std::string> slow = c.slow(out, work);
      const pid_t pid = washboard::testing::spawn_washboard(slow, work / "err");
      // From when it catches the signals (a signal before that ends any program; its start
      // takes over a second on a loaded machine), and early, so that the fastest of them
      // (profile reads and analyses 3 million points in about a second on an idle machine)
      // is still running.
      const bool catching = washboard::testing::wait_until_catching_stop_signals(pid, 30);
      if (catching) std::this_thread::sleep_for(std::chrono::milliseconds(300));
      ::kill(pid, signal_number);
      // A hang guard for a loaded machine, not a measure of speed.
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      int raw = 0;
      bool ended = false;
      while (!ended && std::chrono::steady_clock::now() < until) {
        ended = ::waitpid(pid, &raw, WNOHANG) == pid;
        if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!ended) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
      }
      const std::string err = slurp(work / "err");
      INFO(c.name << ", signal " << signal_number << ": " << err);
      REQUIRE(catching);
      REQUIRE(ended);
      CHECK(WIFEXITED(raw));
      CHECK(WEXITSTATUS(raw) == 130);
      // Before the error, sim's slow run has its one-line note of its estimated time.
      const std::string error = washboard::testing::without_notes(err);
      CHECK((error != err) == (c.name == "sim"));
      washboard::testing::check_one_error_line({130, "", error, 0});
      CHECK(err.find("interrupted") != std::string::npos);
      CHECK(snapshot(watched) == before);
    }
    signal_number = signal_number == SIGINT ? SIGTERM : SIGINT;
  }
}

TEST_CASE(
    "every command: compare ends within a second of its CPU time after SIGTERM at any stage of "
    "its figures",
    "[safety][every][interrupt][slow]") {
  // Its figures 4000 x 4000, every pixel changed: decoding, hashing, differencing and
  // writing the difference pictures each take long enough to be caught in. Each loop looks
  // at the stop flag per 64 rows, 4 MiB or 8 KiB read (render/image.cpp): 0.22 to 0.56 s
  // at load 20 on 2 cores for 5000 x 5000 figures (1.1 to 3.8 s before).
  // The delays count from when it catches the signal (its start alone takes over a second on
  // a loaded machine), and the latency is the CPU time it spends after the signal: what the
  // program decides, where the wall time also holds the time other processes had the cores
  // (2.1 s at nice 15 on a loaded host for 0.2-0.6 s of work). The wall time has a hang guard.
  const auto cpu_s = [](const struct rusage& u) {
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  for (const Command& c : commands()) {
    if (c.name != "compare") continue;
    const fs::path work = fresh_dir("every-command-compare-latency");
    const std::vector<std::string> slow = c.slow((work / "out").string(), work);
    for (int delay_ms : {400, 1200, 2500}) {
      INFO("SIGTERM " << delay_ms << " ms after it catches it");
      const pid_t pid = washboard::testing::spawn_washboard(slow, work / "err");
      const bool catching = washboard::testing::wait_until_catching_stop_signals(pid, 30);
      if (catching) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      const std::optional<double> cpu_before_s = washboard::testing::cpu_seconds(pid);
      const auto sent = std::chrono::steady_clock::now();
      ::kill(pid, SIGTERM);
      int raw = 0;
      struct rusage usage {};
      bool ended = false;
      const auto until = sent + std::chrono::seconds(30);  // a hang guard
      while (!ended && std::chrono::steady_clock::now() < until) {
        ended = ::wait4(pid, &raw, WNOHANG, &usage) == pid;
        if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      if (!ended) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
      }
      const double after_s = cpu_s(usage) - cpu_before_s.value_or(0.0);
      const std::string err = slurp(work / "err");
      INFO(err << "after the signal: " << after_s << " s of CPU, " << wall_s << " s of wall time");
      REQUIRE(catching);
      REQUIRE(cpu_before_s.has_value());
      REQUIRE(ended);
      CHECK(WIFEXITED(raw));
      if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0) continue;  // finished before the signal
      CHECK(WEXITSTATUS(raw) == 130);
      CHECK(after_s >= 0.0);
      CHECK(after_s < 1.0);
      CHECK_FALSE(fs::exists(work / "out"));
    }
  }
}
