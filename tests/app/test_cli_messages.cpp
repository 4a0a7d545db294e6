// The command line's messages: each names what the user typed, on one line, and nothing the
// user gave is silently dropped.
#include "catch.h"

#include <filesystem>
#include <fstream>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
namespace fs = std::filesystem;

namespace {

// Exit 2, one line starting "washboard: error: " and holding `fragment`, no output.
void expect_bad_input(const std::string& args, const std::string& fragment) {
  const fs::path out = fresh_dir("cli-messages") / "out";
  const auto r = run_washboard(args + " --out " + out.string());
  INFO(args << " -> " << r.err);
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.rfind("washboard: error: ", 0) == 0);
  CHECK(r.err.find(fragment) != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("cli messages: a mistyped subcommand is named", "[cli]") {
  const auto r = run_washboard("bogus");
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("unknown command 'bogus'") != std::string::npos);
  CHECK(r.err.find("report, sim, sweep, fit, synth") != std::string::npos);
  CHECK(r.err.find("A subcommand is required") == std::string::npos);
}

TEST_CASE("cli messages: --jobs states a readable bound", "[cli]") {
  const auto r = run_washboard("sweep --jobs -1 --out /nonexistent/x");
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("0 to 4096") != std::string::npos);
  CHECK(r.err.size() < 200);
}

TEST_CASE("cli messages: the ad-hoc case names the options the user typed", "[cli]") {
  expect_bad_input("sim --wavelength 0 --damping 2e4", "--wavelength must be a finite number > 0");
  expect_bad_input("sim --wavelength 1 --damping -5", "--damping must be a finite number >= 0");
  // The user never typed a --set: the message must not show one.
  const auto r = run_washboard("sim --wavelength 0 --damping 2e4 --out /nonexistent/x");
  CHECK(r.err.find("--set") == std::string::npos);
  // --case beside the ad-hoc case would be ignored: refused instead.
  expect_bad_input("sim --wavelength 1 --damping 2e4 --case fig9", "excludes");
}

TEST_CASE("cli messages: a --set with a newline is refused, not partly applied", "[cli]") {
  // A real newline inside single quotes: the shell passes it on as part of the argument.
  expect_bad_input("sim --set 'solver.cells=64\nbogus=1'", "newline or control character");
  expect_bad_input("sim --set 'solver.cells=64\nsolver.outputs=3'", "newline or control character");
}

TEST_CASE("cli messages: a --set that replaces a table is blamed, not the next one", "[cli]") {
  const auto r =
      run_washboard("sim --set solver=64 --set solver.method=quasi-static --out /nonexistent/x");
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("--set solver=64: 'solver' is a table") != std::string::npos);
}

TEST_CASE("cli messages: --set takes a bare word as a string", "[cli]") {
  const fs::path out = fresh_dir("cli-bare-word") / "out";
  const auto r = run_washboard(
      "sim --set solver.method=quasi-static --set road.softness_argument=settlement "
      "--set solver.duration_s=60 --set 'case.fig9.snapshots_s=[0, 60]' --case fig9 --out " +
      out.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string json = washboard::testing::slurp(out / "fig9.json");
  CHECK(json.find("\"quasi-static\"") != std::string::npos);
  // Quoted TOML still works; a bare word where a number is wanted is refused with the key.
  const fs::path quoted = fresh_dir("cli-quoted") / "out";
  CHECK(run_washboard("sim --set 'solver.method=\"quasi-static\"' --set solver.duration_s=60 "
                      "--set 'case.fig9.snapshots_s=[0, 60]' --case fig9 --out " +
                      quoted.string())
            .status == 0);
  expect_bad_input("sim --set solver.cells=many", "solver.cells must be an integer (got a string)");
  // A hint shows real quotes, not an escaped backslash.
  const auto bad = run_washboard("sim --set 'fit.data=my data.csv' --out /nonexistent/x");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("\\\"") == std::string::npos);
}

TEST_CASE("cli messages: a NUL byte or a huge token cannot break or flood the line", "[cli]") {
  const fs::path dir = fresh_dir("cli-hostile-config");
  {
    std::ofstream nul(dir / "nul.toml", std::ios::binary);
    nul << "[solver]\ncells = 6" << '\0' << "4\n";
    std::ofstream huge(dir / "huge.toml");
    huge << "[solver]\n" << std::string(10 << 20, 'x') << " = 1\n";
  }
  const auto nul = run_washboard("sim --config " + (dir / "nul.toml").string() + " --out " +
                                 (dir / "out").string());
  CHECK(nul.status == 2);
  CHECK(count_lines(nul.err) == 1);
  CHECK(nul.err.find("nul.toml:2") != std::string::npos);
  const auto huge = run_washboard("sim --config " + (dir / "huge.toml").string() + " --out " +
                                  (dir / "out").string());
  CHECK(huge.status == 2);
  CHECK(count_lines(huge.err) == 1);
  CHECK(huge.err.size() < 1000);
  CHECK(huge.err.find("characters omitted") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("cli messages: a fit.json without a usable vehicle law is bad input", "[cli]") {
  const fs::path dir = fresh_dir("cli-bad-fit-json");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string law = " --set softness.source=fit --set softness.fit_file=";
  expect_bad_input("sim --case fig9" + law + write("none.json", R"({"methods": {"paper": {}}})"),
                   "methods.paper.vehicle is missing");
  expect_bad_input(
      "sim --case fig9" + law +
          write("type.json", R"({"methods": {"paper": {"vehicle": {"alpha": {"value": "x"}}}}})"),
      "methods.paper.vehicle.alpha.value is missing or not a number");
  expect_bad_input("sim --case fig9" + law + write("broken.json", "{"), "broken.json");
}
