#include "sim/road_profile.h"

#include <fftw3.h>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/fftw_planner.h"
#include "core/normal_deviates.h"

namespace washboard::sim {

namespace {

constexpr double kIsoN0_cycles_per_m = 0.1;

double psd_m3(const Roughness& r, double n, double white_level) {
  if (r.spectrum == Roughness::Spectrum::kWhite) return white_level;
  return r.gd_n0_m3 * std::pow(n / kIsoN0_cycles_per_m, -r.waviness);
}

// A transform made once: planned and destroyed under the program's planner lock.
template <class MakePlan>
void execute_once(MakePlan make) {
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
    plan = make();
  }
  fftw_execute(plan);
  std::lock_guard<std::mutex> lock(core::fftw_planner_mutex());
  fftw_destroy_plan(plan);
}

void require_band(const Road& road) {
  const std::string why = band_refusal(road);
  if (!why.empty()) throw std::invalid_argument(why);
}

}  // namespace

RoadModes random_road_modes(const Road& road) {
  require_band(road);
  const HarmonicRange h =
      band_harmonics(road.length_m, road.n_min_cycles_per_m, road.n_max_cycles_per_m);
  const Roughness& r = road.roughness;
  const double dn = 1.0 / road.length_m;
  const double band = (h.last - h.first + 1) * dn;
  const double white = r.rms_m * r.rms_m / band;
  // The raw stream alone makes the road (core/normal_deviates.h): uniforms in (0, 1].
  core::NormalDeviates<std::mt19937_64> deviates(r.seed, core::UniformOffset::kOne);
  RoadModes modes;
  modes.length_m = road.length_m;
  modes.first = h.first;
  double variance = 0;
  for (int m = h.first; m <= h.last; ++m) {
    const double sd = std::sqrt(psd_m3(r, m * dn, white) * dn);
    double a = 0, b = 0;
    deviates.pair(a, b);
    modes.cos_m.push_back(sd * a);
    modes.sin_m.push_back(sd * b);
    variance += 0.5 * (sd * a * sd * a + sd * b * sd * b);
  }
  if (r.spectrum == Roughness::Spectrum::kWhite && variance > 0) {
    const double scale = r.rms_m / std::sqrt(variance);
    for (std::size_t i = 0; i < modes.cos_m.size(); ++i) {
      modes.cos_m[i] *= scale;
      modes.sin_m[i] *= scale;
    }
  }
  return modes;
}

RoadModes measured_road_modes(const Road& road) {
  const std::vector<double>& h = road.measured_height_m;
  const int n = static_cast<int>(h.size());
  require_band(road);
  const HarmonicRange range =
      band_harmonics(road.length_m, road.n_min_cycles_per_m, road.n_max_cycles_per_m);
  std::vector<double> in(h);
  if (!road.measured_periodic && n > 1) {
    const double rise = h[n - 1] - h[0];
    for (int i = 0; i < n; ++i) in[i] -= rise * i / (n - 1);
  }
  std::vector<fftw_complex> out(static_cast<std::size_t>(n / 2 + 1));
  execute_once([&] { return fftw_plan_dft_r2c_1d(n, in.data(), out.data(), FFTW_ESTIMATE); });
  RoadModes modes;
  modes.length_m = road.length_m;
  modes.first = range.first;
  for (int m = range.first; m <= range.last; ++m) {
    // The Nyquist harmonic of an even profile stands for itself: half the weight.
    const double w = (2 * m == n ? 1.0 : 2.0) / n;
    modes.cos_m.push_back(w * out[m][0]);
    modes.sin_m.push_back(-w * out[m][1]);
  }
  return modes;
}

RoadModes road_modes(const Road& road) {
  assert(road.initial != RoadInitial::kSine);
  return road.initial == RoadInitial::kRandom ? random_road_modes(road) : measured_road_modes(road);
}

std::vector<double> road_heights(const RoadModes& modes, int cells) {
  const int last = modes.first + static_cast<int>(modes.cos_m.size()) - 1;
  assert(2 * last < cells);
  (void)last;
  std::vector<fftw_complex> spectrum(static_cast<std::size_t>(cells / 2 + 1));
  for (auto& x : spectrum) x[0] = x[1] = 0;
  // c2r computes x_j = sum_k X_k e^{+2 pi i j k / N} over the full Hermitian spectrum, so
  // X_m = (c - i s) / 2 gives c cos + s sin.
  for (std::size_t i = 0; i < modes.cos_m.size(); ++i) {
    const std::size_t m = static_cast<std::size_t>(modes.first) + i;
    spectrum[m][0] = 0.5 * modes.cos_m[i];
    spectrum[m][1] = -0.5 * modes.sin_m[i];
  }
  std::vector<double> heights(static_cast<std::size_t>(cells));
  execute_once(
      [&] { return fftw_plan_dft_c2r_1d(cells, spectrum.data(), heights.data(), FFTW_ESTIMATE); });
  return heights;
}

}  // namespace washboard::sim
