// libFuzzer target: a figure PNG as `washboard compare` decodes it from a report it did not
// write, with compare's pixel limit. Every input must give an image of at most the limit's
// pixels whose RGBA buffer matches its size, or a RenderError; anything else (another
// exception, a crash, a sanitizer report, an allocation past the limit) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "render/error.h"
#include "render/image.h"

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

// Smaller than compare's 25 million: the fuzzer's memory limit is 2 GB, and the limit's
// check is the same code whatever its value.
constexpr long long kLimitPixels = 4'000'000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const washboard::render::Image im = washboard::render::decode_png(bytes, "fuzz.png", kLimitPixels);
    require(im.width > 0 && im.height > 0);
    require(static_cast<long long>(im.width) * im.height <= kLimitPixels);
    require(im.rgba.size() == static_cast<std::size_t>(im.width) * im.height * 4);
    (void)im.pixel_sha256();
  } catch (const washboard::render::RenderError& e) {
    require(e.what()[0] != '\0');
  }
  return 0;
}
