#include "report/detail/report_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/interrupt.h"
#include "core/replaced_directory.h"
#include "report/compare.h"

namespace washboard::report::detail {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const fs::path& path, const std::string& why) {
  throw CompareInputError(path.string() + ": " + why);
}

struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads the regular file `path` whole. O_NONBLOCK: a FIFO opened to be refused does not wait
// for a writer first.
std::string read_regular(const fs::path& path, std::size_t limit_bytes) {
  const Descriptor in{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (in.fd < 0) refuse(path, std::string("cannot read: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(in.fd, &st) != 0) refuse(path, std::string("cannot read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    refuse(path,
           "is not a regular file (a directory, FIFO, device or socket); compare reads only "
           "the regular files a report holds");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > limit_bytes) {
    refuse(path, "is " + std::to_string(st.st_size) + " bytes, larger than compare's limit of " +
                     std::to_string(limit_bytes >> 20) + " MiB for it");
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  std::vector<char> chunk(std::size_t{1} << 20);
  // A file that grows while read is cut at the limit, not followed.
  while (text.size() <= limit_bytes) {
    core::throw_if_interrupted();
    const ssize_t n = ::read(in.fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) refuse(path, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) return text;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  refuse(path, "grew past compare's limit of " + std::to_string(limit_bytes >> 20) +
                   " MiB while it was read");
}

}  // namespace

ReportReader::ReportReader(const fs::path& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec) refuse(root, "cannot be opened: " + ec.message());
}

std::optional<std::string> ReportReader::read(const std::string& relative,
                                              std::size_t limit_bytes) const {
  const fs::path given(relative);
  const fs::path normal = given.lexically_normal();
  if (relative.empty() || given.is_absolute() || given.has_root_name() ||
      (!normal.empty() && *normal.begin() == "..")) {
    refuse(root_, "names \"" + relative +
                      "\", which is not a path inside the report (absolute, or climbing out "
                      "with ..); compare reads only the report's own files");
  }
  const fs::path path = root_ / normal;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return std::nullopt;
    refuse(path, std::string("cannot read: ") + std::strerror(errno));
  }
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  if (ec) refuse(path, "is a symbolic link to nothing (" + ec.message() + ")");
  if (!core::path_within(real, root_)) {
    refuse(path, "leads outside the report (to " + real.string() +
                     "); compare reads only the report's own files");
  }
  return read_regular(real, limit_bytes);
}

nlohmann::json parse_summary_json(std::string_view text, const std::string& name) {
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw CompareInputError(name + ": malformed JSON (" + e.what() + ")");
  }
  if (!summary.is_object() || !summary.contains("figures") || !summary["figures"].is_array())
    throw CompareInputError(name + ": not a washboard summary.json (no \"figures\" list)");
  for (const nlohmann::json& f : summary["figures"])
    if (!f.is_object() || !f.contains("file") || !f["file"].is_string())
      throw CompareInputError(name + ": a figure without a \"file\" name");
  return summary;
}

std::string read_named_file(const fs::path& path, std::size_t limit_bytes) {
  return read_regular(path, limit_bytes);
}

}  // namespace washboard::report::detail
