// Physical constants that more than one stage uses, so that each has one value.
#pragma once

namespace washboard::core {

// Standard gravity (docs/model.md §1.1): a load's or the vehicle's weight, and the height
// unit g / w0^2 of the road model.
inline constexpr double kStandardGravity_m_s2 = 9.80665;

}  // namespace washboard::core
