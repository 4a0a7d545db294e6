#include "core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/input_error.h"

namespace washboard::core {

namespace {

std::string limit_text(std::size_t bytes) {
  if (bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Closes on every path out of read_input_chunks, errors included.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void read_input_chunks(const std::string& path, std::size_t limit_bytes, const std::string& what,
                       std::size_t chunk_bytes, const std::function<void(std::string_view)>& take) {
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
  if (::fstat(in.fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail(EISDIR);
    if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > limit_bytes) too_large();
  }
  std::vector<char> chunk(std::max<std::size_t>(chunk_bytes, 1));
  std::size_t total = 0;
  while (total <= limit_bytes) {
    const std::size_t want = std::min(chunk.size(), limit_bytes + 1 - total);
    const ssize_t n = ::read(in.fd, chunk.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(errno);
    if (n == 0) return;
    total += static_cast<std::size_t>(n);
    if (total > limit_bytes) break;
    take(std::string_view(chunk.data(), static_cast<std::size_t>(n)));
  }
  too_large();
}

std::string read_input_file(const std::string& path, std::size_t limit_bytes,
                            const std::string& what) {
  std::string text;
  read_input_chunks(path, limit_bytes, what, kMiB, [&](std::string_view data) { text += data; });
  return text;
}

}  // namespace washboard::core
