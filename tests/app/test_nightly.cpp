// scripts/nightly.sh, the README's nightly job, run as cron would run it: its exit status is
// the job's verdict, and a run that compare could not finish keeps the last compare page.
#include "catch.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "run_washboard.h"

namespace fs = std::filesystem;
using washboard::testing::fresh_dir;
using washboard::testing::slurp;

namespace {

// A small report (tests/reduced_report.h's small one) as REPORT_ARGS shell words.
const char* kReportArgs =
    "--no-cache --set solver.duration_s=300 --set 'solver.grid=\"per-wavelength\"' "
    "--set 'case.fig9.snapshots_s=[0, 300]' --set 'case.fig10.snapshots_s=[0, 300]' "
    "--set fit.monte_carlo_realisations=5 "
    "--set 'sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=1.5, count=3}, "
    "damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}' "
    "--set 'wavelength_selection={length_m=5.0, n_min_cycles_per_m=0.4, n_max_cycles_per_m=3.0, "
    "speeds_m_s=[8.0, 12.0], snapshots=6}'";

struct Night {
  int status = -1;
  std::string err;
};

// One night: the script with the test's program, its work directory and `report_args`.
Night run_night(const fs::path& work, const std::string& report_args = kReportArgs) {
  const fs::path err = work.parent_path() / "err";
  // Single quotes around REPORT_ARGS would clash with its own: pass it through a file.
  std::ofstream(work.parent_path() / "args") << report_args;
  const std::string command = "WORK=" + work.string() +
                              " WASHBOARD=" WASHBOARD_BINARY " REPORT_ARGS=\"$(cat " +
                              (work.parent_path() / "args").string() +
                              ")\" bash " WASHBOARD_SOURCE_DIR "/scripts/nightly.sh >/dev/null 2>" +
                              err.string() + " </dev/null";
  const int raw = std::system(command.c_str());
  // Reports are named by the second they start: two nights never share one.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(err)};
}

}  // namespace

TEST_CASE("nightly: the script's verdicts, and a failed compare keeps the last page",
          "[nightly][slow]") {
  const fs::path root = fresh_dir("nightly");
  const fs::path work = root / "work";

  Night n = run_night(work);
  INFO(n.err);
  REQUIRE(n.status == 0);  // the first night is accepted
  CHECK(fs::is_regular_file(work / "accepted" / "summary.json"));
  CHECK_FALSE(fs::exists(work / "latest-compare"));

  n = run_night(work);
  INFO(n.err);
  CHECK(n.status == 0);  // the same program and inputs: the same report
  REQUIRE(fs::is_regular_file(work / "latest-compare" / "index.html"));

  // An accepted report that lost its fit: bad input, with a page that says so.
  fs::remove(work / "accepted" / "data" / "fit.json");
  n = run_night(work);
  INFO(n.err);
  CHECK(n.status == 2);
  const std::string page = slurp(work / "latest-compare" / "index.html");
  CHECK(page.find("Could not be compared") != std::string::npos);

  // An accepted summary.json that is not one: compare writes no page, and the last page
  // stays (the README's script deleted it and then failed on the copy).
  std::ofstream(work / "accepted" / "summary.json") << "{\"figures\": [";
  n = run_night(work);
  INFO(n.err);
  CHECK(n.status == 2);
  CHECK(n.err.find("summary.json") != std::string::npos);
  CHECK(slurp(work / "latest-compare" / "index.html") == page);

  // Tonight's report refused (bad input): 4, nothing compared, the last page kept.
  n = run_night(work, std::string(kReportArgs) + " --set solver.duration_s=-1");
  INFO(n.err);
  CHECK(n.status == 4);
  CHECK(n.err.find("nothing compared") != std::string::npos);
  CHECK(slurp(work / "latest-compare" / "index.html") == page);
}
