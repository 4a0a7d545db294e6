// law/softness_law.h: the law at one pressure (δH_c, which line holds, log10 c), the law at
// pressure P from P-laws and its anchor, the fitted range and how far a pressure lies outside.
#include "catch.h"

#include <cmath>
#include <limits>

#include "law/softness_law.h"

using namespace washboard::law;

TEST_CASE("softness_law: Table 1 by default, its lines crossing at -9.227 mm", "[law]") {
  const SoftnessLaw t;
  CHECK(t.alpha_per_mm == 0.0900);
  CHECK(t.beta_per_mm == 3.92);
  CHECK(t.gamma_a == -8.64);
  CHECK(t.gamma_b == 26.7);
  // (26.7 + 8.64) / (0.09 - 3.92) = -9.22715...; the paper prints -9.23.
  CHECK(t.crossover_mm() == Approx(-9.227154).margin(1e-6));
  CHECK(t.primary_above_mm() == t.crossover_mm());
  // The two lines meet there: one log10 c from either.
  const double x = t.crossover_mm();
  CHECK(t.alpha_per_mm * x + t.gamma_a == Approx(t.beta_per_mm * x + t.gamma_b).margin(1e-12));
}

TEST_CASE("softness_law: log10 c on the primary line above δH_c, the secondary below", "[law]") {
  const SoftnessLaw t;
  CHECK(t.log10_c(0) == -8.64);  // virgin soil: gamma_a
  CHECK(t.log10_c(-5) == Approx(-8.64 - 0.45).margin(1e-12));
  CHECK(t.log10_c(-20) == Approx(26.7 - 78.4).margin(1e-12));  // beta dH + gamma_b
  // The secondary line is steeper: below δH_c c falls faster than the primary line says.
  CHECK(t.log10_c(-20) < t.alpha_per_mm * -20 + t.gamma_a);
  // At δH_c itself the secondary line holds (the road model's a > a_cross).
  const double x = t.crossover_mm();
  CHECK(t.log10_c(x) == t.beta_per_mm * x + t.gamma_b);
}

TEST_CASE("softness_law: parallel lines have no crossover and the primary line everywhere",
          "[law]") {
  const SoftnessLaw flat{0, 0, -8, -6};
  CHECK(std::isinf(flat.crossover_mm()));
  CHECK(flat.primary_above_mm() == -std::numeric_limits<double>::infinity());
  CHECK(flat.log10_c(-1e6) == -8);
  CHECK(flat.log10_c(3) == -8);
  const SoftnessLaw same{1, 1, -8, -8};
  CHECK(std::isnan(same.crossover_mm()));
  CHECK(same.log10_c(-2) == -10);
}

TEST_CASE("softness_law: δH_c's gradient matches finite differences", "[law]") {
  const SoftnessLaw t{0.16, 3.8, -8.75, 21.0};
  const CrossoverGradient g = crossover_gradient(t);
  const double h = 1e-7;
  auto d = [&](int k) {
    std::array<double, 4> up = t.parameters(), down = t.parameters();
    up[k] += h;
    down[k] -= h;
    return (SoftnessLaw::from_parameters(up).crossover_mm() -
            SoftnessLaw::from_parameters(down).crossover_mm()) /
           (2 * h);
  };
  CHECK(g.alpha == Approx(d(0)).epsilon(1e-6));
  CHECK(g.beta == Approx(d(1)).epsilon(1e-6));
  CHECK(g.gamma_a == Approx(d(2)).epsilon(1e-6));
  CHECK(g.gamma_b == Approx(d(3)).epsilon(1e-6));
  CHECK(g.gamma_a == -g.gamma_b);
}

TEST_CASE("softness_law: parameters in fit's order, and back", "[law]") {
  const SoftnessLaw l{1, 2, 3, 4};
  CHECK(l.parameters() == std::array<double, 4>{1, 2, 3, 4});
  CHECK(SoftnessLaw::from_parameters({1, 2, 3, 4}) == l);
  CHECK_FALSE(SoftnessLaw::from_parameters({1, 2, 4, 3}) == l);
}

TEST_CASE("softness_law: the vehicle pressure is M g / S, the paper's 61291.5625 Pa", "[law]") {
  CHECK(paper_vehicle_pressure_Pa() == 61291.5625);
  CHECK(contact_pressure_Pa(kPaperVehicleMass_kg, kPaperContactArea_m2) ==
        paper_vehicle_pressure_Pa());
  CHECK(contact_pressure_Pa(2000, 0.16) == 2 * paper_vehicle_pressure_Pa());
  CHECK(contact_pressure_Pa(1000, 0.32) == Approx(paper_vehicle_pressure_Pa() / 2));
}

TEST_CASE("softness_law: a quadratic P-law, lowest power first", "[law]") {
  CHECK(quadratic_at({1, 2, 3}, 0) == 1);
  CHECK(quadratic_at({1, 2, 3}, 2) == 1 + 4 + 12);
  CHECK(quadratic_at({0.5, -1e-5, 2e-10}, 1e4) == Approx(0.5 - 0.1 + 0.02).margin(1e-15));
}

TEST_CASE("softness_law: the fitted range and how far a pressure lies outside it", "[law]") {
  const PressureRange r = PressureRange::of({5000, 2000, 22000, 11000});
  CHECK(r.min_Pa == 2000);
  CHECK(r.max_Pa == 22000);
  CHECK_FALSE(r.empty());
  CHECK(r.outside_factor(10000) == 1);
  CHECK(r.outside_factor(2000) == 1);  // the ends are inside
  CHECK(r.outside_factor(22000) == 1);
  CHECK(r.outside_factor(44000) == 2);  // above: P / max
  CHECK(r.outside_factor(500) == 4);    // below: min / P
  CHECK(PressureRange::of({}).empty());
  CHECK(PressureRange{}.empty());
  CHECK(PressureRange::of({3000}).outside_factor(3000) == 1);
}

TEST_CASE("softness_law: the law at P is the anchor at its pressure, else the P-laws", "[law]") {
  PressureLaws laws;
  // alpha = 0.2 - 1e-6 P, beta = 2 + 3e-5 P, gamma_a = -8 + 1e-10 P^2, gamma_b = 20 - 1e-4 P.
  laws.coefficients_P = {Quadratic{0.2, -1e-6, 0}, Quadratic{2, 3e-5, 0}, Quadratic{-8, 0, 1e-10},
                         Quadratic{20, -1e-4, 0}};
  laws.fitted = {2000, 22000};
  laws.anchor_pressure_Pa = 61291.5625;
  laws.anchor = SoftnessLaw{0.09, 3.92, -8.64, 26.7};  // not the P-laws' value there, on purpose
  const SoftnessLaw at10k = laws.at(1e4);
  CHECK(at10k.alpha_per_mm == Approx(0.19).margin(1e-15));
  CHECK(at10k.beta_per_mm == Approx(2.3).margin(1e-15));
  CHECK(at10k.gamma_a == Approx(-7.99).margin(1e-15));
  CHECK(at10k.gamma_b == Approx(19).margin(1e-15));
  CHECK(laws.at(61291.5625) == laws.anchor);
  const SoftnessLaw near = laws.at(std::nextafter(61291.5625, 0.0));
  CHECK_FALSE(near == laws.anchor);
  CHECK(near.alpha_per_mm == Approx(0.2 - 0.0612915625).margin(1e-12));
  CHECK(laws.fitted.outside_factor(61291.5625) == Approx(2.786).margin(1e-3));
}
