#include "render/color.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace washboard::render {

Color categorical(int index) {
  static const std::array<std::uint32_t, 7> okabe_ito = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                                                         0xCC79A7, 0x56B4E9, 0xF0E442};
  const int n = static_cast<int>(okabe_ito.size());
  return Color::rgb(okabe_ito[((index % n) + n) % n]);
}

namespace {

template <size_t N>
Color interpolate(const std::array<std::uint32_t, N>& stops, double t) {
  const double pos = t * (N - 1);
  const size_t i = std::min(static_cast<size_t>(pos), N - 2);
  const float f = static_cast<float>(pos - double(i));
  const Color a = Color::rgb(stops[i]), b = Color::rgb(stops[i + 1]);
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 1};
}

}  // namespace

Color colormap(Colormap map, double t) {
  if (!std::isfinite(t)) return colors::grey;
  t = std::clamp(t, 0.0, 1.0);
  // Viridis at nine points (matplotlib's table at i/8): linear interpolation between them
  // keeps it monotonic in lightness, which is what matters for reading values.
  static const std::array<std::uint32_t, 9> viridis = {
      0x440154, 0x472c7a, 0x3b518b, 0x2c718e, 0x21908d, 0x27ad81, 0x5cc863, 0xaadc32, 0xfde725};
  static const std::array<std::uint32_t, 11> blue_red = {0x053061, 0x2166ac, 0x4393c3, 0x92c5de,
                                                         0xd1e5f0, 0xf7f7f7, 0xfddbc7, 0xf4a582,
                                                         0xd6604d, 0xb2182b, 0x67001f};
  return map == Colormap::kViridis ? interpolate(viridis, t) : interpolate(blue_red, t);
}

}  // namespace washboard::render
