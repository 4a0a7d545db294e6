// The MPI sweep (issue 5): `mpirun -np 2 washboard sweep` writes what one process writes.
// Compiled into test_app always, active only in a -DWASHBOARD_MPI=ON build, which defines
// WASHBOARD_MPIEXEC (tests/CMakeLists.txt).
#ifdef WASHBOARD_MPIEXEC

#include "catch.h"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;

namespace {

// CI runs as root, which OpenMPI refuses unless told twice; 2 ranks on a machine that may
// have fewer free slots needs --oversubscribe. The rest depends on the launcher's version
// (tests/CMakeLists.txt): OpenMPI 4 gets -q, which keeps mpirun's own banner about a rank's
// non-zero exit out of stderr; OpenMPI 5 refuses -q and gets the shared memory transport only.
const std::string kMpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                            std::string(WASHBOARD_MPIEXEC_ENV) + " " WASHBOARD_MPIEXEC " " +
                            std::string(WASHBOARD_MPIEXEC_OPTIONS) + " -np 2 --oversubscribe";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The program's own lines of a failed MPI run's stderr (those starting "washboard:"), checked:
// everything else must be the launcher's. OpenMPI 5's launcher (PRRTE) prints a banner after a
// rank's non-zero exit that no option drops (WASHBOARD_MPIEXEC_BANNER): there the other lines
// must be that banner's, and it must be there; with OpenMPI 4's -q there must be none.
std::vector<std::string> program_lines(const std::string& err) {
  std::vector<std::string> own;
  bool banner = false;
  for (const std::string& line : lines_of(err)) {
    if (line.rfind("washboard:", 0) == 0) {
      own.push_back(line);
      continue;
    }
    INFO("a line that is not the program's: " << line);
    CHECK(WASHBOARD_MPIEXEC_BANNER == 1);
    const bool ours = line.empty() || line.find_first_not_of('-') == std::string::npos ||
                      line.find(
                          "detected that one or more processes exited with non-zero "
                          "status") != std::string::npos ||
                      line.rfind("thus causing the job to be terminated.", 0) == 0 ||
                      line.rfind("   Process name: ", 0) == 0 ||
                      line.rfind("   Exit code: ", 0) == 0;
    CHECK(ours);
    banner = banner || line.find("detected that one or more processes exited") != std::string::npos;
  }
  CHECK(banner == (WASHBOARD_MPIEXEC_BANNER == 1));
  return own;
}

// 13 cells: an odd count, so the ranks get unequal shares.
const std::string kSmall =
    " --set 'sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=1.5, count=13}, "
    "damping_kg_s={values=[2e4]}}' --set solver.duration_s=900";

std::string before_timings(const std::string& json) {
  return json.substr(0, json.find("\"timings\""));
}

}  // namespace

TEST_CASE("sweep mpi: 2 ranks write the same files as one process", "[sweep][mpi]") {
  const fs::path dir = fresh_dir("sweep-mpi");
  const auto one =
      run_washboard("sweep --no-cache --jobs 1 --out " + (dir / "one").string() + kSmall);
  REQUIRE(one.status == 0);
  const auto two = run_washboard(
      "sweep --no-cache --jobs 1 --progress --out " + (dir / "two").string() + kSmall, kMpirun);
  INFO(two.err);
  REQUIRE(two.status == 0);
  // Only rank 0 speaks: each output path once.
  CHECK(count_lines(two.out) == 2);
  const std::string csv = slurp(dir / "one" / "phase.csv");
  CHECK(count_lines(csv) == 14);
  CHECK(csv == slurp(dir / "two" / "phase.csv"));
  CHECK(before_timings(slurp(dir / "one" / "phase.json")) ==
        before_timings(slurp(dir / "two" / "phase.json")));
}

