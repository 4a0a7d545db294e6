// Vehicle softness laws drawn from a fit's uncertainty, for carrying it into the road model
// (docs/model.md §3.2).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "law/softness_law.h"

namespace washboard::fit {

enum class LawSampling {
  kCovariance,  // the multivariate normal of the estimate and its delta-method covariance
  kMonteCarlo,  // the fit's Monte-Carlo refits, in realisation order
};

// `count` laws at the vehicle pressure for `method`'s vehicle estimate, reproducibly from `seed`:
//   kCovariance  mean + L z, C = L L^T the 4 x 4 covariance at the vehicle pressure (the laws
//                are linear in the P-law coefficients, so this is the normal of the full
//                12-coefficient covariance evaluated there, exactly), z standard normal from
//                mt19937_64 by our own Box-Muller (the same on every platform). A covariance
//                that is not positive semi-definite to rounding, or missing, is refused.
//   kMonteCarlo  the first `count` refits (seed unused): refused when the method has fewer.
// Refusals are std::invalid_argument with one sentence saying why.
std::vector<law::SoftnessLaw> sample_vehicle_laws(const MethodResult& method, int count,
                                                  std::uint64_t seed, LawSampling sampling);

}  // namespace washboard::fit
