#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "core/interrupt.h"

namespace washboard::core {
namespace fs = std::filesystem;

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

void write_all(int fd, std::string_view content, const std::string& path) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path + ": cannot write: " + errno_text());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

// A name no other process picks: pid plus a random suffix.
std::string unique_suffix() {
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd());
}

// Temporary files of writers that were killed (SIGKILL, power loss) are removed by the next
// writer of the same file (`filename`; empty: of any file): their names, "." + filename +
// ".tmp-" or ".old-" + pid + ..., hold the pid that made them.
void remove_stale_temporaries(const fs::path& dir, const std::string& filename) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string kind : {".tmp-", ".old-"}) {
      const std::size_t at = filename.empty() ? name.rfind(kind) : 1 + filename.size();
      if (name.empty() || name[0] != '.' || at == std::string::npos ||
          name.compare(1, filename.size(), filename) != 0 ||
          name.compare(at, kind.size(), kind) != 0)
        continue;
      const pid_t pid = static_cast<pid_t>(std::atol(name.c_str() + at + kind.size()));
      if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) {
        fs::remove_all(entry.path(), ec);
      }
    }
  }
}

// Writes `content` to a new temporary file beside `path`, flushed to disk unless not
// `durable`; returns its name.
std::string write_temporary(const std::string& path, std::string_view content,
                            bool durable = true) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (durable) remove_stale_temporaries(dir, target.filename().string());
  const std::string tmp =
      (dir / ("." + target.filename().string() + ".tmp-" + unique_suffix())).string();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path + ": cannot write: " + errno_text());
  try {
    write_all(fd, content, path);
    if (durable && ::fsync(fd) != 0) throw OutputError(path + ": cannot write: " + errno_text());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw OutputError(path + ": cannot write: " + errno_text());
  }
  return tmp;
}

// Where an output's bytes go, and how: replaced through a temporary file beside it (a
// regular file or none yet), or written through (a device, FIFO, terminal: replacing one
// by a file would break what the user set up, e.g. /dev/null or a pipe to a reader).
struct Destination {
  std::string path;  // a symbolic link's target when the link points at a regular file
  bool through = false;
};

Destination destination_of(const std::string& path) {
  struct stat link {};
  if (::lstat(path.c_str(), &link) != 0 || S_ISREG(link.st_mode)) return {path, false};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw OutputError(path + ": a symbolic link to nothing (" + errno_text() +
                      "); not replaced: remove the link or choose another output");
  }
  if (S_ISDIR(st.st_mode)) throw OutputError(path + ": cannot write: " + std::strerror(EISDIR));
  if (S_ISREG(st.st_mode)) {
    std::error_code ec;
    const fs::path target = fs::canonical(path, ec);
    // A /proc/self/fd link to a deleted file has no name to rename onto: written through.
    if (!ec && ::lstat(target.c_str(), &link) == 0 && S_ISREG(link.st_mode)) {
      return {target.string(), false};
    }
  }
  return {path, true};
}

void write_through(const std::string& path, std::string_view content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw OutputError(path + ": cannot write: " + errno_text());
  try {
    write_all(fd, content, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError(path + ": cannot write: " + errno_text());
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  write_files_atomic({{path, std::string(content)}});
}

void write_cache_entry_atomic(const std::string& path, std::string_view content) {
  const std::string tmp = write_temporary(path, content, false);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw OutputError(path + ": cannot write: " + why);
  }
}

void remove_stale_temporaries(const fs::path& dir) {
  remove_stale_temporaries(dir, std::string());
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<Destination> destinations;
  for (const auto& [path, content] : files) destinations.push_back(destination_of(path));
  // Every file is complete on disk before the first rename: a failure while writing leaves
  // all the old files, and the renames follow one another within microseconds.
  std::vector<std::string> temporaries(files.size());
  auto remove_temporaries = [&](std::size_t from) {
    for (std::size_t j = from; j < files.size(); ++j) {
      if (!temporaries[j].empty()) ::unlink(temporaries[j].c_str());
    }
  };
  try {
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (!destinations[i].through) {
        temporaries[i] = write_temporary(destinations[i].path, files[i].second);
      }
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (destinations[i].through) write_through(destinations[i].path, files[i].second);
    }
  } catch (...) {
    remove_temporaries(0);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (destinations[i].through) continue;
    if (::rename(temporaries[i].c_str(), destinations[i].path.c_str()) != 0) {
      const std::string why = errno_text();
      remove_temporaries(i);
      throw OutputError(files[i].first + ": cannot write: " + why);
    }
  }
}

void write_standard_output(std::string_view content) {
  write_all(STDOUT_FILENO, content, "standard output");
}

bool is_standard_output(const std::string& path) {
  struct stat out {
  }, st{};
  if (::fstat(STDOUT_FILENO, &out) != 0 || ::stat(path.c_str(), &st) != 0) return false;
  return out.st_dev == st.st_dev && out.st_ino == st.st_ino;
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the output directory: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(dir + ": the output directory is not writable: " + errno_text());
  }
}

// Every file below `dir` (not directories), relative, in generic form, sorted.
std::vector<std::string> files_below(const fs::path& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (fs::is_directory(it->symlink_status())) continue;
    files.push_back(it->path().lexically_relative(dir).generic_string());
  }
  if (ec) throw OutputError(dir.string() + ": cannot list: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

NewDirectoryGuard::NewDirectoryGuard(const std::string& path, bool cache)
    : cache_(cache), exceptions_(std::uncaught_exceptions()) {
  if (path.empty()) return;
  std::error_code ec;
  for (fs::path p = fs::absolute(path).lexically_normal(); p.has_relative_path();
       p = p.parent_path()) {
    if (p.filename().empty()) continue;
    if (fs::exists(fs::symlink_status(p, ec))) break;
    top_ = p.string();
  }
}

NewDirectoryGuard::~NewDirectoryGuard() {
  if (top_.empty()) return;
  try {
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(top_, ec))) return;
    const bool failed = std::uncaught_exceptions() > exceptions_;
    if ((cache_ && failed && !interrupt_flag().load()) || files_below(top_).empty()) {
      fs::remove_all(top_, ec);
    }
  } catch (const std::exception&) {
    // Cannot list it: leave it rather than guess.
  }
}

std::string make_staging_directory(const std::string& target) {
  fs::path t = fs::absolute(target).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  ensure_directory(t.parent_path().string());
  remove_stale_temporaries(t.parent_path(), t.filename().string());
  const fs::path staging =
      t.parent_path() / ("." + t.filename().string() + ".tmp-" + unique_suffix());
  std::error_code ec;
  if (!fs::create_directory(staging, ec) || ec) {
    throw OutputError(staging.string() + ": cannot create: " + ec.message());
  }
  return staging.string();
}

void replace_directory(const std::string& staging, const std::string& target) {
  fs::path t = fs::absolute(target).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  std::error_code ec;
  const fs::path old = t.parent_path() / ("." + t.filename().string() + ".old-" + unique_suffix());
  const bool had_old = fs::exists(t, ec);
  if (had_old && ::rename(t.c_str(), old.c_str()) != 0) {
    throw OutputError(t.string() + ": cannot replace: " + errno_text());
  }
  if (::rename(staging.c_str(), t.c_str()) != 0) {
    const std::string why = errno_text();
    if (had_old) ::rename(old.c_str(), t.c_str());
    throw OutputError(t.string() + ": cannot replace: " + why);
  }
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace washboard::core
