#include "report/number_format.h"

#include <cmath>

namespace washboard::report {
namespace {

// Fixed notation between these decimal places; outside, a shared power of ten.
constexpr int kMostDecimals = 6;
constexpr double kLargest = 1e6;

using core::fixed;

// Decimal places that leave `sigma` two significant digits, after its own rounding (9.96
// rounds to 10: two digits at one place fewer).
int decimals_for(double sigma) {
  int d = 1 - static_cast<int>(std::floor(std::log10(sigma)));
  const double scale = std::pow(10.0, d);
  if (std::round(sigma * scale) >= 100) --d;
  return d;
}

double round_at(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

std::string superscript(int n) {
  static const char* const digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = n < 0 ? "⁻" : "";
  const std::string plain = std::to_string(n < 0 ? -n : n);
  for (char c : plain) s += digits[c - '0'];
  return s;
}

std::string times_ten_to(int exponent) {
  return "·10" + superscript(exponent);
}

}  // namespace

RoundedPair round_to_uncertainty(double value, double sigma) {
  if (!std::isfinite(value)) return {"n/a", "n/a", 0};
  if (!(std::isfinite(sigma) && sigma > 0)) {
    return {formatted("%.4g", value), "n/a", 0};
  }
  const double magnitude = std::max(std::fabs(value), sigma);
  int d = decimals_for(sigma);
  if (d <= kMostDecimals && magnitude < kLargest) {
    return {fixed(round_at(value, d), d), fixed(round_at(sigma, d), d), 0};
  }
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  const double scale = std::pow(10.0, -exponent);
  d = decimals_for(sigma * scale);
  return {fixed(round_at(value * scale, d), d), fixed(round_at(sigma * scale, d), d), exponent};
}

std::string with_uncertainty(double value, double sigma) {
  const RoundedPair r = round_to_uncertainty(value, sigma);
  if (r.value == "n/a") return "n/a";
  if (r.sigma == "n/a") return r.value + " (σ n/a)";
  if (r.exponent == 0) return r.value + " ± " + r.sigma;
  return "(" + r.value + " ± " + r.sigma + ")" + times_ten_to(r.exponent);
}

std::string uncertainty(double sigma) {
  if (!(std::isfinite(sigma) && sigma > 0)) return std::isfinite(sigma) ? "0" : "n/a";
  const RoundedPair r = round_to_uncertainty(0.0, sigma);
  return r.exponent == 0 ? r.sigma : r.sigma + times_ten_to(r.exponent);
}

std::string table_number(double value) {
  if (!std::isfinite(value)) return "n/a";
  return formatted("%.4g", value);
}

std::string prose_number(double value, const char* mantissa_format) {
  if (!std::isfinite(value) || value == 0) return formatted(mantissa_format, value);
  const double magnitude = std::fabs(value);
  if (magnitude >= 0.1 && magnitude < 1000) return formatted(mantissa_format, value);
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  return formatted(mantissa_format, value / std::pow(10.0, exponent)) + times_ten_to(exponent);
}

std::string duration_text(double t_s) {
  return t_s >= 1800 ? formatted("%g", t_s / 3600) + " h" : formatted("%g", t_s / 60) + " min";
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

}  // namespace washboard::report
