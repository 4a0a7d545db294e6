// The one-sided displacement power spectral density of a road profile, in the units of
// ISO 8608: spatial frequency n in cycles/m, Gd(n) in m^3, normalised so that the sum of
// Gd dn over the bins is the variance of the heights (docs/architecture.md §4.7).
//
// A loop track (periodic) is one period of the road: its periodogram over the whole length
// is exact, with no window, and its bins are the loop's harmonics. An open stretch is
// detrended (least-squares line) and estimated by Welch's method: Hann-windowed segments
// overlapping by half, their periodograms averaged.
#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace washboard::profile {

struct Spectrum {
  std::vector<double> n_cycles_per_m;  // bins 1 .. N/2 (no zero frequency), evenly spaced
  std::vector<double> gd_m3;           // one-sided PSD at each bin
  double bin_cycles_per_m = 0;         // spacing of the bins: 1 / (segment length)
  std::size_t segment_points = 0;      // the whole loop, or the Welch segment
  std::size_t segments = 1;            // periodograms averaged
  bool hann = false;                   // window used (Welch); false: none (a loop)
  double height_scale_m = 0;           // the largest |height| given, before detrending
};

// What detrending leaves of heights that do not vary is their rounding, a few 1e-16 of the
// largest |height| (a flat road, a pure ramp); a spectrum whose rms is at most this fraction
// of Spectrum::height_scale_m holds no wavelength. A road's texture stays above it even on
// elevations: 1 um of rms on heights of 1 km is 1e-9 of them.
inline constexpr double kNoVariationFraction = 1e-10;

// The heights less their mean (a loop) or less their least-squares line (an open stretch).
std::vector<double> detrended(const std::vector<double>& height_m, bool periodic);

// The periodogram of one period of a loop, `height_m` sampled every `spacing_m`.
Spectrum loop_spectrum(const std::vector<double>& height_m, double spacing_m);

// The default Welch segment: the longest power of two of points that still gives at least
// 8 half-overlapping segments (2 N / M - 1 >= 8), and at least 32 points (at most N).
std::size_t default_segment_points(std::size_t n_points);

// The Welch segment for a search up to `longest_m` on an open stretch of `n_points` spaced
// `spacing_m`: the larger of default_segment_points(n_points) (the averaging, and the
// 20 m ISO 8608 needs on a long road) and the fewest points, even, whose segment is at
// least 2 longest_m long (dominant_wavelength's condition for a peak there); the stretch
// then holds as many half-overlapping segments as fit. When two of that length do not fit
// (n_points < 1.5 M), n_points: the stretch is analysed whole, one Hann-windowed segment.
std::size_t band_segment_points(std::size_t n_points, double spacing_m, double longest_m);

// Welch's estimate for an open stretch (detrended here), segments of `segment_points`
// (0: default_segment_points) with 50 % overlap; the last partial segment is left out.
// Throws std::invalid_argument when the segment is shorter than 8 points or longer than
// the stretch. `stop` is polled at every segment (core::Interrupted when set).
Spectrum welch_spectrum(const std::vector<double>& height_m, double spacing_m,
                        std::size_t segment_points = 0, const std::atomic<bool>* stop = nullptr);

// Sum of Gd dn over the bins: the variance the spectrum accounts for [m^2].
double spectrum_variance_m2(const Spectrum& s);

// The strongest peak of the spectrum between two wavelengths.
struct DominantPeak {
  double wavelength_m = 0;    // 1 / n at the interpolated peak
  double n_cycles_per_m = 0;  // the interpolated peak frequency
  std::size_t bin = 0;        // index into Spectrum::n_cycles_per_m of the largest bin
  double prominence = 0;      // Gd at that bin over the median Gd of the band's bins
  std::size_t band_bins = 0;  // bins inside the band
};
struct DominantResult {
  std::optional<DominantPeak> peak;
  std::string reason;  // why there is none, when peak is empty
};

// The largest local maximum of Gd whose peak, located between bins by the three-point
// interpolation exact for the window's own line shape (Hann for Welch, rectangular for a
// loop), lies at 1/max_m <= n <= 1/min_m: the wavelength found is always inside the band
// (a maximum of an edge bin whose peak lies beyond the edge is the flank of a peak outside
// it, and the next one is taken). An off-bin sinusoid is found to a small fraction of a
// bin. Needs a segment (or loop) at least twice the longest wavelength searched, at least
// 3 bins inside the band, and heights that vary (kNoVariationFraction), else the result is
// empty with the reason.
DominantResult dominant_wavelength(const Spectrum& s, double min_m, double max_m);

}  // namespace washboard::profile
