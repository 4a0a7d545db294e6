// The IRI against the golden car's steady-state response to a sinusoid, in closed form.
#include "catch.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "profile/iri.h"

namespace wp = washboard::profile;

namespace {

// IRI [m/km] of y = a sin(2 pi x / lambda) in the car's steady state, computed from the
// equations of motion directly: the 250 mm moving average scales the amplitude by
// sinc(pi B / lambda); at angular frequency w = 2 pi V / lambda the car's heights are the
// solution of
//   (s^2 + c s + k2) Zs - (c s + k2) Zu = 0
//   -(c s + k2) Zs + (mu s^2 + c s + k2 + k1) Zu = k1 Y,   s = i w,
// and the IRI is the mean of |zs' - zu'| / V: (2 / pi) w |Zs - Zu| / V.
double closed_form_iri(double amplitude_m, double wavelength_m, const wp::GoldenCar& car = {}) {
  using C = std::complex<double>;
  const double pi = std::numbers::pi;
  const double arg = pi * wp::kIriBaseLength_m / wavelength_m;
  const double y = amplitude_m * std::sin(arg) / arg;
  const double w = 2 * pi * car.speed_m_s / wavelength_m;
  const C s(0, w);
  const C a11 = s * s + car.c_per_s * s + car.k2_per_s2, a12 = -(car.c_per_s * s + car.k2_per_s2);
  const C a22 = car.mu * s * s + car.c_per_s * s + car.k2_per_s2 + car.k1_per_s2;
  const C det = a11 * a22 - a12 * a12;
  const C zs = -a12 * car.k1_per_s2 * y / det, zu = a11 * car.k1_per_s2 * y / det;
  return 1000 * (2 / pi) * w * std::abs(zs - zu) / car.speed_m_s;
}

std::vector<double> sinusoid(std::size_t n, double spacing_m, double wavelength_m,
                             double amplitude_m) {
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i)
    z[i] = amplitude_m *
           std::sin(2 * std::numbers::pi * static_cast<double>(i) * spacing_m / wavelength_m);
  return z;
}

}  // namespace

TEST_CASE("IRI of a loop of sinusoid equals the golden car's closed-form steady state",
          "[profile][iri]") {
  // Wheel hop (about 2 m at 80 km/h), between, and body bounce (about 17 m).
  for (const double wavelength_m : {2.0, 5.0, 17.0, 0.6}) {
    const double spacing_m = 0.01, amplitude_m = 5e-3;
    const auto per_wave = static_cast<std::size_t>(std::lround(wavelength_m / spacing_m));
    const std::size_t waves = static_cast<std::size_t>(std::ceil(100 / wavelength_m));
    const std::vector<double> z = sinusoid(per_wave * waves, spacing_m, wavelength_m, amplitude_m);
    const wp::IriResult r = wp::international_roughness_index(z, spacing_m, true);
    REQUIRE(r.iri_m_per_km);
    INFO("wavelength " << wavelength_m << " m");
    // E1926's discretisation (the slope held over each step, the rectified slope summed at
    // the samples) is off the continuous value by O((spacing / wavelength)^2): 0.13 % at
    // 0.6 m with 60 samples per wave, less at longer waves.
    CHECK(*r.iri_m_per_km == Approx(closed_form_iri(amplitude_m, wavelength_m)).epsilon(3e-3));
  }
}

TEST_CASE("IRI of a long open sinusoid approaches the steady state", "[profile][iri]") {
  const double spacing_m = 0.05, wavelength_m = 8.0;
  const std::vector<double> z = sinusoid(40000, spacing_m, wavelength_m, 3e-3);  // 2 km
  const wp::IriResult r = wp::international_roughness_index(z, spacing_m, false);
  REQUIRE(r.iri_m_per_km);
  CHECK(*r.iri_m_per_km == Approx(closed_form_iri(3e-3, wavelength_m)).epsilon(0.01));
}

TEST_CASE("IRI: a flat road is 0, a constant grade is 0", "[profile][iri]") {
  std::vector<double> z(5000);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 0.03 * 0.1 * static_cast<double>(i);
  const wp::IriResult r = wp::international_roughness_index(z, 0.1, false);
  REQUIRE(r.iri_m_per_km);
  CHECK(*r.iri_m_per_km == Approx(0).margin(1e-9));
}

TEST_CASE("IRI is null with a reason on a coarse or short profile", "[profile][iri]") {
  const std::vector<double> z(200, 0.0);
  const wp::IriResult coarse = wp::international_roughness_index(z, 1.0, false);
  CHECK_FALSE(coarse.iri_m_per_km);
  CHECK_THAT(coarse.reason, Catch::Contains("coarser than the 0.25 m"));
  const wp::IriResult short_one = wp::international_roughness_index(z, 0.02, false);  // 3.98 m
  CHECK_FALSE(short_one.iri_m_per_km);
  CHECK_THAT(short_one.reason, Catch::Contains("11 m"));
}
