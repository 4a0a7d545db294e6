#include "core/version.h"

#include <fstream>
#include <sstream>

#include "core/sha256.h"

namespace washboard::core {

const char* program_version() {
  return WASHBOARD_VERSION;
}

const std::string& cache_identity() {
  static const std::string identity = [] {
    std::string id = std::string("washboard ") + program_version();
    std::ifstream exe("/proc/self/exe", std::ios::binary);
    if (exe) {
      std::ostringstream bytes;
      bytes << exe.rdbuf();
      id += " exe " + sha256_hex(bytes.str());
    }
    return id;
  }();
  return identity;
}

}  // namespace washboard::core
