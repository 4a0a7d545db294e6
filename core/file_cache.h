// A cache of finished stage results, so that an unchanged nightly rebuild recomputes
// nothing: one file per entry, named by the SHA-256 of its key, holding the whole key.
#pragma once

#include <optional>
#include <string>

namespace washboard::core {

// `dir` when a cache can be kept there (it, or the directory it would be made in, is
// writable), else "" after one warning line on stderr (when `warn`): a cache that cannot
// be written costs time, not the run. Creates nothing.
std::string usable_cache_directory(const std::string& dir, bool warn = true);

// Where the cache of a command writing to `out_dir` is kept by default: beside it,
// DIR/../.washboard-cache, so that the same command finds it again.
std::string default_cache_dir(const std::string& out_dir);

class FileCache {
 public:
  // An empty directory disables the cache: get() misses, put() does nothing. The
  // directory is made at the first put(), so that a run failing before has made nothing.
  explicit FileCache(std::string dir);

  // The value stored under exactly `key`, if any (a damaged entry is a miss).
  std::optional<std::string> get(const std::string& key) const;
  // Stores atomically; a cache that cannot be written only costs time later.
  void put(const std::string& key, const std::string& value) const;

  bool enabled() const { return !dir_.empty(); }

 private:
  std::string path_of(const std::string& key) const;
  std::string dir_;
};

}  // namespace washboard::core
