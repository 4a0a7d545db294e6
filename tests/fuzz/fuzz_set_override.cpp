// libFuzzer target: the --set KEY=VALUE parser. Each line of the input is one --set
// argument, applied over the built-in defaults in order, as the command line would.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_config_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::size_t start = 0;
  while (start <= text.size() && overrides.size() < 64) {
    const std::size_t nl = text.find('\n', start);
    overrides.emplace_back(text.substr(start, nl == text.npos ? text.npos : nl - start));
    if (nl == text.npos) break;
    start = nl + 1;
  }
  try {
    washboard::fuzz::check_loaded(washboard::app::load_config("", overrides));
  } catch (const washboard::app::ConfigError& e) {
    washboard::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}
