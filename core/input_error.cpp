#include "core/input_error.h"

#include <utility>

namespace washboard::core {

namespace {
std::string compose(const std::string& file, int line, const std::string& msg) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + msg;
  return file + ": " + msg;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string msg)
    : std::invalid_argument(compose(file, line, msg)),
      file_(std::move(file)),
      line_(line),
      msg_(std::move(msg)) {}

}  // namespace washboard::core
