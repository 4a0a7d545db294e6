// washboard profile as a user runs it: files written, null-with-reason, bad files refused.
#include "catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "run_washboard.h"

using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;

namespace {

// A washboard of pitch 0.62 m and 6 mm amplitude on a gently undulating road, heights in
// mm, distance in m (or mm) from 0, a header and a comment.
std::string washboard_road(std::size_t n, double spacing_m, double x_scale = 1,
                           bool header = true) {
  std::string text = header ? "# test road\ndistance height\n" : "";
  char line[96];
  for (std::size_t i = 0; i < n; ++i) {
    const double x = spacing_m * static_cast<double>(i);
    const double z_mm = 6 * std::sin(2 * std::numbers::pi * x / 0.62) +
                        40 * std::sin(2 * std::numbers::pi * x / 37.0) + 0.3 * std::cos(17.0 * i);
    std::snprintf(line, sizeof line, "%.6f,%.6f\n", x * x_scale, z_mm);
    text += line;
  }
  return text;
}

nlohmann::json profile_json(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "profile.json"));
}

std::string run_args(const fs::path& data, const fs::path& out, const std::string& extra = "") {
  return "profile --data " + data.string() + " --out " + out.string() + " " + extra;
}

}  // namespace

TEST_CASE("profile cli: a washboard road gives its pitch, class, IRI and the three files",
          "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-good");
  std::ofstream(dir / "road.csv") << washboard_road(4000, 0.05);  // 200 m
  const auto r = run_washboard(run_args(dir / "road.csv", dir / "out"));
  REQUIRE(r.status == 0);
  CHECK(r.out.find("profile.json") != std::string::npos);
  for (const char* file : {"profile.json", "profile.png", "psd.png"})
    CHECK(fs::file_size(dir / "out" / file) > 100);
  const auto j = profile_json(dir / "out");
  CHECK(j["dominant_wavelength_m"].get<double>() == Approx(0.62).epsilon(0.01));
  CHECK(j["peak_prominence"].get<double>() > 100);
  CHECK(j["spacing_m"].get<double>() == Approx(0.05));
  CHECK(j["length_m"].get<double>() == Approx(199.95));
  CHECK(j["periodic"] == false);
  CHECK(j["iso8608_class"].is_string());
  CHECK(j["iri_m_per_km"].get<double>() > 0);
  CHECK(j["rms_m"].get<double>() == Approx(std::sqrt((36.0 + 1600.0) / 2) * 1e-3).epsilon(0.05));
  CHECK(j["psd"]["n_cycles_per_m"].size() == j["psd"]["gd_m3"].size());
  CHECK_FALSE(j.contains("iri_m_per_km_reason"));

  // The same road with distances in mm and --x-unit mm: the same result, to the digit.
  std::ofstream(dir / "road_mm.csv") << washboard_road(4000, 0.05, 1000);
  REQUIRE(run_washboard(run_args(dir / "road_mm.csv", dir / "out_mm", "--x-unit mm")).status == 0);
  const auto mm = profile_json(dir / "out_mm");
  CHECK(mm["dominant_wavelength_m"].get<double>() ==
        Approx(j["dominant_wavelength_m"].get<double>()).epsilon(1e-9));
  CHECK(mm["iri_m_per_km"].get<double>() == Approx(j["iri_m_per_km"].get<double>()).epsilon(1e-9));
  // Without it, the millimetres read as metres: a 620 m "washboard", out of the band.
  REQUIRE(run_washboard(run_args(dir / "road_mm.csv", dir / "out_m")).status == 0);
  CHECK(profile_json(dir / "out_m")["dominant_wavelength_m"].is_null());
}

