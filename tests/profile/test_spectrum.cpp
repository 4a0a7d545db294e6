// The displacement PSD: normalisation (Parseval) and the dominant wavelength.
#include "catch.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "profile/spectrum.h"

namespace wp = washboard::profile;

namespace {

double variance_of(const std::vector<double>& z) {
  double mean = 0;
  for (double v : z) mean += v;
  mean /= static_cast<double>(z.size());
  double sum = 0;
  for (double v : z) sum += (v - mean) * (v - mean);
  return sum / static_cast<double>(z.size());
}

std::vector<double> white_noise(std::size_t n, double sigma_m, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma_m);
  std::vector<double> z(n);
  for (double& v : z) v = normal(rng);
  return z;
}

std::vector<double> sinusoid(std::size_t n, double spacing_m, double wavelength_m,
                             double amplitude_m, double phase = 0.3) {
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i)
    z[i] =
        amplitude_m *
        std::sin(2 * std::numbers::pi * static_cast<double>(i) * spacing_m / wavelength_m + phase);
  return z;
}

}  // namespace

TEST_CASE("a loop's periodogram integrates to its variance (Parseval), even and odd lengths",
          "[profile][spectrum]") {
  for (const std::size_t n : {4096u, 1001u}) {
    const std::vector<double> z = white_noise(n, 3e-3, 7);
    const wp::Spectrum s = wp::loop_spectrum(z, 0.05);
    CHECK(s.n_cycles_per_m.size() == n / 2);
    CHECK(s.bin_cycles_per_m == Approx(1 / (0.05 * static_cast<double>(n))));
    CHECK(std::abs(wp::spectrum_variance_m2(s) / variance_of(z) - 1) < 1e-10);
  }
}

TEST_CASE("Welch's estimate integrates to the variance of a long random stretch within 1 %",
          "[profile][spectrum]") {
  // 2^18 points, segments of 2^13 (63 of them): the average windowed power scatters by
  // about 0.3 % here, and bin 0 (left out) holds 1/8192 of white noise.
  const std::vector<double> z = white_noise(std::size_t{1} << 18, 2e-3, 11);
  const wp::Spectrum s = wp::welch_spectrum(z, 0.1, 8192);
  CHECK(s.segment_points == 8192);
  CHECK(s.segments == 63);
  CHECK(s.hann);
  CHECK(std::abs(wp::spectrum_variance_m2(s) / variance_of(wp::detrended(z, false)) - 1) < 0.01);
  // White noise is flat: Gd = 2 sigma^2 spacing, here to within the estimate's scatter.
  const double expected_m3 = 2 * 2e-3 * 2e-3 * 0.1;
  CHECK(s.gd_m3[1000] == Approx(expected_m3).epsilon(0.3));
}

TEST_CASE("the default Welch segment gives at least 8 half-overlapping segments",
          "[profile][spectrum]") {
  CHECK(wp::default_segment_points(100000) == 16384);
  CHECK(wp::default_segment_points(1 << 18) == 32768);  // 15 segments
  CHECK(wp::default_segment_points(64) == 32);
  for (const std::size_t n : {300u, 5000u, 100000u}) {
    const std::size_t m = wp::default_segment_points(n);
    CHECK(2 * n / m - 1 >= 8);
  }
}

TEST_CASE("an off-bin sinusoid's wavelength is found to within 0.1 % of a bin (Welch, Hann)",
          "[profile][spectrum]") {
  const double spacing_m = 0.01;
  const std::size_t segment = 4096;  // 40.96 m: bins of 0.0244 cycles/m
  const double bin = 1 / (spacing_m * segment);
  // Offsets from bin 66 across a whole bin, in a band of 0.3 .. 0.9 m.
  for (const double offset : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9}) {
    const double n_true = (66 + offset) * bin;
    const std::vector<double> z = sinusoid(std::size_t{1} << 16, spacing_m, 1 / n_true, 2e-3);
    const wp::Spectrum s = wp::welch_spectrum(z, spacing_m, segment);
    const wp::DominantResult r = wp::dominant_wavelength(s, 0.3, 0.9);
    REQUIRE(r.peak);
    INFO("offset " << offset << " bin, error " << (r.peak->n_cycles_per_m - n_true) / bin);
    // The three-point formula is exact for the Hann line shape; what is left (the negative
    // frequency's tail, measured below 1e-8 bin here) is far inside the bound.
    CHECK(std::abs(r.peak->n_cycles_per_m - n_true) < 1e-3 * bin);
    CHECK(r.peak->prominence > 1e3);
  }
}

TEST_CASE("a loop's whole-number harmonic is its dominant wavelength, exactly",
          "[profile][spectrum]") {
  const double spacing_m = 0.02;
  const std::size_t n = 5000;  // a 100 m loop; 160 washboard waves of 0.625 m
  const std::vector<double> z = sinusoid(n, spacing_m, 100.0 / 160, 5e-3);
  const wp::DominantResult r = wp::dominant_wavelength(wp::loop_spectrum(z, spacing_m), 0.3, 0.9);
  REQUIRE(r.peak);
  CHECK(r.peak->wavelength_m == Approx(0.625).epsilon(1e-9));
}

TEST_CASE("a band the spectrum does not reach gives no dominant wavelength, and says why",
          "[profile][spectrum]") {
  // 20 m spacing (a 1 Hz logger at 72 km/h): the shortest wavelength is 40 m.
  const std::vector<double> z = white_noise(512, 1e-2, 3);
  const wp::DominantResult r = wp::dominant_wavelength(wp::welch_spectrum(z, 20.0), 0.2, 2.0);
  CHECK_FALSE(r.peak);
  CHECK_THAT(r.reason, Catch::Contains("0 bins in the band"));
}

