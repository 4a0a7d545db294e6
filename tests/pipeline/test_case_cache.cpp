// The report's cached case runs (pipeline/case_cache.h), called directly on a one-minute
// quasi-static run: an entry is served only to the same case (its name and snapshot times
// are in the key), a damaged one is computed again and replaced, and a side run's solver
// failure is recorded while any other error still propagates. (Keys per code identity:
// tests/app/test_code_identity.cpp.)
#include "cache_entries.h"
#include "catch.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "core/file_cache.h"
#include "pipeline/case_cache.h"

namespace wa = washboard::app;
namespace ws = washboard::sim;
namespace fs = std::filesystem;

namespace {

using washboard::testing::entries;
using washboard::testing::fresh;
using washboard::testing::key_of;

const wa::Config& one_minute() {
  static const wa::Config c =
      wa::load_config("", {"solver.duration_s=60", "solver.grid=\"per-wavelength\"",
                           "solver.method=\"quasi-static\"", "case.fig9.snapshots_s=[]"});
  return c;
}

washboard::report::CaseRun fig9_run() {
  const wa::Config& c = one_minute();
  return {"fig9", "Table 1", {}, c.solver, *c.find_case("fig9")};
}

}  // namespace

TEST_CASE("case cache: an entry is served to the same case only", "[pipeline][case_cache]") {
  const fs::path dir = fresh("case-cache-same") / "stages";
  const washboard::core::FileCache cache(dir.string());
  auto first = fig9_run();
  wa::run_cached(first, one_minute(), cache, "identity A");
  CHECK_FALSE(first.from_cache);
  REQUIRE(first.result.amplitude_m.size() > 2);
  REQUIRE(entries(dir).size() == 1);
  const std::string key = key_of(entries(dir).front());
  CHECK(key.find("identity A") != std::string::npos);
  CHECK(key.find("|name=fig9|snapshots=") != std::string::npos);

  auto again = fig9_run();
  wa::run_cached(again, one_minute(), cache, "identity A");
  CHECK(again.from_cache);
  CHECK(again.result.amplitude_m == first.result.amplitude_m);
  CHECK(again.result.phase == first.result.phase);
  CHECK(again.result.growth_ratio == first.result.growth_ratio);

  // Another name, or other snapshot times, on the same inputs: computed, cached beside it.
  auto renamed = fig9_run();
  renamed.c.name = "fig9-copy";
  wa::run_cached(renamed, one_minute(), cache, "identity A");
  CHECK_FALSE(renamed.from_cache);
  auto snapshots = fig9_run();
  snapshots.c.snapshots_s = {0, 30};
  wa::run_cached(snapshots, one_minute(), cache, "identity A");
  CHECK_FALSE(snapshots.from_cache);
  CHECK(snapshots.result.amplitude_m == first.result.amplitude_m);
  CHECK(entries(dir).size() == 3);
}

TEST_CASE("case cache: a damaged entry is computed again and replaced", "[pipeline][case_cache]") {
  const fs::path dir = fresh("case-cache-damaged") / "stages";
  const washboard::core::FileCache cache(dir.string());
  auto first = fig9_run();
  wa::run_cached(first, one_minute(), cache, "identity B");
  REQUIRE(entries(dir).size() == 1);
  // A whole entry (its checksum right) that is not a case's: bytes that are no MessagePack,
  // text JSON (the format before), and MessagePack of something else.
  const std::string key = key_of(entries(dir).front());
  const std::vector<std::uint8_t> other = nlohmann::json::to_msgpack({{"t_s", {0}}});
  for (const std::string& damaged : {std::string("not json"), std::string("{\"t_s\": [0]}"),
                                     std::string(other.begin(), other.end())}) {
    INFO(damaged);
    cache.put(key, damaged);
    REQUIRE(cache.get(key) == damaged);
    auto run = fig9_run();
    wa::run_cached(run, one_minute(), cache, "identity B");
    CHECK_FALSE(run.from_cache);
    CHECK(run.result.amplitude_m == first.result.amplitude_m);
    CHECK(cache.get(key) != damaged);
    auto served = fig9_run();
    wa::run_cached(served, one_minute(), cache, "identity B");
    CHECK(served.from_cache);
  }
  CHECK(entries(dir).size() == 1);
}

TEST_CASE("case cache: a side run's solver failure is recorded, nothing cached",
          "[pipeline][case_cache]") {
  const fs::path dir = fresh("case-cache-recorded") / "stages";
  const washboard::core::FileCache cache(dir.string());
  // 1e6 s of maccormack: 2e9 steps, beyond the solver's run budget (2e8): a SolverError
  // before any work.
  auto run = fig9_run();
  run.solver.method = ws::Method::kMacCormack;
  run.solver.duration_s = 1e6;
  run.result.t_s = {1, 2, 3};
  REQUIRE_THROWS_AS(wa::run_cached(run, one_minute(), cache), ws::SolverError);
  wa::run_recorded(run, one_minute(), cache);
  CHECK(run.outcome.failed);
  CHECK(run.outcome.message.find("beyond the run budget of 2e+08 steps") != std::string::npos);
  CHECK(run.result.t_s.empty());
  CHECK_FALSE(run.from_cache);
  CHECK(entries(dir).empty());
  // Not a solver's failure (inputs no run takes): thrown, not recorded.
  auto invalid = fig9_run();
  invalid.c.wavelength_m = -1;
  CHECK_THROWS_AS(wa::run_recorded(invalid, one_minute(), cache), std::invalid_argument);
  CHECK_FALSE(invalid.outcome.failed);
  // A run that succeeds is recorded as such.
  auto ok = fig9_run();
  wa::run_recorded(ok, one_minute(), cache);
  CHECK_FALSE(ok.outcome.failed);
  CHECK(ok.outcome.message.empty());
  CHECK(entries(dir).size() == 1);
}
