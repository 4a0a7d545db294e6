#include "app/report_target.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include "app/config.h"
#include "core/atomic_file.h"
#include "fit/input_error.h"
#include "fit/input_file.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

// Whether `inner` is `outer` or lies inside it (both absolute and normal).
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// An absolute, normal path with its existing symbolic links followed and no trailing "/".
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  if (p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  return p;
}

[[noreturn]] void refuse(const std::string& out_dir, const std::string& why) {
  throw ConfigError(out_dir + ": " + why);
}

// The files listed in the report marker of `dir`, or nullopt when it has no valid marker.
std::optional<std::set<std::string>> marker_listing(const fs::path& dir) {
  const fs::path marker = dir / kReportMarkerName;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return std::nullopt;
  std::string text;
  try {
    text = fit::read_input_file(marker.string(), fit::kJsonLimitBytes, "the report marker");
  } catch (const fit::InputError&) {
    return std::nullopt;
  }
  std::istringstream lines(text);
  std::string line;
  if (!std::getline(lines, line) || line != kReportMarkerLine) return std::nullopt;
  std::set<std::string> files;
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] != '#') files.insert(line);
  }
  return files;
}

// Refuses a non-empty `target` unless it is a report: a marker, and no file it does not list.
void check_ours(const fs::path& target, const std::string& out_dir) {
  std::error_code ec;
  if (fs::is_empty(target, ec) && !ec) return;
  const auto listed = marker_listing(target);
  if (!listed) {
    refuse(out_dir, std::string("is not empty and holds no ") + kReportMarkerName +
                        " (not a report washboard wrote); a report replaces --out whole, so "
                        "choose a new or empty directory");
  }
  for (const std::string& file : core::files_below(target)) {
    if (file != kReportMarkerName && !listed->count(file)) {
      refuse(out_dir, "holds " + file +
                          ", which washboard report did not write; a report replaces --out "
                          "whole, so move that file out or choose another directory");
    }
  }
}

}  // namespace

void write_report_marker(const std::string& dir) {
  std::string text = std::string(kReportMarkerLine) + "\n" +
                     "# Written by washboard report, which replaces this directory whole when "
                     "it holds only the files below.\n";
  for (const std::string& file : core::files_below(dir)) {
    if (file != kReportMarkerName) text += file + "\n";
  }
  core::write_file_atomic((fs::path(dir) / kReportMarkerName).string(), text);
}

std::string check_report_target(const std::string& out_dir, const std::vector<std::string>& inputs,
                                const std::string& cache_dir) {
  const fs::path target = resolved(out_dir);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  if (fs::is_symlink(status)) {
    refuse(out_dir, "is a symbolic link to nothing; make it point at a directory or remove it");
  }
  if (fs::exists(status) && !fs::is_directory(status)) {
    refuse(out_dir, "exists and is not a directory; --out names the report directory");
  }
  if (within(resolved("."), target)) {
    refuse(out_dir,
           "is the current directory or holds it; a report replaces --out whole, so choose "
           "a directory of its own (e.g. out/report)");
  }
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path p = resolved(input);
    if (within(p, target) || within(target, p)) {
      refuse(out_dir, "holds the input " + input +
                          "; a report replaces --out whole, so choose another directory");
    }
  }
  if (!cache_dir.empty() && within(resolved(cache_dir), target)) {
    refuse(out_dir, "holds the cache directory " + cache_dir +
                        "; a report replaces --out whole, so put --cache-dir elsewhere");
  }
  if (fs::exists(status)) check_ours(target, out_dir);
  return target.string();
}

}  // namespace washboard::app
