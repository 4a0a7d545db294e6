// core::FileCache: exact keys, atomic entries, a damaged entry is a miss.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/file_cache.h"

namespace wc = washboard::core;
namespace fs = std::filesystem;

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
  // Entries are not fsynced: a power loss may leave one whole in length but not in bytes,
  // which the value's SHA-256 turns into a miss.
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::fstream f(entry.path(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-3, std::ios::end);
    f.put('\0');
  }
  CHECK_FALSE(cache.get("key one").has_value());
  cache.put("key one", value);
  CHECK(cache.get("key one") == value);
  for (const auto& entry : fs::directory_iterator(dir)) fs::resize_file(entry.path(), 30);
  CHECK_FALSE(cache.get("key one").has_value());
  CHECK_FALSE(wc::FileCache("").get("key one").has_value());
}

TEST_CASE("file cache: a killed writer's temporaries are removed at the first put", "[core]") {
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "core-file-cache-stale";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // pid_max is at most 2^22 on Linux: no process has this pid.
  const fs::path stale = dir / ".0123.entry.tmp-9999999-42";
  std::ofstream(stale) << "half an entry";
  const fs::path other = dir / "notes.txt";
  std::ofstream(other) << "not a temporary";
  const wc::FileCache cache(dir.string());
  cache.put("k", "v");
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(other));
  CHECK(cache.get("k") == "v");
}
