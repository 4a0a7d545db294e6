// core::NormalDeviates and core::Xoshiro256ss: portable, seeded, each mapping its own sequence.
#include "catch.h"

#include <cmath>
#include <cstdint>
#include <random>

#include "core/normal_deviates.h"

namespace wc = washboard::core;

TEST_CASE("normal deviates: xoshiro256** is portable and seeded", "[core][random]") {
  wc::Xoshiro256ss a(20240501), b(20240501), c(20240502);
  const auto x = a.next();
  CHECK(x == b.next());
  CHECK(x != c.next());
  // Known first output of splitmix64-seeded xoshiro256** for seed 0: pins the algorithm.
  wc::Xoshiro256ss z(0);
  CHECK(z.next() == 0x99EC5F36CB75F2B4ull);
}

TEST_CASE("normal deviates: mean 0 and variance 1 from every engine and offset", "[core][random]") {
  wc::NormalDeviates<wc::Xoshiro256ss> one(20240501, wc::UniformOffset::kHalf);
  wc::NormalDeviates<std::mt19937_64> pairs(7, wc::UniformOffset::kOne);
  double s1 = 0, s2 = 0, p1 = 0, p2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; i += 2) {
    const double g = one.one(), h = one.one();
    s1 += g + h;
    s2 += g * g + h * h;
    double a = 0, b = 0;
    pairs.pair(a, b);
    p1 += a + b;
    p2 += a * a + b * b;
  }
  CHECK(std::abs(s1 / n) < 0.03);
  CHECK(std::sqrt(s2 / n) == Approx(1.0).margin(0.02));
  CHECK(std::abs(p1 / n) < 0.03);
  CHECK(std::sqrt(p2 / n) == Approx(1.0).margin(0.02));
}

TEST_CASE("normal deviates: the offset is the uniform's, from the same 53 bits", "[core][random]") {
  wc::NormalDeviates<std::mt19937_64> half(42, wc::UniformOffset::kHalf);
  wc::NormalDeviates<std::mt19937_64> whole(42, wc::UniformOffset::kOne);
  std::mt19937_64 raw(42);
  for (int i = 0; i < 1000; ++i) {
    const double k = static_cast<double>(raw() >> 11);
    const double u = half.uniform(), v = whole.uniform();
    CHECK(u == (k + 0.5) * 0x1p-53);
    CHECK(v == (k + 1.0) * 0x1p-53);
    CHECK(u > 0);
    CHECK(u < 1);
    CHECK(v > 0);
    CHECK(v <= 1);
  }
  // one() draws two uniforms and keeps r cos φ: the first of pair()'s two deviates.
  wc::NormalDeviates<std::mt19937_64> p(5, wc::UniformOffset::kHalf),
      q(5, wc::UniformOffset::kHalf);
  double a = 0, b = 0;
  p.pair(a, b);
  CHECK(q.one() == a);
  CHECK(a != b);
}
