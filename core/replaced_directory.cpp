#include "core/replaced_directory.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/owned_files.h"
#include "core/sha256.h"

namespace washboard::core {
namespace fs = std::filesystem;

namespace {

// A marker lists a report's few hundred files in well under this.
constexpr std::uintmax_t kMarkerLimitBytes = 4u << 20;

struct Listed {
  std::string sha256;
  std::uintmax_t size = 0;
};
using Listing = std::map<std::string, Listed>;  // relative path -> what was written

// An absolute, normal path with its existing symbolic links followed and no trailing "/".
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  if (p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  return p;
}

[[noreturn]] void refuse(const std::string& out_dir, const std::string& why) {
  throw OutputRefused(out_dir + ": " + why);
}

std::string choose_another(const DirectoryKind& kind) {
  return std::string(kind.command) + " replaces --out whole, so ";
}

// The marker's listing, or a refusal saying what is wrong with it.
Listing read_marker(const fs::path& dir, const DirectoryKind& kind, const std::string& out_dir) {
  const fs::path marker = dir / kind.marker_name;
  struct stat st {};
  if (::lstat(marker.c_str(), &st) != 0) {
    refuse(out_dir, std::string("is not empty and holds no ") + kind.marker_name + " (not a " +
                        kind.command + " directory); " + choose_another(kind) +
                        "choose a new or empty directory");
  }
  if (!S_ISREG(st.st_mode) || static_cast<std::uintmax_t>(st.st_size) > kMarkerLimitBytes) {
    refuse(out_dir, std::string("its ") + kind.marker_name +
                        " is not a marker washboard wrote (not a regular file of at most 4 MiB); "
                        "choose a new or empty directory");
  }
  std::ifstream in(marker, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != kind.marker_line) {
    refuse(out_dir, std::string("its ") + kind.marker_name + " does not begin with \"" +
                        kind.marker_line +
                        "\" (written by another washboard command or an older washboard, "
                        "which listed no checksums, or not by washboard): it cannot prove the "
                        "directory's files are ours; remove the directory yourself or choose "
                        "a new one");
  }
  Listing listing;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Listed e;
    std::string name;
    fields >> e.sha256 >> e.size;
    fields.get();  // the one space before the path, which may hold spaces itself
    std::getline(fields, name);
    if (fields.fail() || e.sha256.size() != 64 || name.empty()) {
      refuse(out_dir, std::string("its ") + kind.marker_name + " has a malformed line \"" +
                          line.substr(0, 80) + "\"; choose a new or empty directory");
    }
    listing[name] = e;
  }
  return listing;
}

// Refuses a non-empty `target` unless it holds kind's marker and only the files it lists,
// unchanged. A file whose size differs is never read.
void check_ours(const fs::path& target, const DirectoryKind& kind, const std::string& out_dir) {
  std::error_code ec;
  if (fs::is_empty(target, ec) && !ec) return;
  const Listing listed = read_marker(target, kind, out_dir);
  for (const std::string& file : files_below(target)) {
    if (file == kind.marker_name) continue;
    const fs::path path = target / file;
    struct stat st {};
    const auto it = listed.find(file);
    const bool regular = ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
    if (it == listed.end() || !regular) {
      refuse(out_dir, "holds " + file + ", which " + kind.command + " did not write; " +
                          choose_another(kind) + "move that file out or choose another directory");
    }
    if (static_cast<std::uintmax_t>(st.st_size) != it->second.size ||
        sha256_of_file(path.string()) != it->second.sha256) {
      refuse(out_dir, "holds " + file + ", which changed since " + kind.command + " wrote it; " +
                          choose_another(kind) + "move that file out or choose another directory");
    }
  }
}

}  // namespace

void write_directory_marker(const std::string& dir, const DirectoryKind& kind) {
  std::string text = std::string(kind.marker_line) + "\n" + "# Written by " + kind.command +
                     ", which replaces this directory whole while it holds only the files "
                     "below, unchanged: SHA-256, size in bytes, path.\n";
  for (const std::string& file : files_below(dir)) {
    if (file == kind.marker_name) continue;
    const std::string path = (fs::path(dir) / file).string();
    text += sha256_of_file(path) + " " + std::to_string(fs::file_size(path)) + " " + file + "\n";
  }
  write_file_atomic((fs::path(dir) / kind.marker_name).string(), text);
}

std::string check_directory_target(const std::string& out_dir, const DirectoryKind& kind,
                                   const std::vector<std::string>& inputs,
                                   const std::string& cache_dir) {
  const fs::path target = resolved(out_dir);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  if (fs::is_symlink(status)) {
    refuse(out_dir, "is a symbolic link to nothing; make it point at a directory or remove it");
  }
  if (fs::exists(status) && !fs::is_directory(status)) {
    refuse(out_dir, std::string("exists and is not a directory; --out names the directory ") +
                        kind.command + " writes");
  }
  if (path_within(resolved("."), target)) {
    refuse(out_dir, "is the current directory or holds it; " + choose_another(kind) +
                        "choose a directory of its own (e.g. out/report)");
  }
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path p = resolved(input);
    if (path_within(p, target) || path_within(target, p)) {
      const char* where = p == target              ? "is the input "
                          : path_within(p, target) ? "holds the input "
                                                   : "lies inside the input ";
      refuse(out_dir, where + input + "; " + choose_another(kind) + "choose another directory");
    }
  }
  if (!cache_dir.empty() && path_within(resolved(cache_dir), target)) {
    refuse(out_dir, "holds the cache directory " + cache_dir + "; " + choose_another(kind) +
                        "put --cache-dir elsewhere");
  }
  if (fs::exists(status)) check_ours(target, kind, out_dir);
  return target.string();
}

}  // namespace washboard::core
