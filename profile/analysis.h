// The analysis `washboard profile` writes as profile.json (docs/architecture.md §6.9):
// heights in, every figure of merit out, each either a number or null with
// the reason it cannot be given.
#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "profile/iri.h"
#include "profile/iso8608.h"
#include "profile/profile_data.h"
#include "profile/spectrum.h"

namespace washboard::profile {

// Field washboards have pitches of 0.3 to 0.9 m; the default band leaves room either side.
inline constexpr double kDefaultBandMin_m = 0.2;
inline constexpr double kDefaultBandMax_m = 2.0;

struct AnalysisOptions {
  bool periodic = false;                  // a loop track: one period, analysed whole
  double band_min_m = kDefaultBandMin_m;  // wavelengths searched for the dominant one
  double band_max_m = kDefaultBandMax_m;
  std::size_t segment_points = 0;           // Welch segment (open stretch); 0: band_segment_points
  const std::atomic<bool>* stop = nullptr;  // polled between stages and in their loops
};

struct ProfileAnalysis {
  double rms_m = 0;     // of the detrended heights (mean, and line on an open stretch, removed)
  double length_m = 0;  // N spacing on a loop, (N - 1) spacing open
  double spacing_m = 0;
  bool periodic = false;
  bool resampled = false;
  Spectrum psd;
  DominantResult dominant;
  std::optional<double> peak_prominence;
  std::string peak_prominence_reason;
  IsoClassResult iso;
  IriResult iri;
  double band_min_m = 0, band_max_m = 0;
  std::string whole_reason;           // why an open stretch was analysed whole (by default)
  std::vector<std::string> warnings;  // results that stand but may mislead (ends of a loop)
};

// A loop's ends meet when the step from its last height back to its first is at most this
// many times the rms of the steps between neighbours inside it (a Gaussian road's step
// exceeds 5 rms once in 1.7 million): else its periodogram and IRI see a step there.
inline constexpr double kLoopEndsStepRatio = 5;

// The warning for a loop whose ends do not meet; empty when they do.
std::string loop_ends_warning(const ProfileData& data);

// Throws std::invalid_argument for options that cannot apply to these data (a band that is
// not 0 < min < max, a segment longer than the profile).
ProfileAnalysis analyse_profile(const ProfileData& data, const AnalysisOptions& options);

// profile.json text (pretty, keys as documented, nulls with their *_reason).
std::string to_json_text(const ProfileAnalysis& a);

}  // namespace washboard::profile