TEST_CASE("profile cli: a 1 Hz logger's coarse profile gives nulls with reasons",
          "[profile][cli]") {
  // 20 m between points (72 km/h at 1 Hz), 4 km: nothing shorter than 40 m is resolved.
  const fs::path dir = fresh_dir("profile-cli-coarse");
  std::string text;
  for (int i = 0; i < 200; ++i)
    text += std::to_string(20 * i) + "\t" + std::to_string(30 * std::sin(0.1 * i)) + "\n";
  std::ofstream(dir / "logger.txt") << text;
  const auto r = run_washboard(run_args(dir / "logger.txt", dir / "out"));
  REQUIRE(r.status == 0);
  const auto j = profile_json(dir / "out");
  CHECK(j["dominant_wavelength_m"].is_null());
  CHECK_THAT(j["dominant_wavelength_m_reason"].get<std::string>(),
             Catch::Contains("0 bins in the band"));
  CHECK(j["peak_prominence"].is_null());
  CHECK(j["iri_m_per_km"].is_null());
  CHECK_THAT(j["iri_m_per_km_reason"].get<std::string>(),
             Catch::Contains("coarser than the 0.25 m"));
  CHECK(j["iso8608_class"].is_null());
  CHECK_THAT(j["iso8608_class_reason"].get<std::string>(), Catch::Contains("spacing of at most"));
}

TEST_CASE("profile cli: a loop (--periodic) is analysed whole", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-loop");
  // 31 m loop, 50 waves of 0.62 m, every 0.01 m.
  std::string text;
  for (int i = 0; i < 3100; ++i)
    text += std::to_string(0.01 * i) + " " +
            std::to_string(5 * std::sin(2 * std::numbers::pi * i / 62.0)) + "\n";
  std::ofstream(dir / "loop.txt") << text;
  REQUIRE(run_washboard(run_args(dir / "loop.txt", dir / "out", "--periodic")).status == 0);
  const auto j = profile_json(dir / "out");
  CHECK(j["periodic"] == true);
  CHECK(j["length_m"].get<double>() == Approx(31.0));
  CHECK(j["psd"]["method"] == "periodogram");
  CHECK(j["dominant_wavelength_m"].get<double>() == Approx(0.62).epsilon(1e-6));
  CHECK(j["rms_m"].get<double>() == Approx(5e-3 / std::sqrt(2.0)).epsilon(1e-6));
}

