#include "report/output_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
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

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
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
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw OutputError(path + ": cannot write: " + why);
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
