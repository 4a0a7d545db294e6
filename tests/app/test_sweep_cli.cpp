#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "catch.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;

namespace {

const std::string kSmall =
    " --set 'sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=1.5, count=4}, "
    "damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}' --set solver.duration_s=900";

// A sweep of 576 cells: long enough to be interrupted.
const std::string kBig =
    " --set 'sweep={method=\"quasi-static\", wavelength_m={from=0.4, to=2.0, count=24}, "
    "damping_kg_s={from=5e3, to=2e5, count=24, spacing=\"log\"}}' --set solver.cells=128";

}  // namespace

TEST_CASE("sweep cli: the same files for --jobs 1 and --jobs 2", "[sweep][cli]") {
  const fs::path dir = fresh_dir("sweep-jobs");
  const auto one =
      run_washboard("sweep --no-cache --jobs 1 --out " + (dir / "one").string() + kSmall);
  const auto two =
      run_washboard("sweep --no-cache --jobs 2 --out " + (dir / "two").string() + kSmall);
  REQUIRE(one.status == 0);
  REQUIRE(two.status == 0);
  const std::string csv = slurp(dir / "one" / "phase.csv");
  CHECK(count_lines(csv) == 13);
  CHECK(csv.rfind("wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m", 0) == 0);
  CHECK(csv == slurp(dir / "two" / "phase.csv"));
  // phase.json is identical except for its timings.
  const std::string a = slurp(dir / "one" / "phase.json"), b = slurp(dir / "two" / "phase.json");
  CHECK(a.substr(0, a.find("\"timings\"")) == b.substr(0, b.find("\"timings\"")));
}

TEST_CASE("sweep cli: extra swept parameters get their own column", "[sweep][cli]") {
  const fs::path dir = fresh_dir("sweep-speed");
  const auto r = run_washboard("sweep --no-cache --out " + dir.string() +
                               " --set 'sweep={speed_m_s={values=[8, 12]}, "
                               "damping_kg_s={values=[2e4]}}' --set solver.duration_s=300"
                               " --set solver.method='\"quasi-static\"'");
  REQUIRE(r.status == 0);
  const std::string csv = slurp(dir / "phase.csv");
  CHECK(csv.rfind("wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,half_amplitude_"
                  "time_s,trend_ratio,speed_m_s\n",
                  0) == 0);
  CHECK(count_lines(csv) == 3);
}

