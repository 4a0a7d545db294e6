#include "sim/parameters.h"

namespace washboard::sim {

const char* to_string(Method method) {
  switch (method) {
    case Method::kMacCormack:
      return "maccormack";
    case Method::kHeunCentral:
      return "heun-central";
    case Method::kQuasiStatic:
      return "quasi-static";
    case Method::kCharacteristics:
      return "characteristics";
  }
  return "maccormack";
}

}  // namespace washboard::sim
