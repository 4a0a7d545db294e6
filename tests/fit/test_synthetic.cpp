#include "catch.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

TEST_CASE("synthetic: the quadratics pass through the docs/model.md anchors", "[fit][synth]") {
  const SynthRecipe r;
  struct Anchor {
    double P, alpha, gamma_a, beta, dHc;
  };
  const Anchor anchors[] = {
      {pressure_Pa(0.4, 0.06), 0.18, -8.2, 2.4, -4.5},
      {pressure_Pa(6.4, 0.06), 0.16, -8.75, 3.8, -7.8},
      {washboard::law::paper_vehicle_pressure_Pa(), 0.09, -8.64, 3.92, -9.23}};
  for (const Anchor& a : anchors) {
    const washboard::law::SoftnessLaw t = truth_at(r, a.P);
    // docs/model.md §4 and samples/synthetic.toml print the coefficients to 8 digits: the anchors
    // hold to about 1e-7.
    CHECK(t.alpha_per_mm == Approx(a.alpha).margin(1e-6));
    CHECK(t.gamma_a == Approx(a.gamma_a).margin(1e-6));
    CHECK(t.beta_per_mm == Approx(a.beta).margin(1e-6));
    CHECK(t.crossover_mm() == Approx(a.dHc).margin(1e-5));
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
  // Softness points in time order run from right (dH ~ 0) to left; the paper's spans: ten
  // rightmost -4.98 .. 0 mm, six leftmost -8.46 .. -8.14 mm.
  CHECK(pts[0].dH_mid_mm > -0.5);
  CHECK(pts[9].dH_mid_mm == Approx(-4.98).margin(0.2));
  CHECK(pts[13].dH_mid_mm == Approx(-8.14).margin(0.15));
  CHECK(pts[18].dH_mid_mm == Approx(-8.46).margin(0.15));
}

namespace {

// The reading window's times, 1 s to 6 h, 40 a decade.
std::vector<double> dense_times() {
  std::vector<double> t;
  for (int i = 0; i <= 172; ++i) t.push_back(std::pow(10.0, i / 40.0));
  return t;
}

// 1 + d gamma_a / d log10 P at pressure P: the early-time settlement K t, K = 1000 P 10^gamma_a,
// grows with P exactly where this is positive (docs/model.md §4).
double early_growth_with_log_P(const SynthRecipe& r, double P) {
  const double p = P / r.pressure_scale_Pa;
  return 1 + std::log(10.0) * p * (2 * r.gamma_a[0] * p + r.gamma_a[1]);
}

SynthRecipe old_recipe() {  // the recipe before issue 33: gamma_a fell faster than log P rose
  SynthRecipe r;
  r.alpha_per_mm = {0.00192764, -0.02376754, 0.1632603};
  r.beta_per_mm = {-0.10717888, 0.92552408, 2.27365969};
  r.gamma_a = {0.07527528, -0.56196125, -8.02348477};
  r.gamma_b = {-1.13484806, 11.24151306, 0.44224372};
  return r;
}

}  // namespace

TEST_CASE("synthetic: a heavier load settles more at every reading time", "[fit][synth]") {
  const SynthRecipe r;
  // The shipped readings, noise and all (Fig. 3), load after load.
  const Dataset d = parse_consolidation_csv(synthesize_csv(r), "synth.csv");
  REQUIRE(d.loads.size() == 5);
  for (std::size_t k = 1; k < d.loads.size(); ++k) {
    REQUIRE(d.loads[k].readings.size() == d.loads[k - 1].readings.size());
    for (std::size_t i = 0; i < d.loads[k].readings.size(); ++i) {
      INFO(d.loads[k].mass_kg << " kg against " << d.loads[k - 1].mass_kg << " kg at "
                              << d.loads[k].readings[i].time_s << " s");
      CHECK(d.loads[k].readings[i].settlement_mm < d.loads[k - 1].readings[i].settlement_mm);
    }
  }
  // The truth over the whole window, from the lightest load to the vehicle pressure, 1 s to 6 h.
  SynthRecipe dense = r;
  dense.times_s = dense_times();
  const double m_vehicle =
      washboard::law::paper_vehicle_pressure_Pa() / pressure_Pa(1.0, r.specimen_diameter_m);
  std::vector<double> lighter;
  for (int j = 0; j <= 48; ++j) {
    const double m = 0.4 * std::pow(m_vehicle / 0.4, j / 48.0);
    const std::vector<double> y = truth_settlement_mm(dense, m);
    for (std::size_t i = 0; i < lighter.size(); ++i) {
      INFO(m << " kg at " << dense.times_s[i] << " s");
      CHECK(y[i] < lighter[i]);
    }
    lighter = y;
  }
}

TEST_CASE("synthetic: every law is monotone in P over the loads, as the paper states",
          "[fit][synth]") {
  const SynthRecipe r;
  const double p0 = pressure_Pa(0.4, r.specimen_diameter_m) / r.pressure_scale_Pa;
  const double p6 = pressure_Pa(6.4, r.specimen_diameter_m) / r.pressure_scale_Pa;
  const double pv = washboard::law::paper_vehicle_pressure_Pa() / r.pressure_scale_Pa;
  // A quadratic's derivative is linear: its sign at both ends is its sign throughout.
  auto slope = [](const QuadraticHighFirst& q, double p) { return 2 * q[0] * p + q[1]; };
  for (double p : {p0, p6}) {
    CHECK(slope(r.alpha_per_mm, p) < 0);
    CHECK(slope(r.gamma_a, p) < 0);
    CHECK(slope(r.beta_per_mm, p) > 0);
    CHECK(slope(r.gamma_b, p) > 0);
  }
  // alpha keeps falling up to the vehicle pressure; gamma_a, beta and gamma_b turn between the
  // largest load and P_v (docs/model.md §4): Table 1's values lie past their extremes.
  CHECK(slope(r.alpha_per_mm, pv) < 0);
  CHECK(slope(r.gamma_a, pv) > 0);
  CHECK(slope(r.beta_per_mm, pv) < 0);
  CHECK(slope(r.gamma_b, pv) < 0);
  // dHc, a ratio of quadratics, moves left with load (the paper's statement), up to P_v, sampled.
  double previous = 0;
  for (int i = 0; i <= 400; ++i) {
    const double dHc = truth_at(r, (p0 + (pv - p0) * i / 400) * r.pressure_scale_Pa).crossover_mm();
    CHECK(dHc < previous);
    previous = dHc;
  }
}

TEST_CASE("synthetic: the first reading grows with load where log10 P + gamma_a does",
          "[fit][synth]") {
  // The constraint of docs/model.md §4, d gamma_a / d log10 P > -1, holds for the built-in recipe
  // over the loads; the recipe before issue 33 broke it between 3.2 and 6.4 kg, and there its
  // heavier load settled less at the first reading.
  for (const bool built_in : {true, false}) {
    const SynthRecipe r = built_in ? SynthRecipe{} : old_recipe();
    double worst = INFINITY;
    for (int i = 0; i <= 100; ++i) {
      const double m = 0.4 * std::pow(16.0, i / 100.0);
      worst = std::min(worst, early_growth_with_log_P(r, pressure_Pa(m, r.specimen_diameter_m)));
    }
    const double y32 = truth_settlement_mm(r, 3.2).front(),
                 y64 = truth_settlement_mm(r, 6.4).front();
    INFO((built_in ? "built-in" : "old") << " recipe: min 1 + dgamma_a/dlog10P = " << worst);
    if (built_in) {
      CHECK(worst > 0);
      CHECK(y64 < y32);
    } else {
      CHECK(worst < 0);
      CHECK(y64 > y32);
    }
  }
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
