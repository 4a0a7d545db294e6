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
  for (const auto& entry : fs::directory_iterator(dir)) fs::resize_file(entry.path(), 30);
  CHECK_FALSE(cache.get("key one").has_value());
  CHECK_FALSE(wc::FileCache("").get("key one").has_value());
}
