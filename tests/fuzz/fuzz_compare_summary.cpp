// libFuzzer target: a summary.json as `washboard compare` reads it from a report it did not
// write, and every figure path it names, read through the report's confined reader. Every
// input must give a summary whose figures all have a file name, or a CompareInputError;
// every path must be read only from inside the report (the reader's root holds a figure, a
// link out of it and a FIFO), or refused with a CompareInputError. Anything else (another
// exception, a crash, a sanitizer report, a read outside the root, a hang on the FIFO) is a
// bug.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "report/compare.h"
#include "report/detail/report_reader.h"

namespace fs = std::filesystem;
namespace wd = washboard::report::detail;

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

// A report directory made once: figures/a.png (3 bytes), figures/out -> the parent's secret,
// figures/fifo, and a secret beside the report that no path may reach.
const fs::path& root() {
  static const fs::path dir = [] {
    const fs::path base = fs::temp_directory_path() / ("fuzz-compare-" + std::to_string(::getpid()));
    fs::create_directories(base / "report" / "figures");
    std::ofstream(base / "report" / "figures" / "a.png") << "png";
    std::ofstream(base / "secret") << "secret";
    std::error_code ec;
    fs::create_symlink(base / "secret", base / "report" / "figures" / "out", ec);
    ::mkfifo((base / "report" / "figures" / "fifo").c_str(), 0600);
    return base / "report";
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json summary;
  try {
    summary = wd::parse_summary_json(text, "summary.json");
  } catch (const washboard::report::CompareInputError& e) {
    require(e.what()[0] != '\0');
    return 0;
  }
  require(summary.is_object() && summary["figures"].is_array());
  const wd::ReportReader reader(root());
  for (const nlohmann::json& f : summary["figures"]) {
    require(f["file"].is_string());
    try {
      const auto bytes = reader.read(f["file"].get<std::string>(), 1 << 10);
      require(!bytes || *bytes == "png");  // the one regular file inside the report
    } catch (const washboard::report::CompareInputError& e) {
      require(e.what()[0] != '\0');
    }
  }
  return 0;
}
