#pragma once

#include <cstdint>
#include <string_view>

namespace washboard::render {

struct Color {
  float r = 0, g = 0, b = 0, a = 1;

  static Color rgb(std::uint32_t hex, float alpha = 1.0f) {
    return {((hex >> 16) & 255) / 255.0f, ((hex >> 8) & 255) / 255.0f, (hex & 255) / 255.0f, alpha};
  }
  Color with_alpha(float alpha) const { return {r, g, b, alpha}; }
  // Mixes towards white: t = 0 keeps the colour, t = 1 gives white.
  Color lighter(float t) const { return {r + (1 - r) * t, g + (1 - g) * t, b + (1 - b) * t, a}; }
  bool operator==(const Color&) const = default;
};

namespace colors {
inline const Color black{0, 0, 0, 1};
inline const Color white{1, 1, 1, 1};
inline const Color grey = Color::rgb(0x808080);
inline const Color light_grey = Color::rgb(0xc8c8c8);
}  // namespace colors

// Okabe-Ito, black left out (it is the frame colour): distinguishable with every common
// form of colour blindness. Index wraps around.
Color categorical(int index);

enum class Colormap { kViridis, kBlueRed };

// t in [0, 1] (clamped; NaN gives grey). Viridis is perceptually uniform for a continuous
// value; BlueRed (ColorBrewer RdBu, reversed) is diverging, for signed values around 0.
Color colormap(Colormap map, double t);

}  // namespace washboard::render
