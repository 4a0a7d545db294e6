// Writing outputs so that a reader never sees half a file or half a directory.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace washboard::core {

// An output could not be written (unwritable directory, full disk): exit status 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to `path` through a temporary file in the same directory, flushed to
// disk and renamed into place: the old file or the whole new one, never a part.
// What is not a regular file is never replaced by one: a symbolic link to a regular file
// keeps the link and has its target replaced so; a device, FIFO or terminal (or a link to
// one) is written through, directly (/dev/full: "No space left on device"); a directory or
// a link to nothing is refused with OutputError.
void write_file_atomic(const std::string& path, std::string_view content);

// The same for an entry of a cache (core::FileCache), where a torn entry is only a miss:
// no fsync, and no scan of the directory for a killed writer's temporaries (with tens of
// thousands of entries that scan, once per write, cost a cold report 73 s of system time;
// the cache sweeps its directory once per process instead, remove_stale_temporaries).
void write_cache_entry_atomic(const std::string& path, std::string_view content);

// Removes every temporary file in `dir` whose writer (the pid in its name) is gone.
void remove_stale_temporaries(const std::filesystem::path& dir);

// Writes several files so that each is whole: all are written and flushed to temporary
// names first, then renamed one after the other (a reader may see the new one of a pair
// beside the old other only within that moment). Non-regular paths as write_file_atomic.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

// Writes `content` to standard output ("-" as an output file name); OutputError on failure.
void write_standard_output(std::string_view content);

// Whether `path` is the file standard output goes to (e.g. /dev/stdout): then a command
// prints no file name after the data.
bool is_standard_output(const std::string& path);

// Creates `dir` (and parents) if needed; throws OutputError naming it if that fails or it
// is not writable.
void ensure_directory(const std::string& dir);

// Every file below `dir` (not directories), relative, in generic form, sorted; OutputError
// when it cannot be listed.
std::vector<std::string> files_below(const std::filesystem::path& dir);

// A failed command leaves no new directory behind: when destroyed, removes the topmost
// directory on the way to `path` that did not exist at construction, if no file was put
// in it. A new cache (`cache`) is removed with its entries when the command fails, but
// kept when it was interrupted (the same command resumes from it).
class NewDirectoryGuard {
 public:
  explicit NewDirectoryGuard(const std::string& path, bool cache = false);
  ~NewDirectoryGuard();
  NewDirectoryGuard(const NewDirectoryGuard&) = delete;
  NewDirectoryGuard& operator=(const NewDirectoryGuard&) = delete;

 private:
  std::string top_;  // empty: every directory existed
  bool cache_;
  int exceptions_;  // std::uncaught_exceptions() at construction
};

// A new empty directory beside `target` (same file system, so that a rename is atomic).
std::string make_staging_directory(const std::string& target);

// Replaces `target` by `staging` as atomically as POSIX allows: the old tree is renamed
// aside, the new one renamed in, then the old one deleted.
void replace_directory(const std::string& staging, const std::string& target);

}  // namespace washboard::core