TEST_CASE("sweep cli: bad axes are refused with exit 2 and nothing written", "[sweep][cli]") {
  const fs::path dir = fresh_dir("sweep-bad");
  for (const std::string set : {"sweep.wavelength_m={from=1, to=2, count=0}",
                                "sweep.damping_kg_s={from=-1e4, to=1e5, count=3, spacing=\"log\"}",
                                "sweep.gravity={from=1, to=2, count=2}"}) {
    const auto r = run_washboard("sweep --out " + (dir / "out").string() + " --set '" + set + "'");
    INFO(set << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

// [slow]: three sweeps and a kill; left out of the sanitizer run.
TEST_CASE("sweep cli: an interrupted sweep writes no phase.csv and resumes to the same files",
          "[sweep][cli][slow]") {
  const fs::path dir = fresh_dir("sweep-interrupt");
  const std::string& big = kBig;
  const fs::path cache = dir / "cache";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string command = "exec " WASHBOARD_BINARY " sweep --jobs 2 --cache-dir " +
                                cache.string() + " --out " + (dir / "run").string() + big +
                                " >/dev/null 2>" + (dir / "err").string();
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once some, but surely not all, cells are done.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::size_t cells = 0;
    if (fs::exists(cache)) {
      for (const auto& e : fs::directory_iterator(cache)) cells += e.path().extension() == ".entry";
    }
    if (cells >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  // Not exercised is not passed (issue 30 item 6): a CTest skip.
  if (status == 0) WASHBOARD_SKIP("the sweep finished before the interrupt arrived");
  CHECK(status == 130);
  CHECK(slurp(dir / "err").find("interrupted after") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "run" / "phase.csv"));
  const auto resumed = run_washboard("sweep --jobs 2 --cache-dir " + cache.string() + " --out " +
                                     (dir / "run").string() + big);
  REQUIRE(resumed.status == 0);
  const auto fresh =
      run_washboard("sweep --no-cache --jobs 2 --out " + (dir / "fresh").string() + big);
  REQUIRE(fresh.status == 0);
  CHECK(slurp(dir / "run" / "phase.csv") == slurp(dir / "fresh" / "phase.csv"));
}

// [slow]: a sweep and a kill; left out of the sanitizer run.
TEST_CASE("sweep cli: an interrupted sweep without a cache promises no resume",
          "[sweep][cli][slow]") {
  const fs::path dir = fresh_dir("sweep-interrupt-uncached");
  const std::string& big = kBig;
  int raw = 0;
  const pid_t uncached = fork();
  REQUIRE(uncached >= 0);
  if (uncached == 0) {
    const std::string command = "exec " WASHBOARD_BINARY " sweep --no-cache --jobs 2 --out " +
                                (dir / "uncached").string() + big + " >/dev/null 2>" +
                                (dir / "err2").string();
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // 500 ms after it catches the signal (a signal before its handlers ends it as any program).
  if (!washboard::testing::wait_until_catching_stop_signals(uncached, 30)) {
    ::kill(uncached, SIGKILL);
    ::waitpid(uncached, nullptr, 0);
    FAIL("it ended or did not catch SIGINT and SIGTERM within 30 s");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(uncached, SIGINT);
  waitpid(uncached, &raw, 0);
  if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0)
    WASHBOARD_SKIP("the uncached sweep finished before the interrupt arrived");
  const std::string err = slurp(dir / "err2");
  INFO(err);
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 130);
  CHECK(err.find("no cache was kept") != std::string::npos);
  CHECK(err.find("are cached") == std::string::npos);
  CHECK_FALSE(fs::exists(dir / "uncached" / "phase.csv"));
}

TEST_CASE("sweep cli: --cache-limit-mb removes the least recently used entries, only entries",
          "[sweep][cli]") {
  const fs::path dir = fresh_dir("sweep-cache-limit");
  const fs::path cache = dir / "cache";
  const std::string sweep = "sweep --jobs 2 --cache-dir " + cache.string() + " --out ";
  REQUIRE(run_washboard(sweep + (dir / "first").string() + kSmall).status == 0);
  std::size_t cells = 0;
  for (const auto& e : fs::directory_iterator(cache)) cells += e.path().extension() == ".entry";
  CHECK(cells == 12);
  // An entry of an earlier program, 1.5 MB, last used in 2001; a foreign file of 2 MB.
  const fs::path old = cache / (std::string(64, 'a') + ".entry");
  std::ofstream(old) << "washboard-stage-cache 2\n" << std::string(1'500'000, 'x');
  const timespec t[2] = {{1'000'000'000, 0}, {1'000'000'000, 0}};
  REQUIRE(::utimensat(AT_FDCWD, old.c_str(), t, 0) == 0);
  const fs::path notes = cache / "notes.bin";
  std::ofstream(notes) << std::string(2'000'000, 'n');

  const auto second =
      run_washboard(sweep + (dir / "second").string() + kSmall + " --cache-limit-mb 1");
  REQUIRE(second.status == 0);
  CHECK(second.err.find("removed the 1 least recently used of its 13 entries") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(old));
  CHECK(fs::file_size(notes) == 2'000'000);
  cells = 0;
  for (const auto& e : fs::directory_iterator(cache)) cells += e.path().extension() == ".entry";
  CHECK(cells == 12);  // this program's cells, all kept and reused
  CHECK(slurp(dir / "first" / "phase.csv") == slurp(dir / "second" / "phase.csv"));

  const auto zero =
      run_washboard(sweep + (dir / "third").string() + kSmall + " --cache-limit-mb 0");
  CHECK(zero.status == 2);
  CHECK_FALSE(fs::exists(dir / "third"));
}
