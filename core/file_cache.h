// A cache of finished stage results, so that an unchanged nightly rebuild recomputes
// nothing: one file per entry, named by the SHA-256 of its key, holding the whole key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace washboard::core {

// `dir` when a cache can be kept there (it, or the directory it would be made in, is
// writable), else "" after one warning line on stderr (when `warn`): a cache that cannot
// be written costs time, not the run. Creates nothing.
std::string usable_cache_directory(const std::string& dir, bool warn = true);

// Where the cache of a command writing to `out_dir` is kept: `chosen` (--cache-dir), or by
// default beside it, DIR/../.washboard-cache, so that the same command finds it again.
std::string cache_dir_for(const std::string& chosen, const std::string& out_dir);

// A cache keyed by the code that computes its entries grows by a report's entries (about
// 43 MB for the default report) each time that code changes. It is kept under
// a limit, 2 GB unless the command is told otherwise (--cache-limit-mb).
inline constexpr std::uintmax_t kDefaultCacheLimitBytes = 2'000'000'000;

// What trim_cache found and did.
struct CacheTrim {
  std::size_t entries = 0;   // cache entries in the directory and its subdirectories
  std::uintmax_t bytes = 0;  // their size before
  std::size_t removed = 0;   // entries removed, the least recently used first
  std::uintmax_t removed_bytes = 0;
};

// Removes the least recently used entries of the cache in `dir` and its subdirectories
// until they take at most `limit_bytes`. "Used" is the last get() that hit an entry, or
// its writing. Only files that are provably entries are removed: regular files named
// <SHA-256>.entry whose first bytes are a cache entry's; anything else is left alone, and
// not counted once looked at.
// A directory that does not exist holds nothing. When it removed any, one line on stderr
// (when `say`); when an entry cannot be removed (a read-only cache), one warning line, and
// the trim stops there. Throws core::Interrupted when stopped.
CacheTrim trim_cache(const std::string& dir, std::uintmax_t limit_bytes, bool say = true);

class FileCache {
 public:
  // An empty directory disables the cache: get() misses, put() does nothing. The
  // directory is made at the first put(), so that a run failing before has made nothing.
  explicit FileCache(std::string dir);

  // The value stored under exactly `key`, if any (a damaged entry is a miss). A hit marks
  // its entry used, for trim_cache.
  std::optional<std::string> get(const std::string& key) const;
  // Stores atomically; a cache that cannot be written only costs time later.
  void put(const std::string& key, const std::string& value) const;

  bool enabled() const { return !dir_.empty(); }

 private:
  std::string path_of(const std::string& key) const;
  std::string dir_;
};

}  // namespace washboard::core
