// libFuzzer target: the road profile reader. Every input must give an evenly spaced
// profile of at least 64 finite heights, or a profile::InputError; anything else (another
// exception, a crash, a sanitizer report) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "profile/profile_data.h"

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const bool resample : {false, true}) {
    washboard::profile::ProfileReadOptions options;
    options.resample = resample;
    try {
      const auto d = washboard::profile::parse_profile(text, "fuzz.txt", options);
      require(d.height_m.size() >= washboard::profile::kMinPoints);
      require(std::isfinite(d.start_m));
      require(d.spacing_m > 0);
      for (const double z : d.height_m) require(std::isfinite(z));
    } catch (const washboard::profile::InputError& e) {
      require(e.what()[0] != '\0');
    }
  }
  return 0;
}
