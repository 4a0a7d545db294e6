// Writing outputs so that a reader never sees half a file or half a directory.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace washboard::report {

// An output could not be written (unwritable directory, full disk): exit status 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to `path` through a temporary file in the same directory, flushed to
// disk and renamed into place: the old file or the whole new one, never a part.
void write_file_atomic(const std::string& path, std::string_view content);

// Writes several files so that each is whole: all are written and flushed to temporary
// names first, then renamed one after the other (a reader may see the new one of a pair
// beside the old other only within that moment).
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

// Creates `dir` (and parents) if needed; throws OutputError naming it if that fails or it
// is not writable.
void ensure_directory(const std::string& dir);

// A new empty directory beside `target` (same file system, so that a rename is atomic).
std::string make_staging_directory(const std::string& target);

// Replaces `target` by `staging` as atomically as POSIX allows: the old tree is renamed
// aside, the new one renamed in, then the old one deleted.
void replace_directory(const std::string& staging, const std::string& target);

}  // namespace washboard::report
