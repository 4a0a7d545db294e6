#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/number_text.h"

namespace washboard::render {
namespace {

const char* kMinus = "\xE2\x88\x92";

// core::fixed with a typographic minus.
std::string fixed(double v, int decimals) {
  std::string s = core::fixed(v, decimals);
  if (!s.empty() && s[0] == '-') s = kMinus + s.substr(1);
  return s;
}

int decimals_for(const std::vector<double>& values, double unit) {
  for (int d = 0; d < 12; ++d) {
    const double k = std::pow(10.0, d);
    bool ok = true;
    for (double v : values) {
      const double x = v / unit * k;
      ok = ok && std::abs(x - std::round(x)) < 1e-6 * std::max(1.0, std::abs(x));
    }
    if (ok) return d;
  }
  return 12;
}

std::vector<Tick> linear_ticks(double lo, double hi, int target) {
  std::vector<Tick> ticks;
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) return ticks;
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  static const double nice[] = {1, 2, 2.5, 5, 10};
  static const int minors[] = {5, 4, 5, 5, 5};
  double step = 10 * mag;
  int minor = 5;
  for (int i = 0; i < 5; ++i)
    if (nice[i] * mag >= raw * (1 - 1e-9)) {
      step = nice[i] * mag;
      minor = minors[i];
      break;
    }
  const double eps = 1e-9 * step;
  const double k0 = std::ceil((lo - eps) / step), k1 = std::floor((hi + eps) / step);
  std::vector<double> majors;
  for (double k = k0; k <= k1; ++k) majors.push_back(k * step == 0 ? 0.0 : k * step);
  const std::vector<std::string> labels = format_ticks(majors);
  const double mstep = step / minor;
  for (double k = std::ceil((lo - eps) / mstep); k * mstep <= hi + eps; ++k) {
    const long i = std::lround(k);
    if (i % minor == 0) continue;
    ticks.push_back({k * mstep, false, ""});
  }
  for (size_t i = 0; i < majors.size(); ++i) ticks.push_back({majors[i], true, labels[i]});
  std::sort(ticks.begin(), ticks.end(),
            [](const Tick& a, const Tick& b) { return a.value < b.value; });
  return ticks;
}

}  // namespace

namespace {

// Under two decades in view, plain numbers read better than one lonely 10^n, and on a log
// axis they must be spaced by ratio, not difference: labels at 1, 2 and 5 times the powers
// of ten (every digit when that gives fewer than three), minor ticks at the other digits.
std::vector<Tick> short_log_ticks(double lo, double hi) {
  const auto inside = [&](double v) { return v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12); };
  const int d0 = int(std::floor(std::log10(lo))), d1 = int(std::floor(std::log10(hi)));
  const auto majors_of = [&](std::initializer_list<int> digits) {
    std::vector<double> v;
    for (int d = d0; d <= d1; ++d)
      for (int m : digits)
        if (inside(m * std::pow(10.0, d))) v.push_back(m * std::pow(10.0, d));
    return v;
  };
  std::vector<double> majors = majors_of({1, 2, 5});
  if (majors.size() < 3) majors = majors_of({1, 2, 3, 4, 5, 6, 7, 8, 9});
  std::vector<Tick> ticks;
  for (double v : majors_of({1, 2, 3, 4, 5, 6, 7, 8, 9})) {
    const bool major = std::find(majors.begin(), majors.end(), v) != majors.end();
    ticks.push_back({v, major, major ? format_ticks({v}).front() : ""});
  }
  return ticks;
}

}  // namespace

std::vector<std::string> format_ticks(const std::vector<double>& values) {
  std::vector<std::string> out;
  double big = 0;
  for (double v : values) big = std::max(big, std::abs(v));
  if (big >= 1e5 || (big > 0 && big < 1e-3)) {
    for (double v : values) {
      if (v == 0) {
        out.push_back("0");
        continue;
      }
      const int e = int(std::floor(std::log10(std::abs(v)) + 1e-9));
      const double m = v / std::pow(10.0, e);
      const int d = decimals_for({m}, 1.0);
      std::string mant = fixed(m, std::min(d, 3));
      std::string exp = e < 0 ? std::string(kMinus) + std::to_string(-e) : std::to_string(e);
      out.push_back((mant == "1" ? std::string() : mant + "\xC3\x97") + "10^{" + exp + "}");
    }
    return out;
  }
  const int d = decimals_for(values, 1.0);
  for (double v : values) out.push_back(fixed(v, d));
  return out;
}

std::vector<Tick> compute_ticks(double lo, double hi, AxisScale scale, int target_major) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (scale == AxisScale::kLinear) return linear_ticks(lo, hi, target_major);
  if (!(lo > 0)) return {};
  const double l0 = std::log10(lo), l1 = std::log10(hi);
  const int d0 = int(std::ceil(l0 - 1e-9)), d1 = int(std::floor(l1 + 1e-9));
  const int decades = d1 - d0 + 1;
  if (decades < 2) return short_log_ticks(lo, hi);
  std::vector<Tick> ticks;
  const int every = std::max(1, int(std::ceil(decades / double(std::max(target_major, 2)))));
  for (int d = int(std::floor(l0)); d <= d1; ++d) {
    const double base = std::pow(10.0, d);
    if (d >= d0) {
      const bool major = (d - d0) % every == 0;
      std::string exp = d < 0 ? std::string(kMinus) + std::to_string(-d) : std::to_string(d);
      ticks.push_back({base, major, major ? "10^{" + exp + "}" : ""});
    }
    if (every == 1 && decades <= 8)
      for (int m = 2; m <= 9; ++m) {
        const double v = m * base;
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) ticks.push_back({v, false, ""});
      }
  }
  std::sort(ticks.begin(), ticks.end(),
            [](const Tick& a, const Tick& b) { return a.value < b.value; });
  return ticks;
}

}  // namespace washboard::render
