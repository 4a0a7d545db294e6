#include "profile/analysis.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/interrupt.h"
#include "core/number_text.h"

namespace washboard::profile {

namespace {

double rms_of(const std::vector<double>& z) {
  double sum = 0;
  for (double v : z) sum += v * v;
  return std::sqrt(sum / static_cast<double>(z.size()));
}

void check_options(const ProfileData& data, const AnalysisOptions& o) {
  if (!(std::isfinite(o.band_min_m) && std::isfinite(o.band_max_m) && o.band_min_m > 0 &&
        o.band_max_m > o.band_min_m))
    throw std::invalid_argument("--band must be MIN_M,MAX_M with 0 < MIN_M < MAX_M");
  if (!o.periodic && o.segment_points > data.height_m.size())
    throw std::invalid_argument("--segment-points " + std::to_string(o.segment_points) +
                                " is more than the profile's " +
                                std::to_string(data.height_m.size()) + " points");
  if (o.periodic && o.segment_points != 0)
    throw std::invalid_argument(
        "--segment-points is for an open stretch; a loop (--periodic) is "
        "analysed whole");
  if (!o.periodic && o.segment_points != 0 && o.segment_points < 8)
    throw std::invalid_argument("--segment-points must be at least 8");
}

std::string mm_text(double v_m) {
  return core::formatted("%.4g", v_m * 1e3);
}

std::string whole_reason(const ProfileData& data, const AnalysisOptions& o) {
  const double length_m = data.spacing_m * static_cast<double>(data.height_m.size() - 1);
  char out[320];
  std::snprintf(out, sizeof out,
                "the %.4g m stretch is shorter than two half-overlapping Welch segments of "
                "%.4g m (twice the band's longest wavelength, %.4g m): its PSD is one "
                "Hann-windowed periodogram of the whole stretch",
                length_m, 2 * o.band_max_m, o.band_max_m);
  return out;
}

}  // namespace

std::string loop_ends_warning(const ProfileData& data) {
  const std::vector<double>& z = data.height_m;
  const std::size_t n = z.size();
  if (n < 3) return "";
  double sum = 0;
  for (std::size_t i = 1; i < n; ++i) sum += (z[i] - z[i - 1]) * (z[i] - z[i - 1]);
  const double rms_step = std::sqrt(sum / static_cast<double>(n - 1));
  const double end_step = std::abs(z.front() - z.back());
  if (!(end_step > kLoopEndsStepRatio * rms_step)) return "";
  const std::string ratio =
      core::formatted(end_step < 1e3 * rms_step ? "%.3g" : "%.0f", end_step / rms_step);
  return data.source + ": --periodic, but the loop's ends do not meet: the step from the last " +
         "height back to the first is " + mm_text(end_step) + " mm, " + ratio +
         " times the rms step between neighbours (" + mm_text(rms_step) +
         " mm; more than 5 times is not a loop); the PSD, ISO class and IRI count that step as "
         "part of the road (an open stretch is analysed without --periodic)";
}

ProfileAnalysis analyse_profile(const ProfileData& data, const AnalysisOptions& options) {
  check_options(data, options);
  ProfileAnalysis a;
  const std::size_t n = data.height_m.size();
  a.spacing_m = data.spacing_m;
  a.periodic = options.periodic;
  a.resampled = data.resampled;
  a.length_m = data.spacing_m * static_cast<double>(options.periodic ? n : n - 1);
  a.band_min_m = options.band_min_m;
  a.band_max_m = options.band_max_m;
  const std::atomic<bool>* stop = options.stop;
  core::throw_if_stopped(stop, "the profile analysis");
  a.rms_m = rms_of(detrended(data.height_m, options.periodic));
  // Finite heights can still square past the largest double; JSON would say null.
  if (!std::isfinite(a.rms_m))
    throw InputError(data.source, 0, "heights too large to analyse (their variance overflows)");
  core::throw_if_stopped(stop, "the profile analysis");
  if (options.periodic) {
    a.psd = loop_spectrum(data.height_m, data.spacing_m);
    if (std::string w = loop_ends_warning(data); !w.empty()) a.warnings.push_back(std::move(w));
  } else {
    const std::size_t m = options.segment_points != 0
                              ? options.segment_points
                              : band_segment_points(n, data.spacing_m, options.band_max_m);
    a.psd = welch_spectrum(data.height_m, data.spacing_m, m, stop);
    if (options.segment_points == 0 && m == n) a.whole_reason = whole_reason(data, options);
  }
  core::throw_if_stopped(stop, "the profile analysis");
  a.dominant = dominant_wavelength(a.psd, options.band_min_m, options.band_max_m);
  if (!a.dominant.peak) {
    a.peak_prominence_reason = a.dominant.reason;
  } else if (!std::isfinite(a.dominant.peak->prominence)) {
    a.peak_prominence_reason = "the median PSD of the band is zero";
  } else {
    a.peak_prominence = a.dominant.peak->prominence;
  }
  a.iso = iso8608_class(a.psd);
  a.iri = international_roughness_index(data.height_m, data.spacing_m, options.periodic, {}, stop);
  return a;
}

std::string to_json_text(const ProfileAnalysis& a) {
  using nlohmann::json;
  json j;
  j["rms_m"] = a.rms_m;
  j["length_m"] = a.length_m;
  j["spacing_m"] = a.spacing_m;
  j["periodic"] = a.periodic;
  j["resampled"] = a.resampled;
  j["band_m"] = {a.band_min_m, a.band_max_m};
  auto optional = [&](const char* key, const std::optional<double>& v, const std::string& why) {
    if (v) {
      j[key] = *v;
    } else {
      j[key] = nullptr;
      j[std::string(key) + "_reason"] = why;
    }
  };
  const auto& peak = a.dominant.peak;
  optional("dominant_wavelength_m", peak ? std::optional(peak->wavelength_m) : std::nullopt,
           a.dominant.reason);
  optional("peak_prominence", a.peak_prominence, a.peak_prominence_reason);
  if (a.iso.class_index) {
    j["iso8608_class"] = iso_class_letter(*a.iso.class_index);
  } else {
    j["iso8608_class"] = nullptr;
    j["iso8608_class_reason"] = a.iso.reason;
  }
  optional("iso8608_gd_n0_m3", a.iso.gd_n0_m3, a.iso.reason);
  optional("iri_m_per_km", a.iri.iri_m_per_km, a.iri.reason);
  j["warnings"] = a.warnings;
  const char* method = !a.psd.hann ? "periodogram" : a.psd.segments == 1 ? "hann_whole" : "welch";
  j["psd"] = {{"method", method},
              {"segment_points", a.psd.segment_points},
              {"segments", a.psd.segments},
              {"n_cycles_per_m", a.psd.n_cycles_per_m},
              {"gd_m3", a.psd.gd_m3}};
  if (!a.whole_reason.empty()) j["psd"]["whole_reason"] = a.whole_reason;
  return j.dump(1) + "\n";
}

}  // namespace washboard::profile
