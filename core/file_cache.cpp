#include "core/file_cache.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/sha256.h"

namespace washboard::core {
namespace fs = std::filesystem;

namespace {
// Format 2 holds the value's SHA-256: entries are written without fsync (a cache need not
// survive a power loss), and one torn so must read as a miss, not as a wrong value.
const char* const kMagic = "washboard-stage-cache 2\n";
}  // namespace

std::string usable_cache_directory(const std::string& dir, bool warn) {
  if (dir.empty()) return dir;
  std::error_code ec;
  fs::path p = fs::absolute(dir).lexically_normal();
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_relative_path()) p = p.parent_path();
  std::string why;
  if (!fs::is_directory(p, ec)) {
    why = std::strerror(ENOTDIR);
  } else if (::access(p.c_str(), W_OK | X_OK) != 0) {
    why = std::strerror(errno);
  }
  if (why.empty()) return dir;
  if (warn) {
    std::fprintf(stderr,
                 "washboard: warning: %s: cannot keep the cache there (%s); going on without it\n",
                 dir.c_str(), why.c_str());
  }
  return "";
}

std::string default_cache_dir(const std::string& out_dir) {
  fs::path out = fs::absolute(out_dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  return (out.parent_path() / ".washboard-cache").string();
}

FileCache::FileCache(std::string dir) : dir_(std::move(dir)) {}

namespace {

// A killed writer's temporaries are removed once per process and directory: the scan
// reads every entry of the cache.
void sweep_once(const std::string& dir) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  std::lock_guard lock(mutex);
  if (swept.insert(dir).second) remove_stale_temporaries(dir);
}

}  // namespace

std::string FileCache::path_of(const std::string& key) const {
  return (fs::path(dir_) / (sha256_hex(key) + ".entry")).string();
}

std::optional<std::string> FileCache::get(const std::string& key) const {
  if (dir_.empty()) return std::nullopt;
  std::ifstream in(path_of(key), std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  // Layout: magic, "KEYLENGTH VALUELENGTH SHA256\n", key, value: a torn or foreign file is
  // a miss.
  const std::string magic(kMagic);
  if (all.compare(0, magic.size(), magic) != 0) return std::nullopt;
  const std::size_t eol = all.find('\n', magic.size());
  if (eol == std::string::npos) return std::nullopt;
  std::size_t key_length = 0, value_length = 0;
  std::string sha;
  std::istringstream lengths(all.substr(magic.size(), eol - magic.size()));
  if (!(lengths >> key_length >> value_length >> sha)) return std::nullopt;
  if (all.size() != eol + 1 + key_length + value_length) return std::nullopt;
  if (all.compare(eol + 1, key_length, key) != 0) return std::nullopt;
  std::string value = all.substr(eol + 1 + key_length);
  if (sha256_hex(value) != sha) return std::nullopt;
  return value;
}

void FileCache::put(const std::string& key, const std::string& value) const {
  if (dir_.empty()) return;
  try {
    ensure_directory(dir_);
    sweep_once(dir_);
    write_cache_entry_atomic(path_of(key), kMagic + std::to_string(key.size()) + " " +
                                               std::to_string(value.size()) + " " +
                                               sha256_hex(value) + "\n" + key + value);
  } catch (const OutputError&) {
    // Said once at the start when the cache cannot be written at all (usable_cache_directory);
    // a disk that fills up meanwhile fails the run's own writes, which say so.
  }
}

}  // namespace washboard::core
