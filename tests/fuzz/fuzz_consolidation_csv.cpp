// libFuzzer target: the consolidation CSV reader. Every input must give a Dataset that
// keeps the reader's promises, or an InputError; anything else (another exception, a
// crash, a sanitizer report) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fit/consolidation_data.h"
#include "fit/input_error.h"

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const washboard::fit::Dataset ds = washboard::fit::parse_consolidation_csv(text, "fuzz.csv");
    require(!ds.loads.empty());
    require(std::isfinite(ds.specimen_diameter_m) && ds.specimen_diameter_m > 0);
    for (const auto& load : ds.loads) {
      require(std::isfinite(load.mass_kg) && load.mass_kg > 0);
      require(!load.readings.empty());
      double previous = 0;
      for (const auto& r : load.readings) {
        require(std::isfinite(r.time_s) && r.time_s > previous);
        require(std::isfinite(r.settlement_mm) && r.settlement_mm <= 0);
        require(r.line > 0);
        previous = r.time_s;
      }
    }
  } catch (const washboard::fit::InputError& e) {
    require(e.what()[0] != '\0');
  }
  return 0;
}
