// An output directory that a command writes whole and replaces whole (`report --out DIR`,
// `compare --out DIR`), and the marker that proves a directory is one washboard wrote and
// nobody changed since (docs/architecture.md §9).
//
// Files of names a command chooses inside a directory that may hold anything else (`sim`,
// `sweep`, `fit`, `profile`) are the other kind of output: core/owned_files.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace washboard::core {

// Which command's directory: the marker's name and first line. A directory of one kind is
// never replaced by the other (a compare page does not replace a report).
struct DirectoryKind {
  const char* command;      // "washboard report", in messages
  const char* marker_name;  // the marker file at the top of the directory
  const char* marker_line;  // the marker's first line
};

inline constexpr DirectoryKind kReportDirectory{"washboard report", ".washboard-report",
                                                "washboard report directory, format 2"};
inline constexpr DirectoryKind kCompareDirectory{"washboard compare", ".washboard-compare",
                                                 "washboard compare directory, format 1"};

// Whether `inner` is `outer` or lies inside it, component by component (both absolute and
// normal; a trailing separator of `outer` is ignored). Inline: compare's reader, built alone
// into a fuzz target, uses it too.
inline bool path_within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// Writes the marker into a finished tree `dir` (the staging directory, before it is renamed
// into place): its first line is kind.marker_line, then "<sha256> <size> <path>" for every
// file below `dir`, path relative with '/' separators.
void write_directory_marker(const std::string& dir, const DirectoryKind& kind);

// The directory a write to `out_dir` really replaces: `out_dir` with its symbolic links
// followed (a link is kept and its target replaced). Throws OutputRefused (exit status 2),
// one line saying why and what to do, unless that directory is absent, empty, or holds
// kind's marker and nothing but the files it lists, each of the size and SHA-256 listed
// (so a marker copied or forged beside anyone else's files proves nothing). Refused too:
// a link to nothing, a non-directory, the current directory or one that holds it, one
// that holds, is, or lies inside one of `inputs` (files or directories the command reads),
// and one that holds `cache_dir`.
std::string check_directory_target(const std::string& out_dir, const DirectoryKind& kind,
                                   const std::vector<std::string>& inputs,
                                   const std::string& cache_dir);

}  // namespace washboard::core
