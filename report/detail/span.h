// The range of a finding's values ("0.0223–0.0234"): how many, the least and the greatest.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

namespace washboard::report::detail {

struct Span {
  std::size_t n = 0;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    ++n;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  // "a–b" with each end written by `f`, or one number where both ends write the same.
  std::string text(const std::function<std::string(double)>& f) const {
    const std::string a = f(lo), b = f(hi);
    return a == b ? a : a + "–" + b;
  }
};

}  // namespace washboard::report::detail
