#include "fit/input_error.h"

namespace washboard::fit {

std::string count_noun(long n, std::string_view singular, std::string_view plural) {
  std::string noun(n == 1 ? singular : plural.empty() ? singular : plural);
  if (n != 1 && plural.empty()) noun += 's';
  return std::to_string(n) + " " + noun;
}

}  // namespace washboard::fit
