// The report's target directory: what `washboard report --out DIR` may replace, and the
// marker that proves a directory is a report this program wrote (docs/architecture.md §9).
#pragma once

#include <string>
#include <vector>

namespace washboard::app {

// A report directory holds this file, written last into every report: its first line is
// kReportMarkerLine, then the list of the files the report wrote. A directory is replaced
// by a new report only when it is absent, empty, or holds this marker and nothing else than
// the files it lists: a directory of anyone else's files is never emptied.
inline constexpr const char* kReportMarkerName = ".washboard-report";
inline constexpr const char* kReportMarkerLine = "washboard report directory, format 1";

// Writes the marker into a finished report tree `dir`, listing every file in it.
void write_report_marker(const std::string& dir);

// The directory a report to `out_dir` really replaces: `out_dir` with its symbolic links
// followed (a link is kept and its target replaced). Throws ConfigError (exit status 2),
// one line saying why and what to do, when that directory may hold anything not written by
// washboard report (see kReportMarkerName), is or holds the current directory, holds or is
// one of `inputs` (the configuration, data and recipe files), or holds `cache_dir`.
std::string check_report_target(const std::string& out_dir, const std::vector<std::string>& inputs,
                                const std::string& cache_dir);

}  // namespace washboard::app
