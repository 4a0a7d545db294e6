// Numbers as a scientist writes them in prose and tables: an uncertainty with two significant
// digits, its value rounded to the same decimal place (0.1607 ± 0.0013, not 0.1607 ±
// 0.001312). Files (JSON, CSV) keep full precision; only the page uses these. The report's
// policy only: parsing and plain formatting are core/number_text.h.
#pragma once

#include <string>
#include <vector>

#include "core/number_text.h"

namespace washboard::report {

// A value and its uncertainty as two strings with the same decimals, e.g. {"5.8", "2.6"};
// very large or small magnitudes share one power of ten: {"1.23", "0.45", -6} for
// (1.23 ± 0.45)·10⁻⁶. Non-finite or non-positive sigma: the value alone ("%.4g") and "n/a".
struct RoundedPair {
  std::string value, sigma;
  int exponent = 0;  // both are to be read times 10^exponent
};
RoundedPair round_to_uncertainty(double value, double sigma);

// "5.8 ± 2.6", "(1.23 ± 0.45)·10⁻⁶"; "n/a" for a non-finite value, "v (σ n/a)" without sigma.
std::string with_uncertainty(double value, double sigma);

// An uncertainty alone, to two significant digits ("0.0013", "19", "1.2·10⁻⁸").
std::string uncertainty(double sigma);

// Numbers as the tables print them (4 significant digits; "n/a" when not finite), so tests
// can compare a table cell with the value in a JSON file.
std::string table_number(double value);

// One number through a printf format ("%g", "%.2f"): core/number_text.h's.
using core::formatted;

// A number in prose with its power of ten written out: 2·10⁻³, 1.5·10⁴, 0.7 (the mantissa
// through `mantissa_format`; no power of ten between 0.1 and 1000).
std::string prose_number(double value, const char* mantissa_format = "%g");

// A road time as the page writes it: "0.5 h", "2 h" from half an hour up, else "10 min".
std::string duration_text(double t_s);

// "a; b; c": the parts with `separator` between them.
std::string joined(const std::vector<std::string>& parts, const char* separator = "; ");

}  // namespace washboard::report
