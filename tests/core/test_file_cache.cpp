// core::FileCache: exact keys, atomic entries, a damaged entry is a miss.
#include "catch.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/file_cache.h"
#include "core/sha256.h"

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

namespace {

// Sets a file's access and modification times to `seconds` after the epoch.
void set_times(const fs::path& file, long seconds) {
  const timespec t[2] = {{seconds, 0}, {seconds, 0}};
  REQUIRE(::utimensat(AT_FDCWD, file.c_str(), t, 0) == 0);
}

fs::path entry_file(const fs::path& dir, const std::string& key) {
  return dir / (wc::sha256_hex(key) + ".entry");
}

}  // namespace

TEST_CASE("file cache: trim_cache removes the least recently used entries, and only entries",
          "[core]") {
  const fs::path root = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "core-file-cache-trim";
  fs::remove_all(root);
  const wc::FileCache stages((root / "stages").string()), cells(root.string());
  const std::string value(1000, 'v');
  // Written at t = 100, 200, ... 500 s: a, b and c in a subdirectory, d and e at the top.
  const std::vector<std::pair<const wc::FileCache*, std::string>> entries = {
      {&stages, "a"}, {&stages, "b"}, {&stages, "c"}, {&cells, "d"}, {&cells, "e"}};
  long t = 100;
  std::uintmax_t one = 0;
  for (const auto& [cache, key] : entries) {
    cache->put(key, value);
    const fs::path file = entry_file(cache == &stages ? root / "stages" : root, key);
    one = fs::file_size(file);
    set_times(file, t);
    t += 100;
  }
  REQUIRE(stages.get("a") == value);  // a is used now: the newest

  // What is not provably an entry is neither counted nor removed, however old.
  const fs::path notes = root / "notes.txt", foreign = root / (std::string(64, 'f') + ".entry");
  const fs::path link = root / (std::string(64, 'e') + ".entry");
  std::ofstream(notes) << std::string(5000, 'n');
  std::ofstream(foreign) << "not a washboard entry" << std::string(5000, 'x');
  fs::create_symlink(entry_file(root, "d"), link);
  for (const fs::path& f : {notes, foreign}) set_times(f, 1);

  const wc::CacheTrim none = wc::trim_cache(root.string(), 5 * one, false);
  CHECK(none.entries == 5);
  CHECK(none.bytes == 5 * one);
  CHECK(none.removed == 0);

  // Room for two and a half: b, c and d go (the least recently used), e and a stay.
  const wc::CacheTrim trim = wc::trim_cache(root.string(), 5 * one / 2, false);
  CHECK(trim.entries == 5);
  CHECK(trim.removed == 3);
  CHECK(trim.removed_bytes == 3 * one);
  CHECK(stages.get("a") == value);
  CHECK(cells.get("e") == value);
  CHECK_FALSE(stages.get("b").has_value());
  CHECK_FALSE(stages.get("c").has_value());
  CHECK_FALSE(cells.get("d").has_value());
  CHECK(fs::file_size(notes) == 5000);
  CHECK(fs::exists(foreign));
  CHECK(fs::is_symlink(fs::symlink_status(link)));

  // A cache named through a link is the linked directory's (a link inside is not followed).
  const fs::path named = root.string() + "-link";
  fs::remove(named);
  fs::create_directory_symlink(root, named);
  // a, e, and the file only named like an entry: nothing had to go, so it was not looked at.
  CHECK(wc::trim_cache(named.string(), 1'000'000, false).entries == 3);
  CHECK(wc::trim_cache((root / "absent").string(), 1, false).entries == 0);
  CHECK(wc::trim_cache("", 1, false).entries == 0);
}
