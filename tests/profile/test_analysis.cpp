// The whole analysis and its profile.json.
#include "catch.h"

#include <atomic>
#include <cmath>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "core/interrupt.h"
#include "profile/analysis.h"

namespace wp = washboard::profile;
namespace wc = washboard::core;

namespace {

wp::ProfileData flat_profile(std::size_t n, double spacing_m, double height_m) {
  wp::ProfileData d;
  d.source = "road.txt";
  d.spacing_m = spacing_m;
  d.height_m.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) d.height_m[i] = height_m * ((i % 3) - 1.0);
  return d;
}

}  // namespace

TEST_CASE("profile.json: every key, nulls with their reasons", "[profile][analysis]") {
  // 64 points every 0.05 m: 3.15 m, too short for ISO 8608 and the IRI.
  const wp::ProfileAnalysis a = wp::analyse_profile(flat_profile(64, 0.05, 1e-3), {});
  const auto j = nlohmann::json::parse(wp::to_json_text(a));
  for (const char* key : {"rms_m", "dominant_wavelength_m", "peak_prominence", "psd", "length_m",
                          "spacing_m", "periodic", "iso8608_class", "iri_m_per_km"})
    CHECK(j.contains(key));
  CHECK(j["iso8608_class"].is_null());
  CHECK(j["iso8608_class_reason"].get<std::string>().find("20 m") != std::string::npos);
  CHECK(j["iri_m_per_km"].is_null());
  CHECK(j["iri_m_per_km_reason"].get<std::string>().find("11 m") != std::string::npos);
  CHECK(j["rms_m"].get<double>() == Approx(1e-3 * std::sqrt(2.0 / 3)).epsilon(0.05));
}

TEST_CASE("heights whose variance overflows are refused, not written as null",
          "[profile][analysis]") {
  CHECK_THROWS_AS(wp::analyse_profile(flat_profile(64, 0.05, 1e200), {}), wp::InputError);
}

TEST_CASE("options that cannot apply are refused", "[profile][analysis]") {
  const wp::ProfileData d = flat_profile(100, 0.05, 1e-3);
  wp::AnalysisOptions o;
  o.band_min_m = 2, o.band_max_m = 1;
  CHECK_THROWS_AS(wp::analyse_profile(d, o), std::invalid_argument);
  o = {};
  o.segment_points = 101;
  CHECK_THROWS_AS(wp::analyse_profile(d, o), std::invalid_argument);
  o.periodic = true, o.segment_points = 64;
  CHECK_THROWS_AS(wp::analyse_profile(d, o), std::invalid_argument);
}

TEST_CASE("a stop request ends reading and analysis with core::Interrupted", "[profile][stop]") {
  std::atomic<bool> stop{true};
  wp::AnalysisOptions o;
  o.stop = &stop;
  CHECK_THROWS_AS(wp::analyse_profile(flat_profile(4096, 0.05, 1e-3), o), wc::Interrupted);
  // Each stage polls on its own: the PSD's segments and the IRI's samples.
  CHECK_THROWS_AS(wp::welch_spectrum(flat_profile(4096, 0.05, 1e-3).height_m, 0.05, 256, &stop),
                  wc::Interrupted);
  CHECK_THROWS_AS(wp::international_roughness_index(flat_profile(4096, 0.05, 1e-3).height_m, 0.05,
                                                    false, {}, &stop),
                  wc::Interrupted);
  wp::ProfileReadOptions r;
  r.stop = &stop;
  CHECK_THROWS_AS(wp::parse_profile("x,z\n0,1\n0.1,2\n", "road.csv", r), wc::Interrupted);
  stop = false;
  CHECK_NOTHROW(wp::analyse_profile(flat_profile(4096, 0.05, 1e-3), o));
}
