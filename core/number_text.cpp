#include "core/number_text.h"

#include <charconv>
#include <cstdio>

#include "core/message_text.h"

namespace washboard::core {

ParseStatus parse_double(std::string_view s, double& out) {
  if (s.empty()) return ParseStatus::kNotANumber;
  if (s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ptr != s.data() + s.size()) return ParseStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return ParseStatus::kOutOfRange;
  return ec == std::errc() ? ParseStatus::kOk : ParseStatus::kNotANumber;
}

std::string number_refusal(ParseStatus status, std::string_view token) {
  if (status == ParseStatus::kOutOfRange)
    return "is out of range of a double: " + quoted_token(token);
  return "is not a number: " + quoted_token(token);
}

std::string formatted(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals < 0 ? 0 : decimals, value);
  std::string s = text;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    if (s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  }
  return s;
}

std::string shortest(double value) {
  char text[32];
  const auto [ptr, ec] = std::to_chars(text, text + sizeof text, value);
  return ec == std::errc() ? std::string(text, ptr) : std::string("?");
}

}  // namespace washboard::core
