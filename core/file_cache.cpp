#include "core/file_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/sha256.h"

namespace washboard::core {
namespace fs = std::filesystem;

namespace {
// Format 2 holds the value's SHA-256: entries are written without fsync (a cache need not
// survive a power loss), and one torn so must read as a miss, not as a wrong value.
const char* const kMagic = "washboard-stage-cache 2\n";
// What every format of entry begins with.
const std::string_view kMagicStem = "washboard-stage-cache ";
const std::string_view kEntrySuffix = ".entry";

bool is_entry_name(const std::string& name) {
  if (name.size() != 64 + kEntrySuffix.size() ||
      name.compare(64, kEntrySuffix.size(), kEntrySuffix))
    return false;
  return std::all_of(name.begin(), name.begin() + 64,
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

bool begins_as_entry(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(kMagicStem.size(), '\0');
  return in.read(head.data(), static_cast<std::streamsize>(head.size())) && head == kMagicStem;
}

struct Used {
  fs::path file;
  std::uintmax_t bytes;
  std::int64_t last_used_ns;  // its modification time: its writing, or the last hit
};

std::int64_t nanoseconds(const timespec& t) {
  return std::int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// The entries in `dir` and, when `descend`, in its subdirectories, not through links
// (regular files of an entry's name; their contents are looked at only before removal).
void list_entries(const fs::path& dir, bool descend, std::vector<Used>& out) {
  std::error_code ec;
  std::size_t seen = 0;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    if (++seen % 4096 == 0) throw_if_interrupted();
    // The type the directory listing gives (no stat): only entries are looked up.
    if (descend && item.is_directory(ec) && !item.is_symlink(ec)) {
      list_entries(item.path(), false, out);
      continue;
    }
    if (!is_entry_name(item.path().filename().string())) continue;
    struct stat st {};
    if (::lstat(item.path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    out.push_back({item.path(), static_cast<std::uintmax_t>(st.st_size), nanoseconds(st.st_mtim)});
  }
}

}  // namespace

CacheTrim trim_cache(const std::string& dir, std::uintmax_t limit_bytes, bool say) {
  std::vector<Used> entries;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return {};  // a link the user named is followed
  list_entries(dir, true, entries);
  CacheTrim trim;
  trim.entries = entries.size();
  for (const Used& e : entries) trim.bytes += e.bytes;
  std::sort(entries.begin(), entries.end(),
            [](const Used& a, const Used& b) { return a.last_used_ns < b.last_used_ns; });
  std::uintmax_t kept = trim.bytes;
  for (const Used& e : entries) {
    if (kept <= limit_bytes) break;
    throw_if_interrupted();
    if (!begins_as_entry(e.file)) {  // named like one, but not ours: not counted either
      kept -= e.bytes;
      --trim.entries;
      trim.bytes -= e.bytes;
      continue;
    }
    if (::unlink(e.file.c_str()) != 0) {
      if (errno == ENOENT) {  // removed meanwhile by another run's trim
        kept -= e.bytes;
        continue;
      }
      // A cache we may read but not change: the others would fail alike.
      if (say) {
        std::fprintf(stderr, "washboard: warning: cache %s: cannot remove %s (%s); not trimmed\n",
                     dir.c_str(), e.file.c_str(), std::strerror(errno));
      }
      break;
    }
    kept -= e.bytes;
    ++trim.removed;
    trim.removed_bytes += e.bytes;
  }
  if (say && trim.removed > 0) {
    std::fprintf(stderr,
                 "washboard: cache %s: removed the %zu least recently used of its %zu entries "
                 "(%.1f of %.1f MB), to keep it under %.1f MB (--cache-limit-mb)\n",
                 dir.c_str(), trim.removed, trim.entries, 1e-6 * double(trim.removed_bytes),
                 1e-6 * double(trim.bytes), 1e-6 * double(limit_bytes));
  }
  return trim;
}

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

std::string cache_dir_for(const std::string& chosen, const std::string& out_dir) {
  if (!chosen.empty()) return chosen;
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
  const std::string path = path_of(key);
  std::ifstream in(path, std::ios::binary);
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
  // Used now: its modification time, which trim_cache reads (an access time is also set by
  // any reader, a backup or a grep, on most mounts). A cache we may read but not write
  // keeps the time of its writing.
  (void)::utimensat(AT_FDCWD, path.c_str(), nullptr, 0);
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