TEST_CASE("the dominant wavelength is never outside the band, Welch or loop",
          "[profile][spectrum]") {
  // Segments of 40 m: 0.5 cycles/m (2 m, the band's edge) is bin 20. A sine of 2.03 m
  // peaks at bin 19.7, outside; bin 20 is its flank and the band's largest value.
  const double spacing_m = 0.01;
  for (const double outside_m : {2.0306, 2.01, 2.1, 0.1995}) {
    std::vector<double> z = sinusoid(std::size_t{1} << 15, spacing_m, outside_m, 5e-3);
    const wp::DominantResult alone =
        wp::dominant_wavelength(wp::welch_spectrum(z, spacing_m, 4000), 0.2, 2.0);
    INFO(outside_m << " m: " << (alone.peak ? alone.peak->wavelength_m : 0.0) << " "
                   << alone.reason);
    if (alone.peak) {
      CHECK(alone.peak->wavelength_m >= 0.2);
      CHECK(alone.peak->wavelength_m <= 2.0);
    } else {
      // A flank at the edge (2.03 m), or no maximum at all (2.1 m: the edge bin falls away).
      CHECK_THAT(alone.reason, Catch::Contains("flanks of peaks outside it") ||
                                   Catch::Contains("no local maximum of the PSD inside the band"));
    }
    // Beside a weaker washboard inside the band, the washboard is the dominant one.
    const std::vector<double> board = sinusoid(z.size(), spacing_m, 0.62, 1e-3, 1.1);
    for (std::size_t i = 0; i < z.size(); ++i) z[i] += board[i];
    const wp::DominantResult both =
        wp::dominant_wavelength(wp::welch_spectrum(z, spacing_m, 4000), 0.2, 2.0);
    REQUIRE(both.peak);
    CHECK(both.peak->wavelength_m == Approx(0.62).epsilon(1e-3));
  }
  // A 40 m loop searched over 0.25 .. 10 m (harmonics 4 .. 160): a 10.5 m wave lies at
  // harmonic 3.8, and harmonic 4 is its flank (was reported: 10.45 m).
  const std::vector<double> loop = sinusoid(4000, 0.01, 10.5, 5e-3);
  const wp::DominantResult r = wp::dominant_wavelength(wp::loop_spectrum(loop, 0.01), 0.25, 10);
  INFO((r.peak ? r.peak->wavelength_m : 0.0) << " " << r.reason);
  if (r.peak) {
    CHECK(r.peak->wavelength_m >= 0.25);
    CHECK(r.peak->wavelength_m <= 10);
  } else {
    CHECK_THAT(r.reason, Catch::Contains("the strongest at 10.4"));
  }
}

TEST_CASE("heights that do not vary once detrended have no dominant wavelength",
          "[profile][spectrum]") {
  const std::size_t n = 4000;
  const double spacing_m = 0.05;
  std::vector<double> flat(n, 3e-3), ramp(n);
  for (std::size_t i = 0; i < n; ++i) ramp[i] = 0.01 * spacing_m * static_cast<double>(i) + 0.2;
  for (const auto* z : {&flat, &ramp}) {
    const wp::Spectrum s = wp::welch_spectrum(*z, spacing_m, 512);
    CHECK(s.height_scale_m > 2e-3);
    const wp::DominantResult r = wp::dominant_wavelength(s, 0.2, 2.0);
    INFO("rms " << std::sqrt(wp::spectrum_variance_m2(s)) << " m, "
                << (r.peak ? r.peak->wavelength_m : 0.0) << " m " << r.reason);
    CHECK_FALSE(r.peak);
    CHECK_THAT(r.reason, Catch::Contains("do not vary"));
  }
  // A loop at a constant height: the same.
  const wp::DominantResult loop =
      wp::dominant_wavelength(wp::loop_spectrum(flat, spacing_m), 0.2, 2);
  CHECK_FALSE(loop.peak);
  CHECK_THAT(loop.reason, Catch::Contains("do not vary"));
  // A micrometre of texture on heights of 1 km (elevations) still varies.
  std::vector<double> high = sinusoid(n, spacing_m, 0.62, 1e-6);
  for (double& h : high) h += 1000;
  const wp::DominantResult textured =
      wp::dominant_wavelength(wp::welch_spectrum(high, spacing_m, 512), 0.2, 2);
  REQUIRE(textured.peak);
  CHECK(textured.peak->wavelength_m == Approx(0.62).epsilon(1e-3));
}

TEST_CASE("the Welch segment spans twice the band's longest wavelength, or the whole stretch",
          "[profile][spectrum]") {
  // 4.5 m every 0.65 mm (6924 points): 2 x 2 m needs 6154 points, 2 segments do not fit.
  CHECK(wp::band_segment_points(6924, 0.00065, 2.0) == 6924);
  // 2 x 1 m: 3077 points, even 3078; 3 half-overlapping segments fit.
  const std::size_t m = wp::band_segment_points(6924, 0.00065, 1.0);
  CHECK(m == 3078);
  CHECK(static_cast<double>(m) * 0.00065 >= 2.0);
  CHECK(wp::welch_spectrum(sinusoid(6924, 0.00065, 0.62, 1e-3), 0.00065, m).segments == 3);
  // A long road keeps the default (8 segments or more, ISO 8608's 20 m).
  CHECK(wp::band_segment_points(100000, 0.05, 2.0) == wp::default_segment_points(100000));
  CHECK(wp::band_segment_points(4000, 0.05, 2.0) == 512);
  // Shorter than twice the band: analysed whole (dominant_wavelength then says why not).
  CHECK(wp::band_segment_points(1000, 0.001, 2.0) == 1000);
  CHECK(wp::band_segment_points(1000, 0.001, 1e300) == 1000);
}
