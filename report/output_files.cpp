#include "report/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

namespace washboard::report {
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
// writer of the same file: their names hold the pid that made them.
void remove_stale_temporaries(const fs::path& dir, const std::string& filename) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const char* kind : {".tmp-", ".old-"}) {
      const std::string prefix = "." + filename + kind;
      if (name.rfind(prefix, 0) != 0) continue;
      const pid_t pid = static_cast<pid_t>(std::atol(name.c_str() + prefix.size()));
      if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) {
        fs::remove_all(entry.path(), ec);
      }
    }
  }
}

// Writes `content` to a new temporary file beside `path`, flushed to disk; returns its name.
std::string write_temporary(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  remove_stale_temporaries(dir, target.filename().string());
  const std::string tmp =
      (dir / ("." + target.filename().string() + ".tmp-" + unique_suffix())).string();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path + ": cannot write: " + errno_text());
  try {
    write_all(fd, content, path);
    if (::fsync(fd) != 0) throw OutputError(path + ": cannot write: " + errno_text());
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

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  write_files_atomic({{path, std::string(content)}});
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  // Every file is complete on disk before the first rename: a failure while writing leaves
  // all the old files, and the renames follow one another within microseconds.
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, content] : files) temporaries.push_back(write_temporary(path, content));
  } catch (...) {
    for (const auto& tmp : temporaries) ::unlink(tmp.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temporaries[i].c_str(), files[i].first.c_str()) != 0) {
      const std::string why = errno_text();
      for (std::size_t j = i; j < files.size(); ++j) ::unlink(temporaries[j].c_str());
      throw OutputError(files[i].first + ": cannot write: " + why);
    }
  }
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the output directory: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(dir + ": the output directory is not writable: " + errno_text());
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

}  // namespace washboard::report
