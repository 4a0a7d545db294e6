// libFuzzer target: the TOML configuration loader with its validation, through the public
// load_config(path, ...). The input goes to an anonymous in-memory file (memfd) named by
// /proc/self/fd/N, so that no entry point is added for the fuzzer and nothing touches disk.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_config_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("washboard-fuzz.toml", 0);
  washboard::fuzz::require(fd >= 0);
  washboard::fuzz::require(::ftruncate(fd, 0) == 0);
  washboard::fuzz::require(::pwrite(fd, data, size, 0) == static_cast<ssize_t>(size));
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    washboard::fuzz::check_loaded(washboard::app::load_config(path, {}));
  } catch (const washboard::app::ConfigError& e) {
    washboard::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}
