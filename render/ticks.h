#pragma once

#include <string>
#include <vector>

namespace washboard::render {

enum class AxisScale { kLinear, kLog10 };

struct Tick {
  double value = 0;
  bool major = true;
  std::string label;  // markup; empty for minor ticks
};

// Major ticks at 1, 2, 2.5 or 5 times a power of ten (about target_major of them) with
// minor ticks between; on a log axis, majors at powers of ten labelled 10^n (every k-th
// decade on a wide range), minors at 2..9. lo < hi, and lo > 0 on a log axis. Ticks lie
// within [lo, hi].
std::vector<Tick> compute_ticks(double lo, double hi, AxisScale scale, int target_major = 6);

// Labels for equally spaced values: the fewest decimals that tell them apart, a true minus
// sign, and a x10^n form for very large or very small magnitudes.
std::vector<std::string> format_ticks(const std::vector<double>& values);

}  // namespace washboard::render
