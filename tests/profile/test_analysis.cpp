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

TEST_CASE("a flat road and a pure ramp have no dominant wavelength, and say why",
          "[profile][analysis]") {
  wp::ProfileData d = flat_profile(4000, 0.05, 0);
  for (const double grade : {0.0, 0.01}) {
    for (std::size_t i = 0; i < d.height_m.size(); ++i)
      d.height_m[i] = 5e-3 + grade * d.spacing_m * static_cast<double>(i);
    const wp::ProfileAnalysis a = wp::analyse_profile(d, {});
    INFO("grade " << grade << ": rms " << a.rms_m << " m, dominant "
                  << (a.dominant.peak ? a.dominant.peak->wavelength_m : 0.0) << " m, prominence "
                  << a.peak_prominence.value_or(0) << "; " << a.dominant.reason);
    CHECK(a.rms_m < 1e-12);
    const auto j = nlohmann::json::parse(wp::to_json_text(a));
    CHECK(j["dominant_wavelength_m"].is_null());
    CHECK_THAT(j["dominant_wavelength_m_reason"].get<std::string>(),
               Catch::Contains("do not vary once their mean and line are removed"));
    CHECK(j["peak_prominence"].is_null());
    CHECK_THAT(j["peak_prominence_reason"].get<std::string>(), Catch::Contains("do not vary"));
  }
}

TEST_CASE("a loop whose ends do not meet is warned of, and one that closes is not",
          "[profile][analysis]") {
  // A 40 m loop of 0.62 m waves (64.5 of them: a half wave, whose ends meet as well).
  wp::ProfileData d = flat_profile(4000, 0.01, 0);
  for (std::size_t i = 0; i < d.height_m.size(); ++i)
    d.height_m[i] = 3e-3 * std::sin(2 * std::numbers::pi * 0.01 * static_cast<double>(i) / 0.62);
  wp::AnalysisOptions loop;
  loop.periodic = true;
  CHECK(wp::loop_ends_warning(d).empty());
  CHECK(wp::analyse_profile(d, loop).warnings.empty());
  // The same on a 1 % grade: the last height is 0.4 m above the first.
  for (std::size_t i = 0; i < d.height_m.size(); ++i)
    d.height_m[i] += 0.01 * 0.01 * static_cast<double>(i);
  const wp::ProfileAnalysis a = wp::analyse_profile(d, loop);
  REQUIRE(a.warnings.size() == 1);
  CHECK_THAT(a.warnings[0], Catch::StartsWith("road.txt: --periodic, but the loop's ends do not "
                                              "meet: the step from the last height back to the "
                                              "first is 399.9 mm, "));
  CHECK_THAT(a.warnings[0], Catch::Contains(" times the rms step between neighbours (0.23"));
  const auto j = nlohmann::json::parse(wp::to_json_text(a));
  REQUIRE(j["warnings"].size() == 1);
  CHECK(j["warnings"][0] == a.warnings[0]);
  // Open, the same heights are no loop and need no warning.
  CHECK(wp::analyse_profile(d, {}).warnings.empty());
  // The rule's edge: alternating +-1 mm, the last height raised so that the step from it back
  // to the first is just under, then just over, 5 rms steps.
  wp::ProfileData s = flat_profile(1000, 0.01, 0);
  for (std::size_t i = 0; i < s.height_m.size(); ++i) s.height_m[i] = i % 2 ? 1e-3 : -1e-3;
  const auto end_over_rms = [&s] {
    double sum = 0;
    for (std::size_t i = 1; i < s.height_m.size(); ++i)
      sum += std::pow(s.height_m[i] - s.height_m[i - 1], 2);
    return std::abs(s.height_m.back() - s.height_m.front()) / std::sqrt(sum / 999.0);
  };
  s.height_m.back() = 9e-3;
  CHECK(end_over_rms() == Approx(4.94).epsilon(0.01));
  CHECK(wp::loop_ends_warning(s).empty());
  s.height_m.back() = 11e-3;
  CHECK(end_over_rms() == Approx(5.90).epsilon(0.01));
  CHECK_THAT(wp::loop_ends_warning(s), Catch::Contains("5.9 times the rms step"));
}

TEST_CASE("a short open stretch is analysed whole, Hann-windowed, and says so",
          "[profile][analysis]") {
  // 4.5 m every 0.65 mm: a washboard of 0.62 m under 0.2 mm of noise-like texture.
  wp::ProfileData d = flat_profile(6924, 0.00065, 0);
  for (std::size_t i = 0; i < d.height_m.size(); ++i) {
    const double x = 0.00065 * static_cast<double>(i);
    d.height_m[i] = 4e-3 * std::sin(2 * std::numbers::pi * x / 0.62) + 2e-4 * std::cos(17.0 * i);
  }
  const wp::ProfileAnalysis a = wp::analyse_profile(d, {});
  INFO(a.dominant.reason);
  REQUIRE(a.dominant.peak);
  CHECK(a.dominant.peak->wavelength_m == Approx(0.62).epsilon(2e-3));
  CHECK(a.psd.segments == 1);
  CHECK(a.psd.segment_points == 6924);
  CHECK(a.psd.hann);
  const auto j = nlohmann::json::parse(wp::to_json_text(a));
  CHECK(j["psd"]["method"] == "hann_whole");
  CHECK_THAT(j["psd"]["whole_reason"].get<std::string>(),
             Catch::Contains("shorter than two half-overlapping Welch segments of 4 m"));
  // A band to 1 m: three half-overlapping segments of 2 m.
  wp::AnalysisOptions o;
  o.band_min_m = 0.1, o.band_max_m = 1;
  const wp::ProfileAnalysis b = wp::analyse_profile(d, o);
  INFO(b.dominant.reason);
  REQUIRE(b.dominant.peak);
  CHECK(b.dominant.peak->wavelength_m == Approx(0.62).epsilon(2e-3));
  CHECK(b.psd.segments == 3);
  CHECK(b.whole_reason.empty());
  // --segment-points still decides: 1024 points (0.67 m) cannot place a peak in 0.2 .. 2 m.
  o = {};
  o.segment_points = 1024;
  const wp::ProfileAnalysis c = wp::analyse_profile(d, o);
  CHECK_FALSE(c.dominant.peak);
  CHECK_THAT(c.dominant.reason, Catch::Contains("the Welch segment is 0.6656 m long"));
  CHECK(c.psd.segments == 12);
}
