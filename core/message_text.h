// Text that quotes what a user gave (a token of a data file) inside a one-line message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace washboard::core {

// `s` in single quotes, at most `shown` bytes of it ("...'" after a cut), control bytes and
// DEL written \xNN: a NUL would end the message where what() is read as a C string, and a
// newline would break the one-line error contract.
std::string quoted_token(std::string_view s, std::size_t shown = 40);

}  // namespace washboard::core
