// toml++ 3.3.0 classifies non-ASCII whitespace with a lookup whose default branch is
// __builtin_unreachable() (upstream issues #190 and #295): UBSan reports it when toml++ is
// compiled into an instrumented program. This program checks what the Debian-built library
// the program links actually does with every code point in the places the parser asks
// "is this whitespace?": it must throw parse_error or parse, never crash or hang.
#include <cstdio>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace {

std::string utf8(char32_t c) {
  std::string s;
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
  return s;
}

}  // namespace

int main() {
  long parsed = 0, refused = 0;
  // Above U+FEFF the lookup returns before the faulty switch: the BMP covers it.
  for (char32_t c = 0xA0; c <= 0xFFFF; ++c) {
    if (c >= 0xD800 && c <= 0xDFFF) continue;
    const std::string u = utf8(c);
    for (const std::string& doc : {"value = 1 " + u + "\n", u + " = 1\n", "[a" + u + "]\n",
                                   "s = \"\"\"\\\n" + u + "\"\"\"\n"}) {
      try {
        (void)toml::parse(std::string_view(doc), std::string_view("check"));
        ++parsed;
      } catch (const toml::parse_error&) {
        ++refused;
      }
    }
  }
  std::printf("toml++: %ld documents parsed, %ld refused with a parse error\n", parsed, refused);
  return 0;
}
