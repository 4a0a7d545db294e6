// Numbers as text, both ways: the one parser of a number in a data file and the formatters of
// numbers in messages, file names and prose. What is the report's own policy (an uncertainty to
// two significant digits, powers of ten in prose) is in report/number_format.h.
#pragma once

#include <string>
#include <string_view>

namespace washboard::core {

// How a token read as a double turned out.
enum class ParseStatus {
  kOk,          // the whole token is a number (non-finite ones included: "nan", "inf")
  kNotANumber,  // empty, or not a decimal number to its end
  kOutOfRange,  // a number, but beyond what a double holds (1e400, 1e-400)
};

// `s` as a double, the whole of it, with an optional leading '+' (std::from_chars, so the
// same on every platform and locale). "nan" and "inf" parse: callers refuse non-finite values
// with their own message.
ParseStatus parse_double(std::string_view s, double& out);

// The end of a message refusing `token`: "is not a number: 'x'" or "is out of range of a
// double: '1e400'" (the token as core::quoted_token shows it: control bytes escaped).
std::string number_refusal(ParseStatus status, std::string_view token);

// One number through a printf format with one double conversion ("%.3g", "%.10g", "%g kg").
std::string formatted(const char* format, double value);

// `value` with `decimals` places in fixed notation (negative: none); a value that rounds to
// zero has no sign ("0.00", never "-0.00").
std::string fixed(double value, int decimals);

// The shortest text that reads back as the same double (std::to_chars): the same on every
// machine; "?" if it does not fit (it always does).
std::string shortest(double value);

}  // namespace washboard::core
