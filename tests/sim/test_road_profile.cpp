// Roads that are not the paper's sine (sim/road_profile.h): random roughness and measured
// profiles, put on the grid as the loop's harmonics, and what the solvers make of them.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "sim/grid.h"
#include "sim/linear_theory.h"
#include "sim/road_profile.h"
#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

ws::Road random_road(double length_m, double n_min, double n_max) {
  ws::Road road;
  road.initial = ws::RoadInitial::kRandom;
  road.length_m = length_m;
  road.n_min_cycles_per_m = n_min;
  road.n_max_cycles_per_m = n_max;
  return road;
}

double variance(const std::vector<double>& h) {
  double mean = 0, sum = 0;
  for (double x : h) mean += x;
  mean /= static_cast<double>(h.size());
  for (double x : h) sum += (x - mean) * (x - mean);
  return sum / static_cast<double>(h.size());
}

// Least-squares slope of ln y against t over the outputs from `from` on.
double log_slope(const std::vector<double>& t, const std::vector<double>& y, std::size_t from) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = from; i < t.size(); ++i) {
    const double x = t[i], ly = std::log(y[i]);
    n += 1, sx += x, sy += ly, sxx += x * x, sxy += x * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST_CASE("band_harmonics: the loop's harmonics inside the band", "[sim][road_profile]") {
  const ws::HarmonicRange a = ws::band_harmonics(20.0, 0.5, 4.0);
  CHECK(a.first == 10);  // 0.5 cycles/m on the edge: included
  CHECK(a.last == 80);
  const ws::HarmonicRange b = ws::band_harmonics(20.0, 0.0, 4.0);
  CHECK(b.first == 1);                                               // 0: from the fundamental
  const ws::HarmonicRange none = ws::band_harmonics(2.0, 0.1, 0.4);  // harmonics 0.5, 1, ...
  CHECK(none.last < none.first);
}

TEST_CASE("road_grid: cells per the band's shortest wavelength, at least the resonance's",
          "[sim][road_profile]") {
  ws::SolverOptions options;  // 64 cells, 64 resonance cells, resonance grid
  const ws::Road road = random_road(20.0, 0, 4.0);
  CHECK(ws::road_grid({}, road, options, 0).cells == 64 * 20 * 4);
  CHECK(ws::road_grid({}, road, options, 0).length_m == 20.0);
  // A band of long waves only: the resonance wavelength (0.628 m) sets the grid.
  const ws::Road smooth = random_road(20.0, 0, 0.5);
  // 64 x 20 / 0.628 = 2037, up to a multiple of 8 with no prime factor above 13 (not
  // 2040 = 8 x 3 x 5 x 17, whose FFTs FFTW does by a generic DFT).
  CHECK(ws::road_grid({}, smooth, options, 0).cells == 2048);
  // 20.03 m: 64 x 20.03 x 4 = 5127.7; 5128 = 8 x 641 and the next six multiples of 8 have a
  // prime factor above 13 too, 5184 = 2^6 x 3^4 has none.
  CHECK(ws::road_grid({}, random_road(20.03, 0, 4.0), options, 0).cells == 5184);
  options.grid = ws::Grid::kPerWavelength;
  CHECK(ws::road_grid({}, smooth, options, 0).cells == 64 * 10);
}

TEST_CASE("random roughness: seeded, Gaussian, with the PSD it was given", "[sim][road_profile]") {
  ws::Road road = random_road(200.0, 0.5, 8.0);  // harmonics 100 .. 1600
  road.roughness.gd_n0_m3 = 64e-6;               // ISO 8608 class B
  road.roughness.seed = 42;
  const ws::RoadModes a = ws::random_road_modes(road);
  const ws::RoadModes b = ws::random_road_modes(road);
  CHECK(a.cos_m == b.cos_m);
  CHECK(a.sin_m == b.sin_m);
  road.roughness.seed = 43;
  CHECK(ws::random_road_modes(road).cos_m != a.cos_m);
  REQUIRE(a.first == 100);
  REQUIRE(a.cos_m.size() == 1501);

  // Each harmonic's power over its expectation Gd(n) dn is exponential with mean 1: the mean
  // over 1501 harmonics lies within 1 +- 0.13 (5 standard errors of 1 / sqrt(1501)).
  const double dn = 1.0 / road.length_m;
  double ratio = 0;
  for (std::size_t i = 0; i < a.cos_m.size(); ++i) {
    const double n = (a.first + static_cast<double>(i)) * dn;
    const double expected = 64e-6 * std::pow(n / 0.1, -2.0) * dn;
    ratio += 0.5 * (a.cos_m[i] * a.cos_m[i] + a.sin_m[i] * a.sin_m[i]) / expected;
  }
  ratio /= static_cast<double>(a.cos_m.size());
  CHECK(ratio > 0.87);
  CHECK(ratio < 1.13);

  // On the grid, Parseval: the heights' variance is the modes' sum, to rounding.
  const std::vector<double> h = ws::road_heights(a, 4 * 1601);
  double modes = 0;
  for (std::size_t i = 0; i < a.cos_m.size(); ++i) {
    modes += 0.5 * (a.cos_m[i] * a.cos_m[i] + a.sin_m[i] * a.sin_m[i]);
  }
  CHECK(variance(h) == Approx(modes).epsilon(1e-12));
  // And the heights are the sum itself, at a point.
  const double x = 37.0 * road.length_m / h.size();
  double direct = 0;
  for (std::size_t i = 0; i < a.cos_m.size(); ++i) {
    const double k = 2 * std::numbers::pi * (a.first + static_cast<double>(i)) / road.length_m;
    direct += a.cos_m[i] * std::cos(k * x) + a.sin_m[i] * std::sin(k * x);
  }
  CHECK(h[37] == Approx(direct).margin(1e-12 * std::sqrt(modes)));
}

TEST_CASE("random roughness: a white band has the rms asked for, exactly", "[sim][road_profile]") {
  ws::Road road = random_road(10.0, 1.0, 3.0);
  road.roughness.spectrum = ws::Roughness::Spectrum::kWhite;
  road.roughness.rms_m = 2e-3;
  const ws::RoadModes modes = ws::random_road_modes(road);
  const std::vector<double> h = ws::road_heights(modes, 512);
  CHECK(std::sqrt(variance(h)) == Approx(2e-3).epsilon(1e-12));
  CHECK_THROWS_AS(ws::random_road_modes(random_road(2.0, 0.1, 0.4)), std::invalid_argument);
}

TEST_CASE("a measured profile is put on the grid by its harmonics", "[sim][road_profile]") {
  // A loop track of 14 m: 3 mm at 0.7 m (harmonic 20) and 1 mm at 2 m (harmonic 7).
  ws::Road road;
  road.initial = ws::RoadInitial::kFile;
  road.measured_spacing_m = 0.01;
  road.measured_periodic = true;
  const int points = 1400;
  road.length_m = points * road.measured_spacing_m;
  road.n_max_cycles_per_m = 4.0;
  const auto truth = [&](double x) {
    return 3e-3 * std::sin(2 * std::numbers::pi * x / 0.7) +
           1e-3 * std::cos(2 * std::numbers::pi * x / 2.0);
  };
  for (int i = 0; i < points; ++i) road.measured_height_m.push_back(truth(i * 0.01));
  const ws::RoadModes modes = ws::measured_road_modes(road);
  REQUIRE(modes.first == 1);
  REQUIRE(modes.cos_m.size() == 56);  // 4 cycles/m x 14 m
  CHECK(modes.sin_m[19] == Approx(3e-3).epsilon(1e-12));
  CHECK(modes.cos_m[6] == Approx(1e-3).epsilon(1e-12));
  double others = 0;
  for (std::size_t i = 0; i < modes.cos_m.size(); ++i) {
    others = std::max(others, std::fabs(i == 6    ? modes.sin_m[i]
                                        : i == 19 ? modes.cos_m[i]
                                                  : modes.cos_m[i]));
    if (i != 6 && i != 19) others = std::max(others, std::fabs(modes.sin_m[i]));
  }
  CHECK(others < 1e-15);
  // On a grid of another spacing, the same road.
  const std::vector<double> h = ws::road_heights(modes, 1000);
  CHECK(h[123] == Approx(truth(123 * road.length_m / 1000)).margin(1e-15));

  // The same profile on a slope of 1 cm, as an open stretch: the line from the first point to
  // the last is removed, the loop closes without a 1 cm step, and the harmonics hardly move.
  road.measured_periodic = false;
  for (int i = 0; i < points; ++i) road.measured_height_m[i] += 1e-2 * i / (points - 1);
  const ws::RoadModes open = ws::measured_road_modes(road);
  CHECK(open.sin_m[19] == Approx(3e-3).epsilon(0.02));
  CHECK(open.cos_m[6] == Approx(1e-3).epsilon(0.02));

  road.n_max_cycles_per_m = 60;  // above the profile's Nyquist frequency, 50 cycles/m
  CHECK_THROWS_AS(ws::measured_road_modes(road), std::invalid_argument);
}

namespace {

// A run of the linear regime on a random road: constant softness (mu = 2e-3, as the linear
// check), a white band of 0.1 um rms, so that the fastest mode, grown 2000-fold, stays far
// below the amplitude at which the tyre leaves the road (at 10 um it reaches 5 mm and the
// rates fall 6-14 % short: measured); cells per the band's shortest wavelength.
struct ModeRun {
  ws::Vehicle vehicle;
  ws::Road road;
  ws::SoftnessLaw law;
  ws::SolverOptions options;
  ws::Case c;
  double c_m_per_Pa_s = 0;
};

ModeRun mode_run(ws::Method method, double n_min, double n_max, double duration_s) {
  ModeRun run;
  run.c_m_per_Pa_s = ws::LinearCheckRun::kMu * run.vehicle.contact_area_m2 /
                     (run.vehicle.mass_kg * run.vehicle.omega0_rad_s);
  const double log_c = std::log10(run.c_m_per_Pa_s);
  run.law = {0.0, 0.0, log_c, log_c};
  run.road = random_road(10.0, n_min, n_max);
  run.road.roughness.spectrum = ws::Roughness::Spectrum::kWhite;
  run.road.roughness.rms_m = 1e-7;
  run.road.roughness.seed = 3;
  run.options.method = method;
  run.options.grid = ws::Grid::kPerWavelength;
  run.options.duration_s = duration_s;
  run.options.outputs = 40;
  run.options.rtol = 1e-9;
  run.c = {"modes", 0.0, 2.0e4, {}};
  return run;
}

// Every mode of the band: its growth rate from the spectra (amplitude sqrt(2 Gd dn)) after
// the first quarter, against sigma(k); the largest relative difference.
double worst_mode_error(const ModeRun& run, double& slowest_sigma) {
  const ws::CaseResult r = ws::run_case(run.vehicle, run.road, run.law, run.options, run.c);
  const ws::RoadSpectra& s = r.spectra;
  REQUIRE(s.gd_m3.size() == r.t_s.size());
  const ws::HarmonicRange h = ws::band_harmonics(run.road.length_m, run.road.n_min_cycles_per_m,
                                                 run.road.n_max_cycles_per_m);
  double worst = 0;
  slowest_sigma = HUGE_VAL;
  for (int m = h.first; m <= h.last; ++m) {
    std::vector<double> amplitude;
    for (const auto& gd : s.gd_m3)
      amplitude.push_back(std::sqrt(2 * gd[m - 1] * s.bin_cycles_per_m));
    const double measured = log_slope(r.t_s, amplitude, r.t_s.size() / 4);
    const double sigma = ws::linear_growth_rate_per_s(run.vehicle, run.c_m_per_Pa_s,
                                                      run.road.length_m / m, run.c.damping_kg_s);
    INFO("harmonic " << m << ": measured " << measured << " /s, sigma " << sigma << " /s");
    worst = std::max(worst, std::fabs(measured / sigma - 1));
    slowest_sigma = std::min(slowest_sigma, std::fabs(sigma));
  }
  return worst;
}

}  // namespace

TEST_CASE("every mode of a random road grows at the linear theory's sigma(k), both solvers",
          "[sim][road_profile]") {
  // k = 2 pi v n / w0: a growing band k = 0.38 .. 0.63 (harmonics 6 .. 10 of the 10 m loop)
  // and a decaying one k = 1.38 .. 1.95 (harmonics 22 .. 31); |k - 1| >= 0.35, where the
  // linear check holds MacCormack to 1 % (docs/model.md §2.6). Each run lasts until the
  // slowest mode's ln amplitude has changed by 2.
  struct Band {
    double n_min, n_max, duration_s;
  };
  for (const Band band : {Band{0.55, 1.0, 61.0}, Band{2.15, 3.15, 7.6}}) {
    for (const ws::Method method : {ws::Method::kQuasiStatic, ws::Method::kMacCormack}) {
      INFO(ws::to_string(method) << ", band " << band.n_min << " .. " << band.n_max);
      double slowest = 0;
      const double worst =
          worst_mode_error(mode_run(method, band.n_min, band.n_max, band.duration_s), slowest);
      CHECK(slowest * band.duration_s > 1.9);
      // Measured: quasi-static 2.2e-8 (growing) ; MacCormack 8.6e-3 at k = 0.63, 1.8e-3 at 0.38.
      CHECK(worst < (method == ws::Method::kQuasiStatic ? 1e-6 : 1e-2));
    }
  }
}

TEST_CASE("from random roughness the road selects the linear theory's wavelength",
          "[sim][road_profile]") {
  // A 20 m loop (bins of 0.05 cycles/m) with an ISO-shaped spectrum (w = 2) over 0.3 .. 3.3
  // m, constant softness, 20 s: the fastest mode grows about 1000-fold from 2 nm and the road
  // stays linear. lambda* = 0.688 m at b = 2e4 kg/s.
  const ws::Vehicle vehicle;
  const double lambda_star = ws::fastest_growing_wavelength_m(vehicle, 2.0e4);
  CHECK(lambda_star == Approx(0.6883).margin(5e-4));
  ModeRun run = mode_run(ws::Method::kQuasiStatic, 0.3, 3.3, 20.0);
  run.road.length_m = 20.0;
  run.road.roughness.spectrum = ws::Roughness::Spectrum::kPowerLaw;
  run.road.roughness.gd_n0_m3 = 1e-16;
  run.options.outputs = 10;
  for (const std::uint64_t seed : {1, 2, 3}) {
    run.road.roughness.seed = seed;
    const ws::CaseResult r = ws::run_case(run.vehicle, run.road, run.law, run.options, run.c);
    const ws::RoadSpectra& s = r.spectra;
    INFO("seed " << seed << ": dominant " << s.dominant_wavelength_m.front() << " m at t = 0, "
                 << s.dominant_wavelength_m.back() << " m at the end");
    CHECK(s.rms_m.back() < 1e-5);  // linear: far below the millimetres of contact loss
    const double miss = std::fabs(1 / s.dominant_wavelength_m.back() - 1 / lambda_star);
    const double miss_at_start = std::fabs(1 / s.dominant_wavelength_m.front() - 1 / lambda_star);
    // Measured: 0.023, 0.030, 0.037 cycles/m, from 1.10, 1.0, 0.89 at t = 0.
    CHECK(miss < s.bin_cycles_per_m);
    CHECK(miss < 0.1 * miss_at_start);
  }
}
