// Reading the files of a report for `washboard compare`: the reports compared may come from
// anyone (a CI artefact, a colleague's upload), so every path their summary.json names must
// resolve inside the report, only regular files are read, each within a size limit, and a
// stop request (SIGINT, SIGTERM) is honoured between pieces.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace washboard::report::detail {

// The limits compare states (docs/architecture.md §4.6).
inline constexpr std::size_t kReportJsonLimitBytes = std::size_t{16} << 20;  // summary, fit
inline constexpr std::size_t kReportDataLimitBytes = std::size_t{64} << 20;  // CSV, TOML
inline constexpr std::size_t kFigureLimitBytes = std::size_t{64} << 20;      // one PNG file
inline constexpr long long kFigureLimitPixels = 25'000'000;  // one figure, e.g. 5000 x 5000

class ReportReader {
 public:
  // `root`: the report directory (it must exist); its links are followed once, here.
  explicit ReportReader(const std::filesystem::path& root);

  const std::filesystem::path& root() const { return root_; }

  // The contents of `relative` (a path as summary.json names it, e.g. figures/fig03.png),
  // or nullopt when no file is there. Throws CompareInputError, one line naming the file,
  // when the path is absolute, climbs out with "..", or leads outside the report through a
  // symbolic link; when it is not a regular file (a FIFO would block, a device never end);
  // when it is larger than `limit_bytes`; or when it cannot be read.
  std::optional<std::string> read(const std::string& relative, std::size_t limit_bytes) const;

 private:
  std::filesystem::path root_;  // canonical
};

// A report's summary.json as compare needs it: an object with a "figures" list whose every
// entry has a "file" string. Throws CompareInputError naming `name` otherwise.
nlohmann::json parse_summary_json(std::string_view text, const std::string& name);

// Reads a file the user named (a summary.json given as BASELINE or NEW) with the same rules
// but for confinement: a regular file within `limit_bytes`. Throws CompareInputError.
std::string read_named_file(const std::filesystem::path& path, std::size_t limit_bytes);

}  // namespace washboard::report::detail
