// The vehicle softness law the road model runs with, as the configuration's [softness]
// table says where it comes from.
#pragma once

#include "app/config.h"
#include "sim/parameters.h"

namespace washboard::app {

// Table 1, custom lines, or a method's vehicle law read from a fit.json (ConfigError when
// that file cannot be read or holds no such law).
sim::SoftnessLaw vehicle_softness(const Config& config);

}  // namespace washboard::app