TEST_CASE("profile cli: bad files exit 2 with the line, nothing written", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-bad");
  const std::string good = washboard_road(100, 0.05);
  const std::string rows = washboard_road(100, 0.05, 1, false);
  // Row 10 (distance 0.45 m) left out: one step of 0.1 m on line 10.
  std::string gap = rows;
  const auto row10 = gap.find("0.450000,");
  gap.erase(row10, gap.find('\n', row10) + 1 - row10);
  struct Case {
    const char* name;
    std::string text;
    std::string message;
  };
  std::string decreasing = good;
  decreasing.insert(decreasing.find("0.250000,"), "0.100000,1\n");
  const Case cases[] = {
      {"one_column.txt", "x z\n0 1\n0.05\n" + rows, "one_column.txt:3: expected 2 columns"},
      {"nan.txt", "0 1\n0.05 NaN\n" + rows, "nan.txt:2: height must be finite"},
      {"decreasing.txt", decreasing, "decreasing.txt:8: distance must increase"},
      {"few.txt", washboard_road(20, 0.05), "few.txt: only 20 points; a profile needs at least 64"},
      {"uneven.txt", gap, "uneven.txt:10: uneven spacing"},
      {"text.txt", "x z\n0 1\nfoo bar\n" + rows, "text.txt:3: distance is not a number: 'foo'"},
      {"empty.txt", "", "empty.txt: only 0 points"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / c.name) << c.text;
    const auto r = run_washboard(run_args(dir / c.name, dir / "out"));
    INFO(c.name << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("washboard: error: " + dir.string()) == 0);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(washboard::testing::count_lines(r.err) == 1);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  // A 256 MiB line (sparse: no disk used), inside the file limit, is refused at its line
  // after 4 kB, not read whole; a 1 GiB file, beyond the limit, by its size, before a byte.
  {
    std::ofstream(dir / "huge.txt") << "0 1\n";
    fs::resize_file(dir / "huge.txt", std::uintmax_t{1} << 28);
    const auto r = run_washboard(run_args(dir / "huge.txt", dir / "out"));
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("huge.txt:2: line longer than 4096 bytes") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::resize_file(dir / "huge.txt", std::uintmax_t{1} << 30);
    const auto big = run_washboard(run_args(dir / "huge.txt", dir / "out"));
    INFO(big.err);
    CHECK(big.status == 2);
    CHECK(big.err.find("the profile is larger than the 512 MiB limit") != std::string::npos);
    CHECK(washboard::testing::count_lines(big.err) == 1);
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove(dir / "huge.txt");
  }
  // Bad options: exit 2, nothing written.
  std::ofstream(dir / "good.txt") << good;
  for (const char* extra : {"--band 2,0.2", "--band x", "--z-unit cm", "--segment-points 4000",
                            "--periodic --segment-points 64"}) {
    const auto r = run_washboard(run_args(dir / "good.txt", dir / "out", extra));
    INFO(extra << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

TEST_CASE("profile cli: --resample interpolates an uneven profile", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-resample");
  std::string text;
  for (int i = 0; i < 200; ++i)
    text += std::to_string(0.05 * i + (i % 2 ? 0.01 : 0)) + " " + std::to_string(i % 5) + "\n";
  std::ofstream(dir / "jitter.txt") << text;
  CHECK(run_washboard(run_args(dir / "jitter.txt", dir / "out")).status == 2);
  REQUIRE(run_washboard(run_args(dir / "jitter.txt", dir / "out", "--resample")).status == 0);
  CHECK(profile_json(dir / "out")["resampled"] == true);
}

TEST_CASE("profile cli: the data file is never replaced by an output", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-own");
  const std::string good = washboard_road(100, 0.05);
  std::ofstream(dir / "profile.json") << good;
  const auto r = run_washboard(run_args(dir / "profile.json", dir));
  CHECK(r.status == 2);
  CHECK(r.err.find("is the data file") != std::string::npos);
  CHECK(slurp(dir / "profile.json") == good);
  CHECK_FALSE(fs::exists(dir / "psd.png"));
}

TEST_CASE("profile cli: --periodic on an open stretch whose ends do not meet is warned of",
          "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-ends");
  // 200 m on a 1 % grade: the last height is 2 m above the first.
  std::string text;
  char line[64];
  for (int i = 0; i < 4000; ++i) {
    const double x = 0.05 * i;
    std::snprintf(line, sizeof line, "%.2f %.4f\n", x,
                  10 * x + 6 * std::sin(2 * std::numbers::pi * x / 0.62));
    text += line;
  }
  std::ofstream(dir / "grade.txt") << text;
  const auto r = run_washboard(run_args(dir / "grade.txt", dir / "out", "--periodic"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(washboard::testing::count_lines(r.err) == 1);
  CHECK(r.err.find("washboard: warning: " + (dir / "grade.txt").string() +
                   ": --periodic, but the loop's ends do not meet: the step from the last "
                   "height back to the first is ") == 0);
  const auto j = profile_json(dir / "out");
  REQUIRE(j["warnings"].size() == 1);
  CHECK_THAT(j["warnings"][0].get<std::string>(), Catch::Contains("ends do not meet"));
  // Without --periodic: no warning, and the grade is taken out as the line it is.
  const auto open = run_washboard(run_args(dir / "grade.txt", dir / "open"));
  REQUIRE(open.status == 0);
  CHECK(open.err.empty());
  CHECK(profile_json(dir / "open")["warnings"].empty());
}

TEST_CASE("profile cli: a loop that closes has no warning", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-closed");
  std::string text;
  for (int i = 0; i < 3100; ++i)
    text += std::to_string(0.01 * i) + " " +
            std::to_string(5 * std::sin(2 * std::numbers::pi * i / 62.0)) + "\n";
  std::ofstream(dir / "loop.txt") << text;
  const auto r = run_washboard(run_args(dir / "loop.txt", dir / "out", "--periodic"));
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(profile_json(dir / "out")["warnings"].empty());
}

TEST_CASE("profile cli: a 4.5 m stretch sampled every 0.65 mm is analysed whole, and says so",
          "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-short");
  std::string text;
  char line[64];
  for (int i = 0; i < 6924; ++i) {
    const double x = 0.00065 * i;
    std::snprintf(line, sizeof line, "%.5f %.4f\n", x,
                  4 * std::sin(2 * std::numbers::pi * x / 0.62) + 0.2 * std::cos(17.0 * i));
    text += line;
  }
  std::ofstream(dir / "short.txt") << text;
  const auto r = run_washboard(run_args(dir / "short.txt", dir / "out"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("washboard: note: the 4.5 m stretch is shorter than two half-overlapping "
                   "Welch segments of 4 m") == 0);
  const auto j = profile_json(dir / "out");
  CHECK(j["dominant_wavelength_m"].get<double>() == Approx(0.62).epsilon(2e-3));
  CHECK(j["psd"]["method"] == "hann_whole");
  CHECK(j["psd"]["segments"] == 1);
  CHECK_THAT(j["psd"]["whole_reason"].get<std::string>(),
             Catch::Contains("analysed whole") || Catch::Contains("whole stretch"));
  // --band 0.1,1: segments of 2 m, three of them.
  const auto narrow = run_washboard(run_args(dir / "short.txt", dir / "narrow", "--band 0.1,1"));
  REQUIRE(narrow.status == 0);
  CHECK(narrow.out.find("note") == std::string::npos);
  const auto n = profile_json(dir / "narrow");
  CHECK(n["dominant_wavelength_m"].get<double>() == Approx(0.62).epsilon(2e-3));
  CHECK(n["psd"]["method"] == "welch");
  CHECK(n["psd"]["segments"] == 3);
  // --segment-points still decides.
  const auto fixed =
      run_washboard(run_args(dir / "short.txt", dir / "fixed", "--segment-points 1024"));
  REQUIRE(fixed.status == 0);
  CHECK(profile_json(dir / "fixed")["dominant_wavelength_m"].is_null());
  CHECK(profile_json(dir / "fixed")["psd"]["segment_points"] == 1024);
}

TEST_CASE("profile cli: a flat road has no dominant wavelength", "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-flat");
  std::string text;
  for (int i = 0; i < 4000; ++i) text += std::to_string(0.05 * i) + " 3.0\n";
  std::ofstream(dir / "flat.txt") << text;
  const auto r = run_washboard(run_args(dir / "flat.txt", dir / "out"));
  REQUIRE(r.status == 0);
  const auto j = profile_json(dir / "out");
  INFO(j.dump());
  CHECK(j["dominant_wavelength_m"].is_null());
  CHECK_THAT(j["dominant_wavelength_m_reason"].get<std::string>(), Catch::Contains("do not vary"));
  CHECK(j["peak_prominence"].is_null());
}

TEST_CASE("profile cli: --out at the root or a link to nothing is refused before any work",
          "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-target");
  // An empty data file: were the target not refused first, the data would be (only 0 points).
  std::ofstream(dir / "empty.txt") << "";
  for (const std::string out : {"/", "/tmp/..", "//"}) {
    const auto r = run_washboard(run_args(dir / "empty.txt", out));
    INFO(out << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(washboard::testing::count_lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::StartsWith("washboard: error: " + out) &&
                          Catch::Contains("the root of the file system"));
  }
  const std::string good = washboard_road(100, 0.05);
  std::ofstream(dir / "good.txt") << good;
  fs::create_symlink(dir / "nowhere", dir / "link");
  for (const fs::path& out : {dir / "link", dir / "link" / "sub"}) {
    const auto r = run_washboard(run_args(dir / "good.txt", out));
    INFO(out << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(washboard::testing::count_lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::StartsWith("washboard: error: " + (dir / "link").string() +
                                        ": is a symbolic link to nothing; make it point at a "
                                        "directory or remove it"));
    CHECK(fs::is_symlink(fs::symlink_status(dir / "link")));
    CHECK_FALSE(fs::exists(dir / "nowhere"));
  }
}

TEST_CASE("profile cli: a NUL in a bad token is shown as \\x00, the message whole",
          "[profile][cli]") {
  const fs::path dir = fresh_dir("profile-cli-nul");
  std::ofstream(dir / "nul.txt", std::ios::binary)
      << std::string("0 1\n0.05 1\0x\n", 13) << washboard_road(100, 0.05, 1, false);
  const auto r = run_washboard(run_args(dir / "nul.txt", dir / "out"));
  CHECK(r.status == 2);
  CHECK(r.err == "washboard: error: " + (dir / "nul.txt").string() +
                     ":2: height is not a number: '1\\x00x'\n");
  CHECK_FALSE(fs::exists(dir / "out"));
}
