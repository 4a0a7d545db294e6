// The strict profile reader.
#include "catch.h"

#include <string>

#include "profile/profile_data.h"

namespace wp = washboard::profile;

namespace {

std::string even_rows(std::size_t n, double spacing, const std::string& separator = " ") {
  std::string text;
  for (std::size_t i = 0; i < n; ++i)
    text += std::to_string(spacing * double(i)) + separator + std::to_string(0.5 * double(i % 7)) +
            "\n";
  return text;
}

std::string error_of(const std::string& text, const wp::ProfileReadOptions& o = {}) {
  try {
    wp::parse_profile(text, "road.txt", o);
  } catch (const wp::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("profile reader: header, comments, separators, units", "[profile][data]") {
  const std::string text = "# a profilometer run\ndistance height\n" + even_rows(64, 0.1, ",\t");
  const wp::ProfileData d = wp::parse_profile(text, "road.txt");
  CHECK(d.height_m.size() == 64);
  CHECK(d.spacing_m == Approx(0.1));
  CHECK(d.height_m[1] == Approx(0.5e-3));  // mm by default
  wp::ProfileReadOptions o;
  o.x_unit = wp::LengthUnit::kMillimetre;
  o.z_unit = wp::LengthUnit::kMetre;
  const wp::ProfileData m = wp::parse_profile(even_rows(64, 100) + "# end\n", "road.txt", o);
  CHECK(m.spacing_m == Approx(0.1));
  CHECK(m.height_m[1] == Approx(0.5));
}

TEST_CASE("profile reader: each defect names its line", "[profile][data]") {
  std::string rows = even_rows(70, 0.1);
  CHECK_THAT(error_of("x z\n0 1\n0.1\n" + rows),
             Catch::StartsWith("road.txt:3: expected 2 columns"));
  CHECK_THAT(error_of("0 1\n0.1 nan\n"), Catch::StartsWith("road.txt:2: height must be finite"));
  CHECK_THAT(error_of("0 1\n0.1 2\n0.05 3\n"),
             Catch::StartsWith("road.txt:3: distance must increase"));
  CHECK_THAT(error_of(even_rows(63, 0.1)), Catch::StartsWith("road.txt: only 63 points"));
  CHECK_THAT(error_of("0 1\n" + std::string(5000, '1') + " 2\n"),
             Catch::StartsWith("road.txt:2: line longer than 4096 bytes"));
  // One step 2 % long on line 11 (the next one is then short).
  std::string uneven;
  for (int i = 0; i < 70; ++i) uneven += std::to_string(0.1 * i + (i >= 10 ? 0.002 : 0)) + " 1\n";
  CHECK_THAT(error_of(uneven), Catch::StartsWith("road.txt:11: uneven spacing"));
  wp::ProfileReadOptions o;
  o.resample = true;
  const wp::ProfileData d = wp::parse_profile(uneven, "road.txt", o);
  CHECK(d.resampled);
  CHECK(d.height_m.size() == 70);
}

TEST_CASE("profile reader: a NUL or control byte in a bad token is shown escaped, not cut",
          "[profile][data]") {
  // what() is read as a C string: a raw NUL would end the message inside the quote.
  using namespace std::string_literals;
  const std::string message = error_of("0 1\n0.1 1\0x\n"s + even_rows(70, 0.1));
  CHECK(message == "road.txt:2: height is not a number: '1\\x00x'");
  CHECK(error_of("0 1\n\x01\x7f 2\n" + even_rows(70, 0.1)) ==
        "road.txt:2: distance is not a number: '\\x01\\x7f'");
  CHECK(error_of("0 1\n0.1 1e400\n" + even_rows(70, 0.1)) ==
        "road.txt:2: height is out of range of a double: '1e400'");
  // A long token is cut after 40 of its bytes, escapes counted as the bytes they stand for.
  const std::string nuls(50, '\0');
  const std::string shown = error_of("0 1\n0.1 " + nuls + "\n" + even_rows(70, 0.1));
  std::string expected = "road.txt:2: height is not a number: '";
  for (int i = 0; i < 40; ++i) expected += "\\x00";
  CHECK(shown == expected + "...'");
}
