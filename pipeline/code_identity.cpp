#include "pipeline/code_identity.h"

#include "core/version.h"
#include "fit_code_identity.h"  // generated (pipeline/CMakeLists.txt)
#include "sim_code_identity.h"  // generated (pipeline/CMakeLists.txt)

namespace washboard::app {

const std::string& sim_code_identity() {
  static const std::string identity =
      std::string("washboard ") + core::program_version() + " sim " + WASHBOARD_SIM_CODE_IDENTITY;
  return identity;
}

const std::string& fit_code_identity() {
  static const std::string identity =
      std::string("washboard ") + core::program_version() + " fit " + WASHBOARD_FIT_CODE_IDENTITY;
  return identity;
}

}  // namespace washboard::app
