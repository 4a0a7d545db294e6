#include "fit/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fit/input_error.h"

namespace washboard::fit {

namespace {

std::string limit_text(std::size_t bytes) {
  if (bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Closes on every path out of read_input_file, errors included.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_input_file(const std::string& path, std::size_t limit_bytes,
                            const std::string& what) {
  const Descriptor in{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  auto fail = [&](int error) {
    throw InputError(path, 0, "cannot read " + what + ": " + std::strerror(error));
  };
  if (in.fd < 0) fail(errno);
  auto too_large = [&] {
    throw InputError(path, 0, what + " is larger than the " + limit_text(limit_bytes) + " limit");
  };
  // A regular file says its size: refused without reading a byte.
  struct stat st {};
  if (::fstat(in.fd, &st) == 0 && S_ISREG(st.st_mode) &&
      static_cast<std::uintmax_t>(st.st_size) > limit_bytes) {
    too_large();
  }
  // Anything else (/dev/zero, a FIFO) is read until limit + 1 bytes: one byte past the
  // limit proves it too large without reading the rest, which may never end.
  std::string text;
  std::vector<char> chunk(std::size_t{1} << 20);
  while (text.size() <= limit_bytes) {
    const std::size_t want = std::min(chunk.size(), limit_bytes + 1 - text.size());
    const ssize_t n = ::read(in.fd, chunk.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(errno);
    if (n == 0) return text;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  too_large();
  return text;  // not reached: too_large throws
}

}  // namespace washboard::fit
