#include "core/message_text.h"

#include <cstdio>

namespace washboard::core {

std::string quoted_token(std::string_view s, std::size_t shown) {
  std::string out = "'";
  for (const char ch : s.substr(0, shown)) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= ' ' && u != 0x7f) {
      out += ch;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
  }
  return out + (s.size() > shown ? "...'" : "'");
}

}  // namespace washboard::core
