// ISO 8608 classes from a displacement PSD.
#include "catch.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "profile/iso8608.h"
#include "profile/spectrum.h"

namespace wp = washboard::profile;

namespace {

// Gd(n) = centre (n / n0)^-2.
double iso_gd(double centre_m3, double n) {
  return centre_m3 * std::pow(n / 0.1, -2.0);
}

}  // namespace

TEST_CASE("ISO 8608 class centres and bounds", "[profile][iso8608]") {
  CHECK(wp::iso_class_centre_m3(0) == Approx(16e-6));
  CHECK(wp::iso_class_centre_m3(7) == Approx(16e-6 * 16384));
  CHECK(wp::iso_class_index(wp::iso_class_centre_m3(2)) == 2);
  CHECK(wp::iso_class_index(31.9e-6) == 0);
  CHECK(wp::iso_class_index(32.1e-6) == 1);
  CHECK(wp::iso_class_index(1.0) == 7);
  CHECK(wp::iso_class_letter(3) == "D");
}

TEST_CASE("a loop drawn from class C's centre PSD is class C, with its Gd(n0)",
          "[profile][iso8608]") {
  // Every harmonic with the amplitude its share of the PSD gives, random phases: the
  // periodogram returns the PSD exactly.
  const double spacing_m = 0.05;
  const std::size_t n = 2048;  // 102.4 m
  const double bin = 1 / (spacing_m * n), centre = wp::iso_class_centre_m3(2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> phase(0, 2 * std::numbers::pi);
  std::vector<double> z(n, 0.0);
  for (std::size_t k = 1; k < n / 2; ++k) {
    const double amplitude = std::sqrt(2 * iso_gd(centre, k * bin) * bin), p = phase(rng);
    for (std::size_t i = 0; i < n; ++i)
      z[i] += amplitude * std::cos(2 * std::numbers::pi * k * i / double(n) + p);
  }
  const wp::IsoClassResult r = wp::iso8608_class(wp::loop_spectrum(z, spacing_m));
  REQUIRE(r.class_index);
  CHECK(wp::iso_class_letter(*r.class_index) == "C");
  CHECK(*r.gd_n0_m3 == Approx(centre).epsilon(1e-9));
}

TEST_CASE("an open stretch drawn from class D's centre PSD is class D (Welch)",
          "[profile][iso8608]") {
  // A random walk has Gd(n) = sigma^2 / (2 pi^2 n^2 spacing) at n << 1/spacing: the ISO
  // shape, with sigma chosen for Gd(n0) = the centre of D.
  const double spacing_m = 0.05, centre = wp::iso_class_centre_m3(3);
  const double sigma =
      std::sqrt(2 * std::numbers::pi * std::numbers::pi * 0.01 * spacing_m * centre);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0, sigma);
  std::vector<double> z(std::size_t{1} << 17);
  for (std::size_t i = 1; i < z.size(); ++i) z[i] = z[i - 1] + normal(rng);
  const wp::IsoClassResult r = wp::iso8608_class(wp::welch_spectrum(z, spacing_m));
  REQUIRE(r.class_index);
  CHECK(wp::iso_class_letter(*r.class_index) == "D");
  // Within a class is a factor of 2 either side; the estimate is much closer.
  CHECK(*r.gd_n0_m3 / centre == Approx(1).epsilon(0.2));
}

TEST_CASE("a spectrum that does not reach n0/2 gives no class, and says why",
          "[profile][iso8608]") {
  std::vector<double> z(1024);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 1e-3 * std::sin(0.3 * double(i));
  const wp::IsoClassResult r = wp::iso8608_class(wp::loop_spectrum(z, 0.01));  // 10 m
  CHECK_FALSE(r.class_index);
  CHECK_THAT(r.reason, Catch::Contains("at least 20 m"));
}