TEST_CASE("sweep mpi: sampled laws and a traffic's share are distributed like any cell",
          "[sweep][mpi]") {
  const fs::path dir = fresh_dir("sweep-mpi-doubt");
  const std::string doubt = kSmall + " --set 'softness={source=\"fit\", fit_file=\"" +
                            washboard::testing::sample_fit_json(dir).string() +
                            "\"}' --set 'uncertainty={samples=3}'";
  const std::string traffic =
      " --set 'vehicle=[{name=\"car\", share=0.8}, {name=\"slow\", speed_m_s=6.0, share=0.2}]'"
      " --set 'sweep={method=\"quasi-static\", share={class=\"slow\", from=0, to=0.6, count=7},"
      " damping_kg_s={values=[2e4]}}' --set solver.duration_s=900";
  for (const std::string& args : {doubt, traffic}) {
    INFO(args);
    const std::string one = (dir / "one").string(), two = (dir / "two").string();
    fs::remove_all(one);
    fs::remove_all(two);
    const auto a = run_washboard("sweep --no-cache --jobs 1 --out " + one + args);
    REQUIRE(a.status == 0);
    const auto b = run_washboard("sweep --no-cache --jobs 1 --out " + two + args, kMpirun);
    INFO(b.err);
    REQUIRE(b.status == 0);
    // Nothing else speaks on a good run: no MPI library warning (OpenMPI 5's TCP transport's
    // about this machine's interfaces, kept away with btl self,sm) lands in the user's stderr.
    CHECK(b.err.empty());
    CHECK(count_lines(b.out) == count_lines(a.out));
    for (const fs::path& f : fs::directory_iterator(one)) {
      const std::string name = f.filename().string();
      INFO(name);
      if (name == ".washboard-outputs") continue;  // phase.json's hash holds its timings
      if (name == "phase.json") {
        CHECK(before_timings(slurp(f)) == before_timings(slurp(fs::path(two) / name)));
      } else {
        CHECK(slurp(f) == slurp(fs::path(two) / name));
      }
    }
  }
}

TEST_CASE("sweep mpi: the cell cache is shared by the ranks and resumes a sweep", "[sweep][mpi]") {
  const fs::path dir = fresh_dir("sweep-mpi-cache");
  const std::string cache = " --cache-dir " + (dir / "cache").string();
  // One process fills part of the cache (the first cell); the MPI run must reuse it.
  const auto part = run_washboard("sweep --jobs 1 --out " + (dir / "part").string() + cache +
                                  kSmall + " --set 'sweep.wavelength_m={values=[0.5]}'");
  REQUIRE(part.status == 0);
  const auto two =
      run_washboard("sweep --jobs 1 --out " + (dir / "two").string() + cache + kSmall, kMpirun);
  INFO(two.err);
  REQUIRE(two.status == 0);
  CHECK(two.err.empty());
  const auto fresh =
      run_washboard("sweep --no-cache --jobs 1 --out " + (dir / "fresh").string() + kSmall);
  REQUIRE(fresh.status == 0);
  CHECK(slurp(dir / "two" / "phase.csv") == slurp(dir / "fresh" / "phase.csv"));
  const std::string json = slurp(dir / "two" / "phase.json");
  CHECK(json.find("\"cells_from_cache\": 1") != std::string::npos);
  CHECK(json.find("\"cells_computed\": 12") != std::string::npos);
}

TEST_CASE("sweep mpi: a failure ends every rank with one line and the same status",
          "[sweep][mpi]") {
  const fs::path dir = fresh_dir("sweep-mpi-fail");
  // Bad input: refused by every rank alike (exit 2).
  const auto bad = run_washboard(
      "sweep --out " + (dir / "bad").string() + " --set 'sweep.gravity={from=1, to=2, count=2}'",
      kMpirun);
  INFO(bad.err);
  CHECK(bad.status == 2);
  const auto bad_own = program_lines(bad.err);
  REQUIRE(bad_own.size() == 1);
  CHECK(bad_own[0].rfind("washboard: error: ", 0) == 0);
  CHECK_FALSE(fs::exists(dir / "bad"));
  // A solver blow-up inside the sweep (heun-central is unstable, docs/model.md §2.4 c): found
  // in a cell of some rank, reported once, exit 1, no files.
  const auto blown = run_washboard(
      "sweep --no-cache --jobs 1 --out " + (dir / "blown").string() +
          " --set 'sweep={method=\"heun-central\", damping_kg_s={values=[2e4, 5e4, 1e5]}}'"
          " --set solver.duration_s=30",
      kMpirun);
  INFO(blown.err);
  CHECK(blown.status == 1);
  const auto blown_own = program_lines(blown.err);
  REQUIRE(blown_own.size() == 1);
  CHECK(blown_own[0].rfind("washboard: error: ", 0) == 0);
  CHECK(blown_own[0].find("MPI rank") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "blown" / "phase.csv"));
}

#endif  // WASHBOARD_MPIEXEC
