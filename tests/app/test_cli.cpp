#include "catch.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
namespace fs = std::filesystem;

TEST_CASE("cli: --version and --help", "[cli]") {
  const auto version = run_washboard("--version");
  CHECK(version.status == 0);
  CHECK(version.out.rfind("washboard ", 0) == 0);
  const auto help = run_washboard("--help");
  CHECK(help.status == 0);
  CHECK(help.out.find("sim") != std::string::npos);
  const auto sim_help = run_washboard("sim --help");
  CHECK(sim_help.status == 0);
  CHECK(sim_help.out.find("--wavelength") != std::string::npos);
}

TEST_CASE("cli: bad usage exits 2 with one line", "[cli]") {
  const auto none = run_washboard("");
  CHECK(none.status == 2);
  const auto unknown = run_washboard("frobnicate");
  CHECK(unknown.status == 2);
  CHECK(count_lines(unknown.err) == 1);
  CHECK(unknown.err.rfind("washboard: error: ", 0) == 0);
}

namespace {

// Each bad configuration: exit 2, one line naming the problem, no output directory.
void expect_refused(const std::string& args, const std::string& expected_fragment) {
  const fs::path out = fresh_dir("cli-refused") / "out";
  const auto r = run_washboard(args + " --out " + out.string());
  INFO(args << " -> " << r.err);
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.rfind("washboard: error: ", 0) == 0);
  CHECK(r.err.find(expected_fragment) != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("cli: sim refuses bad configuration before any work", "[cli]") {
  const fs::path dir = fresh_dir("cli-configs");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  expect_refused("sim --config " + write("unknown.toml", "[solver]\ncourrant = 0.5\n"),
                 "unknown.toml:2: unknown key 'solver.courrant' (did you mean 'solver.courant'?)");
  expect_refused("sim --config " + write("type.toml", "[solver]\ncells = \"many\"\n"),
                 "type.toml:2: solver.cells must be an integer (got a string)");
  expect_refused("sim --config " + write("range.toml", "[vehicle]\nspeed_m_s = -3\n"),
                 "range.toml:2: vehicle.speed_m_s must be > 0 (got -3)");
  expect_refused("sim --config " + (dir / "missing.toml").string(), "missing.toml");
  expect_refused("sim --set solver.courant=2",
                 "--set solver.courant=2: solver.courant must be in (0, 1]");
  expect_refused("sim --wavelength -1 --damping 2e4",
                 "--wavelength must be a finite number > 0 [m] (got -1)");
  expect_refused("sim --case nosuch", "--case nosuch: no such case");
  expect_refused("sim --set solver.duration_s=60", "case \"fig9\": snapshot time 600");
  expect_refused(
      "sim --set softness.source='\"fit\"' --set softness.fit_file='\"/nonexistent/fit.json\"'",
      "/nonexistent/fit.json: cannot read");
}

namespace {

// The --options a text names: every "--word" in it.
std::set<std::string> options_in(const std::string& text) {
  std::set<std::string> out;
  const std::regex option("--[a-z][a-z-]*[a-z]");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), option);
       it != std::sregex_iterator(); ++it)
    out.insert(it->str());
  return out;
}

// The README's "## Commands" usage block: each subcommand's lines (a "    washboard CMD" line
// and the indented "[..." lines continuing it), without their comments.
std::map<std::string, std::string> readme_usage() {
  std::ifstream in(std::string(WASHBOARD_SOURCE_DIR) + "/README.md");
  std::map<std::string, std::string> usage;
  std::string line, command;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inside = line == "## Commands";
    if (!inside) continue;
    const std::string text = line.substr(0, line.find('#'));
    if (text.rfind("    washboard ", 0) == 0) {
      command = text.substr(14, text.find(' ', 14) - 14);
      usage[command] += text;
    } else if (!command.empty() && text.find_first_not_of(' ') != std::string::npos &&
               text[text.find_first_not_of(' ')] == '[' && text.rfind("    ", 0) == 0) {
      usage[command] += text;
    } else if (!usage.empty()) {
      break;  // the block ends; examples follow
    }
  }
  return usage;
}

}  // namespace

TEST_CASE("cli: the README's command list names every option of each subcommand's --help",
          "[cli][readme]") {
  const std::map<std::string, std::string> usage = readme_usage();
  const auto top = run_washboard("--help");
  REQUIRE(top.status == 0);
  // CLI11 before 2.5 heads the list "Subcommands:", 2.5 and later "SUBCOMMANDS:" (Debian testing).
  std::size_t heading = top.out.find("Subcommands:");
  if (heading == std::string::npos) heading = top.out.find("SUBCOMMANDS:");
  REQUIRE(heading != std::string::npos);
  const std::string list = top.out.substr(heading);
  std::size_t commands = 0;
  for (const char* name : {"report", "sim", "sweep", "fit", "synth", "compare", "profile"}) {
    const std::string command = name;
    INFO(command);
    REQUIRE(list.find("\n  " + command + " ") != std::string::npos);
    const auto help = run_washboard(command + " --help");
    REQUIRE(help.status == 0);
    std::set<std::string> options;
    std::istringstream lines(help.out);
    // An option's own line: "  -h,--help", "  --config ..." (CLI11 before 2.5) or
    // "  -h,     --help", "          --config ..." (2.5 and later); a description's
    // continuation (30 spaces) never matches.
    const std::regex option_line("^(?:  (?:-[a-zA-Z], *)?| {10})(--[a-z][a-z-]*[a-z])");
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (std::regex_search(line, m, option_line) && m[1] != "--help") options.insert(m[1]);
    }
    REQUIRE(usage.count(command) == 1);
    CHECK(options_in(usage.at(command)) == options);
    CHECK(options.size() >= 1);
    ++commands;
  }
  // Every subcommand --help lists is in the README's list, and no other.
  CHECK(usage.size() == commands);
}
