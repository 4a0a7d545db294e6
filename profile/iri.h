// The International Roughness Index of a profile, as ASTM E1926 computes it: the "golden"
// quarter car driven over the profile at 80 km/h, after a 250 mm moving average, and the
// average of its rectified suspension velocity over the distance travelled (m/km).
//
// The car, per unit sprung mass: tyre stiffness k1 = 653 s^-2, suspension stiffness
// k2 = 63.3 s^-2, suspension damping c = 6 s^-1, unsprung mass ratio mu = 0.15. Its states
// are advanced exactly between samples (state-transition matrix, the input slope held over
// each step), as E1926 does.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace washboard::profile {

struct GoldenCar {
  double k1_per_s2 = 653.0;
  double k2_per_s2 = 63.3;
  double c_per_s = 6.0;
  double mu = 0.15;
  double speed_m_s = 80.0 / 3.6;
};

inline constexpr double kIriBaseLength_m = 0.25;  // moving-average base
inline constexpr double kIriLeadIn_m = 11.0;      // initial slope from the first 11 m
// The car is settled from the lead-in slope; a shorter profile would be mostly its
// start-up. The spacing must not exceed the moving-average base it is meant to apply.
inline constexpr double kIriMinLength_m = kIriLeadIn_m;
inline constexpr double kIriMaxSpacing_m = kIriBaseLength_m;
// On a loop the car first drives at least this far (whole laps) to reach its steady state;
// the next lap is the one measured.
inline constexpr double kIriLoopWarmUp_m = 200.0;

struct IriResult {
  std::optional<double> iri_m_per_km;
  std::string reason;  // why there is none
};

// IRI of heights `height_m` every `spacing_m`. An open profile as E1926 (the car starts on
// the slope of the first 11 m); a loop (`periodic`) in its steady state, one lap measured.
// `stop` is polled every 2^16 samples (core::Interrupted when set).
IriResult international_roughness_index(const std::vector<double>& height_m, double spacing_m,
                                        bool periodic, const GoldenCar& car = {},
                                        const std::atomic<bool>* stop = nullptr);

}  // namespace washboard::profile
