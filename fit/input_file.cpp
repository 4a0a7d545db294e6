#include "fit/input_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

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
  if (in.fd < 0) throw InputError(path, 0, "cannot read " + what + ": " + std::strerror(errno));
  std::string text;
  constexpr std::size_t kChunk = 1 << 16;
  // Stops at limit + 1: one byte past the limit proves the file too large without reading
  // the rest (which, for /dev/zero, never ends).
  while (text.size() <= limit_bytes) {
    const std::size_t old = text.size();
    const std::size_t want = std::min(kChunk, limit_bytes + 1 - old);
    text.resize(old + want);
    const ssize_t n = ::read(in.fd, text.data() + old, want);
    if (n < 0) {
      if (errno == EINTR) {
        text.resize(old);
        continue;
      }
      throw InputError(path, 0, "cannot read " + what + ": " + std::strerror(errno));
    }
    text.resize(old + static_cast<std::size_t>(n));
    if (n == 0) return text;
  }
  throw InputError(path, 0, what + " is larger than the " + limit_text(limit_bytes) + " limit");
}

}  // namespace washboard::fit
