#include "pipeline/code_identity.h"

#include "core/version.h"
#include "sim_code_identity.h"  // generated (pipeline/CMakeLists.txt)

namespace washboard::app {

const std::string& sim_code_identity() {
  static const std::string identity =
      std::string("washboard ") + core::program_version() + " sim " + WASHBOARD_SIM_CODE_IDENTITY;
  return identity;
}

}  // namespace washboard::app
