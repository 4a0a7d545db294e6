#include "catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

TEST_CASE("synthetic: the quadratics pass through the docs/model.md anchors", "[fit][synth]") {
  const SynthRecipe r;
  struct Anchor {
    double P, alpha, gamma_a, beta, dHc;
  };
  const Anchor anchors[] = {{pressure_Pa(0.4, 0.06), 0.16, -8.1, 2.4, -4.5},
                            {pressure_Pa(6.4, 0.06), 0.12, -8.9, 3.8, -7.8},
                            {61291.6, 0.09, -8.64, 3.92, -9.23}};
  for (const Anchor& a : anchors) {
    const TruthParameters t = truth_at(r, a.P);
    // docs/model.md §4 and samples/synthetic.toml print the coefficients to 8 digits: the anchors
    // hold to about 1e-7.
    CHECK(t.alpha_per_mm == Approx(a.alpha).margin(1e-6));
    CHECK(t.gamma_a == Approx(a.gamma_a).margin(1e-6));
    CHECK(t.beta_per_mm == Approx(a.beta).margin(1e-6));
    CHECK(t.dHc_mm == Approx(a.dHc).margin(1e-5));
    CHECK(t.gamma_b == Approx(a.gamma_a + (a.alpha - a.beta) * a.dHc).margin(1e-4));
  }
}

TEST_CASE("synthetic: the ODE truth matches the closed form of a single line", "[fit][synth]") {
  // With identical lines the smooth minimum is the line lowered by s log10 2, and
  // d(dH)/dt = -A 10^(b dH) integrates to dH = -ln(1 + b ln10 A t) / (b ln10).
  SynthRecipe r;
  r.alpha_per_mm = r.beta_per_mm = {0, 0, 2.0};
  r.gamma_a = r.gamma_b = {0, 0, -8.0};
  const double m = 3.2, P = pressure_Pa(m, r.specimen_diameter_m);
  const double A = 1000 * P * std::pow(10.0, -8.0 - r.smooth_min_width_log10c * std::log10(2.0));
  const double b = 2.0 * std::log(10.0);
  const auto y = truth_settlement_mm(r, m);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double exact = -std::log1p(b * A * r.times_s[i]) / b;
    CHECK(y[i] == Approx(exact).epsilon(1e-9));
  }
}

TEST_CASE("synthetic: the truth is converged to its tolerance", "[fit][synth]") {
  SynthRecipe fine;
  fine.ode_rtol = 1e-12;
  const SynthRecipe r;
  for (double m : r.masses_kg) {
    const auto a = truth_settlement_mm(r, m), b = truth_settlement_mm(fine, m);
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == Approx(b[i]).epsilon(1e-9));
  }
}

TEST_CASE("synthetic: the 6.4 kg curve looks like the paper's description", "[fit][synth]") {
  const SynthRecipe r;
  const Dataset d = parse_consolidation_csv(synthesize_csv(r), "synth.csv");
  REQUIRE(d.loads.size() == 5);
  const Load& l = d.loads.back();
  CHECK(l.mass_kg == 6.4);
  int dropped = 0;
  auto pts = softness_points(l, &dropped);
  CHECK(dropped == 0);
  REQUIRE(pts.size() == 19);
  // Softness points in time order run from right (dH ~ 0) to left.
  CHECK(pts[0].dH_mid_mm > -0.5);
  CHECK(pts[9].dH_mid_mm == Approx(-4.8).margin(0.4));
  CHECK(pts[13].dH_mid_mm == Approx(-8.2).margin(0.15));
  CHECK(pts[18].dH_mid_mm == Approx(-8.5).margin(0.15));
}

TEST_CASE("synthetic: the generator is portable and seeded", "[fit][synth]") {
  Xoshiro256ss a(20240501), b(20240501), c(20240502);
  const auto x = a.next();
  CHECK(x == b.next());
  CHECK(x != c.next());
  // Known first output of splitmix64-seeded xoshiro256** for seed 0: pins the algorithm.
  Xoshiro256ss z(0);
  CHECK(z.next() == 0x99EC5F36CB75F2B4ull);
  double s1 = 0, s2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double g = a.normal();
    s1 += g;
    s2 += g * g;
  }
  CHECK(std::abs(s1 / n) < 0.03);
  CHECK(std::sqrt(s2 / n) == Approx(1.0).margin(0.02));
}

TEST_CASE("synthetic: header, validity and byte-determinism", "[fit][synth]") {
  const SynthRecipe r;
  const std::string csv = synthesize_csv(r);
  CHECK(csv == synthesize_csv(r));
  CHECK(csv.rfind("# synthetic: true\n# recipe: docs/model.md section 4", 0) == 0);
  CHECK(csv.find("\n# seed: 20240501\n") != std::string::npos);
  CHECK(csv.find("-0.000") == std::string::npos);
  const Dataset d = parse_consolidation_csv(csv, "synth.csv");
  CHECK(d.synthetic);
  CHECK(d.specimen_diameter_m == 0.06);
  CHECK(d.specimen_height_m == 0.02);
  REQUIRE(d.loads.size() == 5);
  for (const Load& l : d.loads) CHECK(l.readings.size() == 19);
  SynthRecipe other = r;
  other.seed = 1;
  CHECK(synthesize_csv(other) != csv);
}

TEST_CASE("synthetic: samples/consolidation_synthetic.csv is what the default recipe makes",
          "[fit][synth]") {
  const std::filesystem::path p =
      std::filesystem::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv";
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string regenerated = synthesize_csv(SynthRecipe{});
  if (ss.str() != regenerated) {
    std::filesystem::create_directories(WASHBOARD_TEST_OUTPUT_DIR);
    std::ofstream(std::filesystem::path(WASHBOARD_TEST_OUTPUT_DIR) / "consolidation_synthetic.csv",
                  std::ios::binary)
        << regenerated;
  }
  CHECK(ss.str() == regenerated);
}
