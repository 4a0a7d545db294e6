// The one task pool, the one SHA-256 and the one file cache that every stage uses.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/file_cache.h"
#include "core/sha256.h"
#include "core/task_pool.h"

namespace wc = washboard::core;
namespace fs = std::filesystem;

TEST_CASE("task pool: every task runs once, whatever the number of threads", "[core]") {
  for (int jobs : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(50);
    const bool all =
        wc::run_tasks(runs.size(), [&](std::size_t i) { ++runs[i]; }, {jobs, nullptr, false});
    CHECK(all);
    for (const auto& r : runs) CHECK(r.load() == 1);
  }
}

TEST_CASE("task pool: a set stop flag starts no task and says so", "[core]") {
  const std::atomic<bool> stop{true};
  std::atomic<int> runs{0};
  CHECK_FALSE(wc::run_tasks(10, [&](std::size_t) { ++runs; }, {2, &stop, false}));
  CHECK(runs == 0);
  std::vector<std::function<void()>> tasks(3, [&] { ++runs; });
  CHECK_THROWS_AS(wc::run_parallel(tasks, 2, &stop), wc::Interrupted);
  CHECK(runs == 0);
}

TEST_CASE("task pool: the error of the lowest task is rethrown, after all have finished",
          "[core]") {
  std::atomic<int> runs{0};
  auto task = [&](std::size_t i) {
    ++runs;
    if (i == 3 || i == 7) throw std::runtime_error("task " + std::to_string(i));
  };
  try {
    wc::run_tasks(10, task, {1, nullptr, false});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "task 3");
  }
  CHECK(runs == 10);  // without stop_on_error every task still ran
  runs = 0;
  CHECK_THROWS_WITH(wc::run_tasks(10, task, {1, nullptr, true}), "task 3");
  CHECK(runs == 4);  // one thread: tasks 0..3, then no new task after the error
}

TEST_CASE("sha256: pieces give the digest of the whole", "[core]") {
  CHECK(wc::sha256_hex("abc") ==
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  wc::Sha256 sha;
  sha.update("a");
  sha.update("");
  sha.update("bc");
  CHECK(sha.hex_digest() == wc::sha256_hex("abc"));
}

TEST_CASE("file cache: a value comes back exactly under its whole key, a torn entry misses",
          "[core]") {
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "core-file-cache";
  fs::remove_all(dir);
  const wc::FileCache cache(dir.string());
  CHECK_FALSE(fs::exists(dir));  // made at the first put
  const std::string value("phase 0x1p+0\nwith a NUL \0 inside", 32);
  cache.put("key one", value);
  CHECK(cache.get("key one") == value);
  CHECK_FALSE(cache.get("key two").has_value());
  for (const auto& entry : fs::directory_iterator(dir)) fs::resize_file(entry.path(), 30);
  CHECK_FALSE(cache.get("key one").has_value());
  CHECK_FALSE(wc::FileCache("").get("key one").has_value());
}
