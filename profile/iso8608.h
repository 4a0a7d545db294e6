// Road roughness classes of ISO 8608 from a displacement PSD (docs/architecture.md §4.7).
//
// ISO 8608 models a road as Gd(n) = Gd(n0) (n / n0)^-w with n0 = 0.1 cycles/m and w = 2;
// class i (A = 0 .. H = 7) is centred on Gd(n0) = 16 * 4^i * 1e-6 m^3 and reaches half-way
// (geometrically) to its neighbours: A below 32e-6 m^3, H from 131072e-6 m^3 up.
#pragma once

#include <optional>
#include <string>

#include "profile/spectrum.h"

namespace washboard::profile {

inline constexpr double kIsoN0_cycles_per_m = 0.1;
inline constexpr double kIsoWaviness = 2.0;
// Gd(n0) is fitted over n0 / 2 .. 2 n0: two octaves about n0, below the washboard band
// (pitches under a metre) so that a corrugation does not pass for roughness.
inline constexpr double kIsoFitLow_cycles_per_m = 0.05;
inline constexpr double kIsoFitHigh_cycles_per_m = 0.2;
inline constexpr int kIsoMinFitBins = 3;

// Centre of class `index` (0 = A .. 7 = H) [m^3].
double iso_class_centre_m3(int index);
// Lower and upper bounds of class `index` [m^3] (A from 0, H up to infinity).
double iso_class_lower_m3(int index);
double iso_class_upper_m3(int index);
// "A" .. "H".
std::string iso_class_letter(int index);
// The class Gd(n0) falls in (0 .. 7).
int iso_class_index(double gd_n0_m3);

struct IsoClassResult {
  std::optional<double> gd_n0_m3;  // fitted Gd(n0)
  std::optional<int> class_index;  // 0 = A .. 7 = H
  std::string reason;              // why neither, when they are empty
};

// Gd(n0) as the geometric mean of Gd(n) (n / n0)^w over the spectrum's bins in the fit
// range (the least-squares fit of a line of slope -w in log-log), and its class. Empty,
// with the reason, when the spectrum does not reach n0 / 2 or 2 n0, or has fewer than
// kIsoMinFitBins bins between them.
IsoClassResult iso8608_class(const Spectrum& s);

}  // namespace washboard::profile
