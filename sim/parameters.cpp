#include "sim/parameters.h"

#include <sstream>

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

std::string range_refusal(const std::string& key, double v, const Range& range) {
  const auto text = [](double x) {
    std::ostringstream out;
    out.precision(12);
    out << x;
    return out.str();
  };
  const bool above = range.lo_open ? v > range.lo : v >= range.lo;
  const bool below = range.hi_open ? v < range.hi : v <= range.hi;
  if (above && below && std::isfinite(v)) return "";
  std::string rule;
  if (std::isinf(range.hi)) {
    rule = (range.lo_open ? "> " : ">= ") + text(range.lo);
  } else {
    rule = std::string("in ") + (range.lo_open ? "(" : "[") + text(range.lo) + ", " +
           text(range.hi) + (range.hi_open ? ")" : "]");
  }
  if (std::isinf(v)) rule = "finite";
  return key + " must be " + rule + " (got " + text(v) + ")";
}

}  // namespace washboard::sim
