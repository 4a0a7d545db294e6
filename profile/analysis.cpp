#include "profile/analysis.h"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/interrupt.h"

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

}  // namespace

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
  a.psd = options.periodic
              ? loop_spectrum(data.height_m, data.spacing_m)
              : welch_spectrum(data.height_m, data.spacing_m, options.segment_points, stop);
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
  j["psd"] = {{"method", a.psd.hann ? "welch" : "periodogram"},
              {"segment_points", a.psd.segment_points},
              {"segments", a.psd.segments},
              {"n_cycles_per_m", a.psd.n_cycles_per_m},
              {"gd_m3", a.psd.gd_m3}};
  return j.dump(1) + "\n";
}

}  // namespace washboard::profile
