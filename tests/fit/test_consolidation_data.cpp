#include "catch.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/normal_deviates.h"
#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/input_error.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

namespace {

const std::string kMeta = "# soil: test\n# specimen_diameter_m: 0.06\n";

// Every bad case: parse throws InputError, names the file and the line, and says why.
void expect_error(const std::string& text, int line, const std::string& words) {
  try {
    parse_consolidation_csv(text, "bad.csv");
    FAIL("no InputError for:\n" << text);
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == "bad.csv");
    CHECK(e.line() == line);
    const std::string prefix = line > 0 ? "bad.csv:" + std::to_string(line) + ": " : "bad.csv: ";
    CHECK(std::string(e.what()).rfind(prefix, 0) == 0);
    CHECK(std::string(e.what()).find(words) != std::string::npos);
  }
}

std::string five_loads() {
  std::string s = kMeta + "mass_kg,time_s,settlement_mm\n";
  for (double m : {0.4, 0.8, 1.6, 3.2, 6.4})
    for (int i = 1; i <= 3; ++i)
      s += std::to_string(m) + "," + std::to_string(i * 10) + ",-" + std::to_string(0.1 * i) + "\n";
  return s;
}

}  // namespace

TEST_CASE("consolidation CSV: a valid file is read with metadata and pressures", "[fit][csv]") {
  const std::string text =
      "\xEF\xBB\xBF# synthetic: true\r\n# seed: 7\n# specimen_diameter_m: 0.05\n"
      "# specimen_height_m: 0.03\n  mass_kg,time_s,settlement_mm  \r\n"
      "# a comment\n0.4, 6, -0.066\n0.4,9,-0.098\n\n0.8,6,0\n0.8,9,-1e-1\n";
  const Dataset d = parse_consolidation_csv(text, "ok.csv");
  CHECK(d.synthetic);
  CHECK(d.metadata.at("seed") == "7");
  CHECK(d.specimen_diameter_m == 0.05);
  CHECK(d.specimen_height_m == 0.03);
  REQUIRE(d.loads.size() == 2);
  CHECK(d.loads[0].readings.size() == 2);
  CHECK(d.loads[0].readings[1].line == 8);
  CHECK(d.loads[1].readings[1].settlement_mm == -0.1);
  CHECK(d.loads[1].first_line == 10);
  CHECK(d.loads[0].pressure_Pa ==
        Approx(0.4 * 9.80665 / (std::numbers::pi * 0.025 * 0.025)).epsilon(1e-15));
}

TEST_CASE("consolidation CSV: default specimen is 60 mm x 20 mm", "[fit][csv]") {
  const Dataset d = parse_consolidation_csv("mass_kg,time_s,settlement_mm\n6.4,6,-0.1\n", "x.csv");
  CHECK(d.specimen_diameter_m == 0.06);
  CHECK(d.specimen_height_m == 0.02);
  CHECK_FALSE(d.synthetic);
  CHECK(d.loads[0].pressure_Pa == Approx(22197.7148).epsilon(1e-8));
}

TEST_CASE("consolidation CSV: every defect is an InputError with its line", "[fit][csv]") {
  const std::string H = "mass_kg,time_s,settlement_mm\n";
  SECTION("empty file") {
    expect_error("", 0, "empty file");
  }
  SECTION("blank and comment only") {
    expect_error("\n  \n", 0, "empty file");
  }
  SECTION("metadata only, no header") {
    expect_error("# soil: x\n", 0, "no header");
  }
  SECTION("header but no data") {
    expect_error(kMeta + H + "\n", 3, "no readings");
  }
  SECTION("missing column") {
    expect_error(kMeta + "mass_kg,time_s\n0.4,6\n", 3, "missing column 'settlement_mm'");
  }
  SECTION("misnamed column") {
    expect_error(kMeta + "mass_kg,time,settlement_mm\n", 3, "'time'");
  }
  SECTION("extra header column") {
    expect_error(kMeta + "mass_kg,time_s,settlement_mm,x\n", 3, "4 columns");
  }
  SECTION("wrong column count in a row") {
    expect_error(kMeta + H + "0.4,6,-0.1\n0.4,9\n", 5, "expected 3 columns");
  }
  SECTION("too many columns in a row") {
    expect_error(H + "0.4,6,-0.1,2\n", 2, "found 4");
  }
  SECTION("non-number") {
    expect_error(H + "0.4,6,-0.1\n0.4,nine,-0.2\n", 3, "not a number");
  }
  SECTION("trailing garbage") {
    expect_error(H + "0.4,6,-0.1mm\n", 2, "not a number");
  }
  SECTION("empty field") {
    expect_error(H + "0.4,,-0.1\n", 2, "time_s is not a number");
  }
  SECTION("NaN") {
    expect_error(H + "0.4,6,nan\n", 2, "must be finite");
  }
  SECTION("infinity") {
    expect_error(H + "0.4,inf,-0.1\n", 2, "must be finite");
  }
  SECTION("time not increasing") {
    expect_error(H + "0.4,6,-0.1\n0.4,9,-0.2\n0.4,8,-0.3\n", 4, "does not increase");
  }
  SECTION("duplicate reading") {
    expect_error(H + "0.4,6,-0.1\n0.4,6,-0.1\n", 3, "duplicate reading");
  }
  SECTION("load not contiguous") {
    expect_error(H + "0.4,6,-0.1\n0.8,6,-0.1\n0.4,9,-0.2\n", 4, "not contiguous");
  }
  SECTION("positive settlement") {
    expect_error(H + "0.4,6,0.001\n", 2, "must be <= 0");
  }
  SECTION("zero mass") {
    expect_error(H + "0,6,-0.1\n", 2, "mass_kg must be positive");
  }
  SECTION("negative mass") {
    expect_error(H + "-1,6,-0.1\n", 2, "mass_kg must be positive");
  }
  SECTION("zero time") {
    expect_error(H + "0.4,0,0\n", 2, "time_s must be positive");
  }
  SECTION("bad specimen diameter") {
    expect_error("# soil: x\n# specimen_diameter_m: sixty\n" + H, 2, "specimen_diameter_m");
  }
  SECTION("non-positive specimen height") {
    expect_error("# specimen_height_m: -0.02\n" + H, 1, "positive number");
  }
  SECTION("bad synthetic flag") {
    expect_error("# synthetic: maybe\n" + H, 1, "true or false");
  }
  SECTION("bad seed") {
    expect_error("# seed: -3\n" + H, 1, "seed");
  }
  SECTION("repeated metadata key") {
    expect_error("# a: 1\n# a: 2\n" + H, 2, "repeated");
  }
  SECTION("metadata after header") {
    expect_error(H + "0.4,6,-0.1\n# seed: 1\n", 3, "after");
  }
}

