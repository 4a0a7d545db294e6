#include "profile/spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "core/fftw_planner.h"
#include "core/interrupt.h"
#include "core/number_text.h"

namespace washboard::profile {

namespace {

// One real-to-complex transform of a fixed length, its plan and buffers made once.
class RealFft {
 public:
  explicit RealFft(std::size_t n)
      : n_(n),
        in_(fftw_alloc_real(n)),
        out_(fftw_alloc_complex(n / 2 + 1)),
        plan_(make_plan(n, in_, out_)) {
    if (!in_ || !out_ || !plan_) throw std::bad_alloc();
  }
  ~RealFft() {
    {
      std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
      fftw_destroy_plan(plan_);
    }
    fftw_free(out_);
    fftw_free(in_);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  static fftw_plan make_plan(std::size_t n, double* in, fftw_complex* out) {
    if (!in || !out) return nullptr;
    std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
    return fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  }

  double* input() { return in_; }
  void run() { fftw_execute(plan_); }
  double power(std::size_t k) const { return out_[k][0] * out_[k][0] + out_[k][1] * out_[k][1]; }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
};

// Bins 1 .. M/2 of a spectrum of M points spaced `spacing_m`.
Spectrum empty_spectrum(std::size_t m, double spacing_m) {
  Spectrum s;
  s.segment_points = m;
  s.bin_cycles_per_m = 1.0 / (static_cast<double>(m) * spacing_m);
  const std::size_t bins = m / 2;
  s.n_cycles_per_m.resize(bins);
  s.gd_m3.assign(bins, 0.0);
  for (std::size_t k = 1; k <= bins; ++k)
    s.n_cycles_per_m[k - 1] = static_cast<double>(k) * s.bin_cycles_per_m;
  return s;
}

// Adds c_k |X_k|^2 * scale to each bin: c_k = 2 for the bins that stand for a positive and
// a negative frequency, 1 for the Nyquist bin of an even length, which stands for itself.
void accumulate(const RealFft& fft, double scale, Spectrum& s) {
  const std::size_t m = fft.size();
  for (std::size_t k = 1; k <= m / 2; ++k) {
    const double c = (2 * k == m) ? 1.0 : 2.0;
    s.gd_m3[k - 1] += c * scale * fft.power(k);
  }
}

std::string length_text(double v) {
  return core::formatted("%.4g", v);
}

double median_of(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

// Offset of a sinusoid's frequency from bin k, in bins, from the magnitudes at k and at its
// larger neighbour (ratio alpha <= 1): the inverse of the window's line shape. A Hann
// window's line falls as sinc(d) / (1 - d^2), a rectangular one's as sinc(d).
double offset_bins(double alpha, bool hann) {
  return hann ? (2 * alpha - 1) / (1 + alpha) : alpha / (1 + alpha);
}

double largest_magnitude(const std::vector<double>& z) {
  double m = 0;
  for (double v : z) m = std::max(m, std::abs(v));
  return m;
}

// The length of the segment (or loop) dominant_wavelength compares with twice the band.
double segment_length_m(std::size_t m, double spacing_m) {
  return 1 / (1.0 / (static_cast<double>(m) * spacing_m));
}

std::string too_short_reason(const Spectrum& s, double max_m) {
  const std::string what = !s.hann           ? "loop"
                           : s.segments == 1 ? "profile (analysed whole)"
                                             : "Welch segment";
  return "the " + what + " is " + length_text(1 / s.bin_cycles_per_m) +
         " m long, shorter than twice the longest wavelength searched (" + length_text(max_m) +
         " m): the band's bins are too coarse to place a peak" +
         (!s.hann           ? ""
          : s.segments == 1 ? " (a longer profile, or a narrower --band)"
                            : " (a longer profile, more --segment-points, or a narrower --band)");
}

// The heights once detrended are only their rounding (kNoVariationFraction).
bool without_variation(const Spectrum& s) {
  return !(std::sqrt(spectrum_variance_m2(s)) > kNoVariationFraction * s.height_scale_m);
}

std::string no_variation_reason(const Spectrum& s) {
  return "the heights do not vary once their mean" + std::string(s.hann ? " and line are" : " is") +
         " removed (rms " + length_text(std::sqrt(spectrum_variance_m2(s))) +
         " m, at most 1e-10 of the largest height, " + length_text(s.height_scale_m) +
         " m: rounding): there is no wavelength to find";
}

// The peak of local maximum k between bins [cycles/m].
double interpolated_peak(const Spectrum& s, std::size_t k) {
  const auto& g = s.gd_m3;
  const double left = k > 0 ? g[k - 1] : 0, right = k + 1 < g.size() ? g[k + 1] : 0;
  const double side = std::max(left, right);
  if (!(side > 0)) return s.n_cycles_per_m[k];
  const double delta = offset_bins(std::sqrt(side / g[k]), s.hann);
  return s.n_cycles_per_m[k] + (left > right ? -delta : delta) * s.bin_cycles_per_m;
}

}  // namespace

std::vector<double> detrended(const std::vector<double>& height_m, bool periodic) {
  const std::size_t n = height_m.size();
  std::vector<double> out(height_m);
  if (n == 0) return out;
  const double mean = [&] {
    double sum = 0;
    for (double z : height_m) sum += z;
    return sum / static_cast<double>(n);
  }();
  double slope = 0;
  const double centre = 0.5 * static_cast<double>(n - 1);
  if (!periodic) {
    double sxz = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = static_cast<double>(i) - centre;
      sxz += x * (height_m[i] - mean);
      sxx += x * x;
    }
    slope = sxx > 0 ? sxz / sxx : 0;
  }
  for (std::size_t i = 0; i < n; ++i)
    out[i] = height_m[i] - mean - slope * (static_cast<double>(i) - centre);
  return out;
}

Spectrum loop_spectrum(const std::vector<double>& height_m, double spacing_m) {
  const std::size_t n = height_m.size();
  if (n < 2) throw std::invalid_argument("a loop spectrum needs at least 2 points");
  const std::vector<double> z = detrended(height_m, true);
  RealFft fft(n);
  std::copy(z.begin(), z.end(), fft.input());
  fft.run();
  Spectrum s = empty_spectrum(n, spacing_m);
  s.height_scale_m = largest_magnitude(height_m);
  // Gd dn summed over the bins is (1/N) sum z^2 (Parseval), with dn = 1 / (N spacing).
  accumulate(fft, spacing_m / static_cast<double>(n), s);
  return s;
}

std::size_t default_segment_points(std::size_t n_points) {
  // 2 N / M - 1 >= 8  <=>  9 M <= 2 N.
  std::size_t m = 32;
  while (9 * (2 * m) <= 2 * n_points) m *= 2;
  return std::min(m, n_points);
}

std::size_t band_segment_points(std::size_t n_points, double spacing_m, double longest_m) {
  const double needed = 2 * longest_m / spacing_m;
  if (!(needed <= static_cast<double>(n_points))) return n_points;
  auto m = static_cast<std::size_t>(std::ceil(needed));
  m += m % 2;
  // ceil may land a rounding short of 2 longest_m as dominant_wavelength measures it.
  while (segment_length_m(m, spacing_m) < 2 * longest_m) m += 2;
  m = std::max(m, default_segment_points(n_points));
  return m + m / 2 <= n_points ? m : n_points;
}

Spectrum welch_spectrum(const std::vector<double>& height_m, double spacing_m,
                        std::size_t segment_points, const std::atomic<bool>* stop) {
  const std::size_t n = height_m.size();
  const std::size_t m = segment_points == 0 ? default_segment_points(n) : segment_points;
  if (m < 8) throw std::invalid_argument("a Welch segment needs at least 8 points");
  if (m > n)
    throw std::invalid_argument("the Welch segment (" + std::to_string(m) +
                                " points) is longer than the profile (" + std::to_string(n) +
                                " points)");
  const std::vector<double> z = detrended(height_m, false);
  // The periodic Hann window: at 50 % overlap its copies add up to a constant, so every
  // point of the stretch weighs the same.
  std::vector<double> w(m);
  double w2 = 0;
  for (std::size_t j = 0; j < m; ++j) {
    w[j] = 0.5 *
           (1 - std::cos(2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(m)));
    w2 += w[j] * w[j];
  }
  RealFft fft(m);
  Spectrum s = empty_spectrum(m, spacing_m);
  s.hann = true;
  s.height_scale_m = largest_magnitude(height_m);
  const std::size_t step = std::max<std::size_t>(1, m / 2);
  std::size_t segments = 0;
  for (std::size_t start = 0; start + m <= n; start += step, ++segments) {
    core::throw_if_stopped(stop, "the PSD");
    double* in = fft.input();
    for (std::size_t j = 0; j < m; ++j) in[j] = w[j] * z[start + j];
    fft.run();
    accumulate(fft, spacing_m / w2, s);
  }
  for (double& g : s.gd_m3) g /= static_cast<double>(segments);
  s.segments = segments;
  return s;
}

double spectrum_variance_m2(const Spectrum& s) {
  double sum = 0;
  for (double g : s.gd_m3) sum += g;
  return sum * s.bin_cycles_per_m;
}

DominantResult dominant_wavelength(const Spectrum& s, double min_m, double max_m) {
  DominantResult r;
  const double n_lo = 1 / max_m, n_hi = 1 / min_m;
  const auto& n = s.n_cycles_per_m;
  const auto& g = s.gd_m3;
  std::vector<double> band;
  std::vector<std::size_t> maxima;
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (n[k] < n_lo || n[k] > n_hi) continue;
    band.push_back(g[k]);
    const bool local_max = (k == 0 || g[k] >= g[k - 1]) && (k + 1 == n.size() || g[k] >= g[k + 1]);
    if (local_max && g[k] > 0) maxima.push_back(k);
  }
  if (1 / s.bin_cycles_per_m < 2 * max_m) {
    r.reason = too_short_reason(s, max_m);
    return r;
  }
  if (band.size() < 3) {
    r.reason = "the spectrum has " + std::to_string(band.size()) +
               " bins in the band (need 3): it covers wavelengths " +
               (n.empty() ? std::string("none")
                          : length_text(1 / n.back()) + " to " + length_text(1 / n.front()) + " m");
    return r;
  }
  if (without_variation(s)) {
    r.reason = no_variation_reason(s);
    return r;
  }
  if (maxima.empty()) {
    r.reason = "no local maximum of the PSD inside the band";
    return r;
  }
  // Strongest first; the first whose peak lies inside the band is the dominant one.
  std::stable_sort(maxima.begin(), maxima.end(),
                   [&](std::size_t a, std::size_t b) { return g[a] > g[b]; });
  for (const std::size_t k : maxima) {
    const double peak = interpolated_peak(s, k);
    if (peak < n_lo || peak > n_hi) continue;
    DominantPeak p;
    p.bin = k;
    p.n_cycles_per_m = peak;
    p.wavelength_m = 1 / peak;
    p.band_bins = band.size();
    const double median = median_of(band);
    p.prominence = median > 0 ? g[k] / median : std::numeric_limits<double>::infinity();
    r.peak = p;
    return r;
  }
  r.reason =
      "the PSD's local maxima in the band are the flanks of peaks outside it (the "
      "strongest at " +
      length_text(1 / interpolated_peak(s, maxima.front())) + " m, beyond the band's " +
      length_text(min_m) + " to " + length_text(max_m) + " m)";
  return r;
}

}  // namespace washboard::profile
