// fit's internals include Ceres, and with it glog, whose CHECK aborts the process: included
// before Catch and undefined, so that every CHECK below is Catch's (reported, not fatal).
#include "fit/detail/fit_internal.h"
#undef CHECK

#include "catch.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "fit/consolidation_data.h"
#include "fit/detail/fit_internal.h"
#include "fit/fit.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

namespace {

// One fit of the shipped data with the default options (200 Monte Carlo realisations), shared
// by the tests below: it takes about a second.
const FitReport& shipped() {
  static const FitReport rep = [] {
    const Dataset d = read_consolidation_csv(
        (std::filesystem::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv")
            .string());
    const SynthRecipe recipe;
    return fit_consolidation(d, FitOptions{}, &recipe);
  }();
  return rep;
}

const Estimate& vehicle_param(const MethodResult& m, int i) {
  const Estimate* e[5] = {&m.vehicle.alpha, &m.vehicle.beta, &m.vehicle.gamma_a, &m.vehicle.gamma_b,
                          &m.vehicle.dHc_mm};
  return *e[i];
}

double truth_param(const washboard::law::SoftnessLaw& t, int i) {
  return i < 4 ? t.parameters()[i] : t.crossover_mm();
}

const char* kNames[5] = {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"};

}  // namespace

TEST_CASE("fit: paper method on the 6.4 kg load is close to its truth", "[fit]") {
  const MethodResult& m = shipped().method("paper");
  REQUIRE(m.status == "ok");
  const LoadResult& l = m.loads.back();
  REQUIRE(l.mass_kg == 6.4);
  CHECK(l.points.size() == 19);
  CHECK(l.dropped == 0);
  // The truth at 6.4 kg (the recipe's anchor, docs/model.md §4). Tolerances: a few stated sigmas
  // plus the bias of a straight line through points of a smooth curve: 4 % on alpha, 8 % on
  // beta, 0.1 mm on dHc.
  const washboard::law::SoftnessLaw t = truth_at(SynthRecipe{}, l.pressure_Pa);
  CHECK(l.alpha.value == Approx(t.alpha_per_mm).epsilon(0.04));
  CHECK(l.beta.value == Approx(t.beta_per_mm).epsilon(0.08));
  CHECK(l.dHc_mm.value == Approx(t.crossover_mm()).margin(0.1));
  REQUIRE(l.alpha.sigma);
  REQUIRE(l.beta.sigma);
  REQUIRE(l.dHc_mm.sigma);
  CHECK(std::abs(l.alpha.value - t.alpha_per_mm) < 4 * *l.alpha.sigma);
  CHECK(std::abs(l.beta.value - t.beta_per_mm) < 4 * *l.beta.sigma);
  // The paper's spans for 6.4 kg: right points -4.98..0 mm, left points -8.46..-8.14 mm.
  CHECK(l.right.dH_max_mm > -0.3);
  CHECK(l.right.dH_min_mm == Approx(-4.9).margin(0.4));
  CHECK(l.left.dH_min_mm == Approx(-8.46).margin(0.15));
  CHECK(l.left.dH_max_mm == Approx(-8.14).margin(0.15));
  CHECK(l.right.statistics.points == 10);
  CHECK(l.left.statistics.points == 6);
  CHECK(l.right.statistics.covariance_scaling == "scaled_by_residual_variance");
}

TEST_CASE("fit: every vehicle estimate lies within 3 sigma of the truth", "[fit]") {
  const FitReport& r = shipped();
  REQUIRE(r.truth);
  for (const char* name : {"paper", "global-ode"}) {
    const MethodResult& m = r.method(name);
    INFO(name);
    REQUIRE(m.status == "ok");
    for (int i = 0; i < 5; ++i) {
      const Estimate& e = vehicle_param(m, i);
      const double t = truth_param(r.truth->vehicle, i);
      INFO(kNames[i] << " = " << e.value << " +- " << e.sigma.value_or(-1) << ", truth " << t);
      REQUIRE(e.sigma);
      CHECK(std::isfinite(*e.sigma));
      CHECK(*e.sigma > 0);
      CHECK(std::abs(e.value - t) <= 3 * *e.sigma);
    }
  }
}

TEST_CASE("fit: global-ode is surer of beta and gamma_b than the paper recipe", "[fit]") {
  const FitReport& r = shipped();
  const MethodResult &p = r.method("paper"), &g = r.method("global-ode");
  CHECK(*g.vehicle.beta.sigma < *p.vehicle.beta.sigma);
  CHECK(*g.vehicle.gamma_b.sigma < *p.vehicle.gamma_b.sigma);
  CHECK(g.statistics.points == 76);
  CHECK(g.statistics.parameters == 12);
  // Unit weights: the reduced chi-square is the residual variance, which should be the noise
  // (0.002 mm) plus the dial-gauge rounding (0.001 mm / sqrt 12).
  CHECK(std::sqrt(g.statistics.reduced_chi2) == Approx(0.00202).margin(0.0004));
  CHECK(g.statistics.correlation.size() == 12);
}

TEST_CASE("fit: Monte Carlo spread is at most 1.2 times the delta-method sigma", "[fit]") {
  const FitReport& r = shipped();
  for (const char* name : {"paper", "global-ode"}) {
    const MethodResult& m = r.method(name);
    INFO(name);
    REQUIRE(m.monte_carlo);
    CHECK(m.monte_carlo->realisations == 200);
    CHECK(m.monte_carlo->failed == 0);
    for (int i = 0; i < 4; ++i) {  // the four values at P_v
      const double delta = *vehicle_param(m, i).sigma, mc = m.monte_carlo->sigma[i];
      INFO(kNames[i] << ": delta " << delta << ", Monte Carlo " << mc);
      CHECK(mc <= 1.2 * delta);
    }
  }
}

TEST_CASE("fit: per-load uncertainties and statistics are complete", "[fit]") {
  const MethodResult& m = shipped().method("paper");
  for (const LoadResult& l : m.loads) {
    for (const Estimate* e : {&l.alpha, &l.beta, &l.gamma_a, &l.gamma_b, &l.dHc_mm}) {
      REQUIRE(e->sigma);
      CHECK(*e->sigma > 0);
    }
    CHECK(l.right.statistics.status == "ok");
    CHECK(l.right.statistics.correlation.size() == 2);
    CHECK(std::isfinite(l.right.statistics.aic));
    CHECK(std::isfinite(l.left.statistics.bic));
  }
  CHECK(m.loads.front().excluded);
  REQUIRE(m.plaws.size() == 4);
  for (const PressureLaw& pl : m.plaws) {
    CHECK(pl.masses_kg.size() == 4);
    CHECK(pl.statistics.covariance_scaling == "stated_errors");
    CHECK(pl.statistics.points == 4);
    REQUIRE(pl.covariance_P);
    // Coefficients in P and in p = P/1e4 describe the same curve.
    const double P = washboard::law::paper_vehicle_pressure_Pa(), p = P / 1e4;
    const auto& a = pl.coefficients_P;
    const auto& b = pl.coefficients_p;
    CHECK(a[0] + a[1] * P + a[2] * P * P == Approx(b[0] + b[1] * p + b[2] * p * p));
  }
  REQUIRE(m.vehicle.covariance);
}

namespace {
struct SameX {
  double y;
  template <typename T>
  bool operator()(const T* ab, T* r) const {
    r[0] = T(y) - (ab[0] * 2.0 + ab[1]);  // every point at x = 2: slope and intercept trade off
    return true;
  }
};
}  // namespace

TEST_CASE("fit: a rank-deficient fit is reported, not given a sigma", "[fit]") {
  double ab[2] = {0, 0};
  ceres::Problem problem;
  for (double y : {1.0, 1.1, 0.9, 1.05})
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SameX, 1, 2>(new SameX{y}), nullptr,
                             ab);
  const auto s =
      washboard::fit::detail::solve_and_cover(problem, ab, 2, 4, false, {"a", "b"}, 100, nullptr);
  CHECK(s.statistics.status == "rank_deficient");
  CHECK_FALSE(s.covariance);
  CHECK(s.statistics.correlation.empty());
}

TEST_CASE("fit: fit.json has the contract's shape and feeds vehicle_law_from_json", "[fit]") {
  const nlohmann::json j = to_json(shipped());
  for (const char* name : {"paper", "global-ode"}) {
    const auto& m = j.at("methods").at(name);
    REQUIRE(m.at("loads").size() == 5);
    const auto& l = m.at("loads")[4];
    for (const char* k : {"mass_kg", "pressure_Pa", "points", "dropped"}) CHECK(l.contains(k));
    for (const char* k : {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"}) {
      CHECK(l.at(k).contains("value"));
      CHECK(l.at(k).contains("sigma"));
      CHECK(m.at("vehicle").at(k).at("sigma").is_number());
      CHECK(m.at("vehicle").at(k).at("sigma_mc").is_number());
    }
    for (const char* k : {"alpha", "beta", "gamma_a", "gamma_b"}) {
      CHECK(m.at("plaws").at(k).at("coefficients").size() == 3);
      CHECK(m.at("plaws").at(k).at("covariance").size() == 3);
    }
    for (const char* k : {"points", "parameters", "chi2", "reduced_chi2", "aic", "bic"})
      CHECK(m.at("statistics").contains(k));
    // The paper's vehicle, M g / S = 1000 kg x 9.80665 m/s2 / 0.16 m2 (law/softness_law.h).
    CHECK(m.at("vehicle").at("pressure_Pa") == 1000 * 9.80665 / 0.16);
    const washboard::law::SoftnessLaw law = vehicle_law_from_json(j, name);
    CHECK(law.beta_per_mm == m.at("vehicle").at("beta").at("value").get<double>());
  }
  CHECK(j.at("truth").at("vehicle").at("dHc_mm").get<double>() == Approx(-9.23).margin(1e-5));
  const auto& points = j.at("methods").at("paper").at("loads")[4].at("softness_points");
  CHECK(points.at("dH_mid_mm").size() == 19);
  CHECK(points.at("c_m_per_Pa_s").size() == 19);
  CHECK(points.at("right").size() == 10);
  CHECK(points.at("left").size() == 6);

  CHECK_THROWS_AS(vehicle_law_from_json(j, "nope"), InputError);
  CHECK_THROWS_AS(vehicle_law_from_json(nlohmann::json::object(), "paper"), InputError);
  nlohmann::json broken = j;
  broken["methods"]["paper"]["vehicle"]["beta"]["value"] = nullptr;
  CHECK_THROWS_AS(vehicle_law_from_json(broken, "paper"), InputError);
}

TEST_CASE("fit: a method's law of pressure, in memory and read back from fit.json", "[fit]") {
  namespace law = washboard::law;
  const nlohmann::json j = nlohmann::json::parse(to_json_text(shipped()));
  for (const char* name : {"paper", "global-ode"}) {
    INFO(name);
    const MethodResult& m = shipped().method(name);
    const law::PressureLaws laws = pressure_laws(m);
    // The fitted range: the loads the P-laws list (0.8 to 6.4 kg; 0.4 kg is excluded).
    REQUIRE(m.loads.size() == 5);
    CHECK(laws.fitted.min_Pa == m.loads[1].pressure_Pa);
    CHECK(laws.fitted.max_Pa == m.loads[4].pressure_Pa);
    CHECK(laws.fitted.outside_factor(m.loads[0].pressure_Pa) == Approx(2.0).epsilon(1e-12));
    CHECK(laws.fitted.outside_factor(m.vehicle.pressure_Pa) == Approx(2.7612).epsilon(1e-4));
    // At the vehicle pressure the method's own estimate; elsewhere the P-laws, as evaluate().
    CHECK(laws.anchor_pressure_Pa == law::paper_vehicle_pressure_Pa());
    CHECK(laws.at(m.vehicle.pressure_Pa) == m.vehicle.law());
    const double heavy = 2 * m.vehicle.pressure_Pa;
    const law::SoftnessLaw at = laws.at(heavy);
    for (int k = 0; k < 4; ++k) CHECK(at.parameters()[k] == evaluate(m.plaws[k], heavy).value);
    CHECK(at.beta_per_mm != m.vehicle.beta.value);
    // fit.json gives the same law, bit for bit.
    const law::PressureLaws read = pressure_laws_from_json(j, name);
    CHECK(read.coefficients_P == laws.coefficients_P);
    CHECK(read.fitted.min_Pa == laws.fitted.min_Pa);
    CHECK(read.fitted.max_Pa == laws.fitted.max_Pa);
    CHECK(read.anchor_pressure_Pa == laws.anchor_pressure_Pa);
    CHECK(read.anchor == laws.anchor);
    CHECK(read.at(heavy) == at);
  }
  // A load the P-laws do not list is outside the range, excluded or not.
  MethodResult m = shipped().method("paper");
  for (PressureLaw& pl : m.plaws) pl.masses_kg.pop_back();  // 6.4 kg
  CHECK(pressure_laws(m).fitted.max_Pa == m.loads[3].pressure_Pa);
  m.plaws.pop_back();
  CHECK_THROWS_AS(pressure_laws(m), std::invalid_argument);
  nlohmann::json no_loads = j;
  no_loads["methods"]["paper"]["loads"] = nlohmann::json::array();
  CHECK_THROWS_WITH(pressure_laws_from_json(no_loads, "paper"),
                    Catch::Contains("the loads the P-laws were fitted to are not listed"));
  nlohmann::json no_plaws = j;
  no_plaws["methods"]["paper"].erase("plaws");
  CHECK_THROWS_WITH(pressure_laws_from_json(no_plaws, "paper"),
                    Catch::Contains("plaws is missing"));
}

TEST_CASE("fit: dropped intervals are counted", "[fit]") {
  Load l;
  l.mass_kg = 1;
  l.pressure_Pa = 1000;
  l.readings = {{1, -0.1, 1}, {2, -0.1, 2}, {3, -0.05, 3}, {4, -0.2, 4}};
  int dropped = -1;
  const auto pts = softness_points(l, &dropped);
  CHECK(dropped == 2);
  REQUIRE(pts.size() == 2);
  CHECK(pts[0].dH_mid_mm == Approx(-0.05));
  CHECK(pts[0].c_m_per_Pa_s == Approx(0.1e-3 / 1000));
  CHECK(pts[1].interval == 3);
  CHECK(pts[1].c_m_per_Pa_s == Approx(0.15e-3 / 1000));
}

namespace {
struct Unevaluable {
  template <typename T>
  bool operator()(const T*, T*) const {
    return false;  // as the global fit's residual when its integration fails
  }
};
}  // namespace

TEST_CASE("fit: a failed solve has no statistics, and fit.json says null, not a number", "[fit]") {
  double ab[2] = {0, 0};
  ceres::Problem problem;
  for (int i = 0; i < 4; ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Unevaluable, 1, 2>(new Unevaluable),
                             nullptr, ab);
  const auto s =
      washboard::fit::detail::solve_and_cover(problem, ab, 2, 4, false, {"a", "b"}, 100, nullptr);
  CHECK(s.statistics.status == "not_converged");
  CHECK(s.statistics.iterations == 0);
  CHECK_FALSE(s.statistics.message.empty());
  CHECK(std::isnan(s.statistics.chi2));
  CHECK(std::isnan(s.statistics.reduced_chi2));
  CHECK(std::isnan(s.statistics.aic));
  CHECK(std::isnan(s.statistics.bic));

  FitReport rep = shipped();
  rep.methods.back().statistics = s.statistics;
  const nlohmann::json j = to_json(rep);
  const auto& st = j.at("methods").at(rep.methods.back().name).at("statistics");
  for (const char* k : {"chi2", "reduced_chi2", "aic", "bic"}) CHECK(st.at(k).is_null());
  CHECK(st.at("message") == s.statistics.message);
}

TEST_CASE("fit: a set stop flag interrupts the fit", "[fit]") {
  const Dataset d = read_consolidation_csv(
      (std::filesystem::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv")
          .string());
  std::atomic<bool> stop{true};
  FitOptions options;
  options.stop = &stop;
  CHECK_THROWS_AS(fit_consolidation(d, options, nullptr), washboard::core::Interrupted);
  // The solver itself stops through its iteration callback.
  double ab[2] = {0, 0};
  ceres::Problem problem;
  for (double y : {1.0, 1.1, 0.9, 1.05})
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SameX, 1, 2>(new SameX{y}), nullptr,
                             ab);
  CHECK_THROWS_AS(
      washboard::fit::detail::solve_and_cover(problem, ab, 2, 4, false, {"a", "b"}, 100, &stop),
      washboard::core::Interrupted);
  stop = false;
  options.monte_carlo_realisations = 0;
  CHECK_NOTHROW(fit_consolidation(d, options, nullptr));
}

TEST_CASE("fit: the global fit's start thins dense readings and leaves standard ones alone",
          "[fit]") {
  const Dataset d = read_consolidation_csv(
      (std::filesystem::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv")
          .string());
  const Dataset same = washboard::fit::detail::thinned_for_start(d);
  REQUIRE(same.loads.size() == d.loads.size());
  for (std::size_t i = 0; i < d.loads.size(); ++i)
    CHECK(same.loads[i].readings.size() == d.loads[i].readings.size());
  Dataset dense = d;
  for (Load& l : dense.loads) {
    l.readings.clear();
    for (int t = 1; t <= 21600; ++t) l.readings.push_back({double(t), -1e-3 * t, 0});
  }
  const Dataset thin = washboard::fit::detail::thinned_for_start(dense);
  for (const Load& l : thin.loads) {
    CHECK(l.readings.size() > 30);
    CHECK(l.readings.size() < 60);
    for (std::size_t i = 1; i < l.readings.size(); ++i)
      CHECK(l.readings[i].time_s >= 1.25 * l.readings[i - 1].time_s);
  }
}

TEST_CASE("fit: fit.json's text puts flat number arrays on one line and means the same", "[fit]") {
  const nlohmann::json j = {{"a", {1, 2.5, nullptr}},
                            {"m", {{1, 2}, {3, 4}}},
                            {"s", "[1,\n 2]"},
                            {"o", {{"x", {-1e-5}}}}};
  const std::string text = compact_number_arrays(j.dump(1));
  CHECK(nlohmann::json::parse(text) == j);
  CHECK(text.find("[1, 2.5, null]") != std::string::npos);
  CHECK(text.find("[1, 2]") != std::string::npos);
  CHECK(text.find("[-1e-05]") != std::string::npos);
  CHECK(text.find("\"[1,\\n 2]\"") != std::string::npos);  // strings are left alone
  const std::string shipped_text = to_json_text(shipped());
  CHECK(nlohmann::json::parse(shipped_text) == to_json(shipped()));
}

TEST_CASE("fit: a pressure law evaluated with its delta-method sigma", "[fit][plaw]") {
  washboard::fit::PressureLaw law;
  law.coefficients_P = {2.0, 1e-4, 1e-9};  // 2 + 1e-4 P + 1e-9 P^2
  const double P = 2e4;
  auto e = washboard::fit::evaluate(law, P);
  CHECK(e.value == Approx(2.0 + 2.0 + 0.4).epsilon(1e-14));
  CHECK_FALSE(e.sigma.has_value());  // no covariance: no sigma, not zero
  // var = g^T C g with g = (1, P, P^2) and a covariance with one correlation.
  law.covariance_P = washboard::fit::Matrix{{0.01, 1e-7, 0}, {1e-7, 1e-10, 0}, {0, 0, 1e-20}};
  e = washboard::fit::evaluate(law, P);
  const double var = 0.01 + 2 * 1e-7 * P + 1e-10 * P * P + 1e-20 * P * P * P * P;
  REQUIRE(e.sigma.has_value());
  CHECK(*e.sigma == Approx(std::sqrt(var)).epsilon(1e-12));
  // Both sides: the positive correlation adds to the uncorrelated sum (sqrt 0.0516 = 0.227).
  CHECK(*e.sigma > 0.227);
  CHECK(*e.sigma < 0.25);
}
