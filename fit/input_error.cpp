#include "fit/input_error.h"

namespace washboard::fit {

namespace {
std::string compose(const std::string& file, int line, const std::string& msg) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + msg;
  return file + ": " + msg;
}
}  // namespace

std::string count_noun(long n, std::string_view singular, std::string_view plural) {
  std::string noun(n == 1 ? singular : plural.empty() ? singular : plural);
  if (n != 1 && plural.empty()) noun += 's';
  return std::to_string(n) + " " + noun;
}

InputError::InputError(std::string file, int line, std::string msg)
    : std::runtime_error(compose(file, line, msg)),
      file_(std::move(file)),
      line_(line),
      msg_(std::move(msg)) {}

}  // namespace washboard::fit