TEST_CASE("consolidation CSV: a missing file is an InputError", "[fit][csv]") {
  CHECK_THROWS_AS(read_consolidation_csv("/nonexistent/dir/x.csv"), InputError);
}

TEST_CASE("fit: fewer loads than the P-laws need is an InputError naming the file", "[fit][csv]") {
  std::string s = kMeta + "mass_kg,time_s,settlement_mm\n";
  for (double m : {0.4, 0.8, 1.6})
    for (int i = 1; i <= 20; ++i)
      s +=
          std::to_string(m) + "," + std::to_string(i * 10) + ",-" + std::to_string(0.01 * i) + "\n";
  const Dataset d = parse_consolidation_csv(s, "three.csv");
  try {
    fit_consolidation(d, FitOptions{}, nullptr);  // 0.4 kg excluded: two loads remain
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == "three.csv");
    CHECK(std::string(e.what()).find("need at least 3") != std::string::npos);
  }
}

TEST_CASE("fit: a load with too few softness points is an InputError at its first line",
          "[fit][csv]") {
  const Dataset d = parse_consolidation_csv(five_loads(), "short.csv");
  try {
    fit_consolidation(d, FitOptions{}, nullptr);
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.line() == 4);  // first reading of 0.4 kg
    CHECK(std::string(e.what()).find("needs 16") != std::string::npos);
  }
}

TEST_CASE("fit: an unknown method is an InputError", "[fit][csv]") {
  const Dataset d = parse_consolidation_csv(five_loads(), "m.csv");
  FitOptions o;
  o.methods = {"paper", "magic"};
  CHECK_THROWS_AS(fit_consolidation(d, o, nullptr), InputError);
}

TEST_CASE("consolidation CSV: mutated files either parse or throw InputError", "[fit][csv]") {
  // A cheap stand-in for fuzzing: byte flips, deletions and duplications of a valid file must
  // never crash the reader or escape as anything but InputError.
  const std::string base = five_loads();
  const std::string alphabet = "0123456789.,-+e#:\n\r \tnaifx";
  washboard::core::Xoshiro256ss rng(99);
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s = base;
    const int edits = 1 + static_cast<int>(rng.next() % 4);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t at = rng.next() % s.size();
      switch (rng.next() % 3) {
        case 0:
          s[at] = alphabet[rng.next() % alphabet.size()];
          break;
        case 1:
          s.erase(at, 1 + rng.next() % 8);
          break;
        default:
          s.insert(at, s.substr(at, 1 + rng.next() % 12));
          break;
      }
    }
    try {
      const Dataset d = parse_consolidation_csv(s, "mut.csv");
      for (const Load& l : d.loads) {
        REQUIRE(l.mass_kg > 0);
        for (std::size_t i = 0; i < l.readings.size(); ++i) {
          REQUIRE(l.readings[i].settlement_mm <= 0);
          REQUIRE(l.readings[i].time_s > 0);
          if (i > 0) REQUIRE(l.readings[i].time_s > l.readings[i - 1].time_s);
        }
      }
      ++parsed;
    } catch (const InputError& e) {
      REQUIRE(std::string(e.what()).rfind("mut.csv", 0) == 0);
      ++rejected;
    }
  }
  CHECK(parsed > 0);
  CHECK(rejected > 0);
}

TEST_CASE("consolidation CSV: a NUL or control byte in a bad token is escaped, the message whole",
          "[fit][csv]") {
  const std::string header = kMeta + "mass_kg,time_s,settlement_mm\n";
  expect_error(header + std::string("0.4,6,0.0\0x\n", 12), 4,
               "settlement_mm is not a number: '0.0\\x00x'");
  expect_error(header + "0.4,6\x01,0.0\n", 4, "time_s is not a number: '6\\x01'");
  // A number beyond a double is out of range, not "not a number" (core::parse_double).
  expect_error(header + "0.4,1e400,-0.1\n", 4, "time_s is out of range of a double: '1e400'");
  // A runaway token is cut after 40 bytes, not echoed whole.
  expect_error(header + "0.4,6," + std::string(5000, '9') + "z\n", 4,
               "'" + std::string(40, '9') + "...'");
}
