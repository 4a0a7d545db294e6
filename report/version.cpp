#include "report/version.h"

namespace washboard::report {

const char* program_version() {
  return WASHBOARD_VERSION;
}

}  // namespace washboard::report
