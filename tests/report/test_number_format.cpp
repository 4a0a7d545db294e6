#include "report/number_format.h"

#include "catch.h"

using washboard::report::round_to_uncertainty;
using washboard::report::uncertainty;
using washboard::report::with_uncertainty;

TEST_CASE("number format: two significant digits of sigma, the value to the same place",
          "[format]") {
  CHECK(with_uncertainty(0.1607, 0.001312) == "0.1607 ± 0.0013");
  CHECK(with_uncertainty(5.82, 2.57) == "5.8 ± 2.6");
  CHECK(with_uncertainty(41.3, 19.0) == "41 ± 19");
  CHECK(with_uncertainty(0.0999, 0.0048) == "0.0999 ± 0.0048");
  CHECK(with_uncertainty(-8.617, 0.013) == "-8.617 ± 0.013");
  CHECK(with_uncertainty(56789, 1234) == "56800 ± 1200");
}

TEST_CASE("number format: a sigma that rounds up to the next power of ten", "[format]") {
  // 0.0996 rounds to 0.10: still two significant digits, one place fewer.
  CHECK(with_uncertainty(1.2345, 0.0996) == "1.23 ± 0.10");
  CHECK(with_uncertainty(3.0, 9.96) == "3 ± 10");
}

TEST_CASE("number format: far from one, a shared power of ten", "[format]") {
  CHECK(with_uncertainty(1.234e-6, 4.5e-8) == "(1.234 ± 0.045)·10⁻⁶");
  CHECK(with_uncertainty(6.1e7, 2.2e6) == "(6.10 ± 0.22)·10⁷");
  const auto r = round_to_uncertainty(1.234e-6, 4.5e-8);
  CHECK(r.value == "1.234");
  CHECK(r.sigma == "0.045");
  CHECK(r.exponent == -6);
}

TEST_CASE("number format: missing or degenerate sigma", "[format]") {
  CHECK(with_uncertainty(2.5, 0) == "2.5 (σ n/a)");
  CHECK(with_uncertainty(2.5, std::nan("")) == "2.5 (σ n/a)");
  CHECK(with_uncertainty(std::nan(""), 0.1) == "n/a");
  CHECK(with_uncertainty(-0.0004, 0.013) == "0.000 ± 0.013");
  CHECK(uncertainty(0.001312) == "0.0013");
  CHECK(uncertainty(21.4) == "21");
  CHECK(uncertainty(1.23e-8) == "1.2·10⁻⁸");
}
