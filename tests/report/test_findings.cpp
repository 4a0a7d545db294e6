// Every sentence of the report's findings is computed from what the run did: each test
// builds facts (report/facts.h), changes one of them, and checks that the sentence changes
// with it. The findings and figure captions are pure functions of the facts, so no run is
// needed.
#include "catch.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "first_sentence.h"
#include "reduced_report.h"
#include "run_washboard.h"

#include "report/facts.h"
#include "report/figure_data.h"
#include "report/findings.h"
#include "report/page.h"
#include "report/summary_json.h"

namespace fs = std::filesystem;
namespace wr = washboard::report;
namespace sim = washboard::sim;
namespace fit = washboard::fit;

namespace {

fit::Estimate estimate(double value, double sigma) {
  return {value, sigma};
}

sim::CaseResult result(sim::Phase phase, double ratio, double wall_s, double scale = 1.0) {
  sim::CaseResult r;
  r.phase = phase;
  r.growth_ratio = ratio;
  r.t_s = {0, 1800, 3600};
  r.amplitude_m = {1e-3 * scale, 1.5e-3 * scale, 2e-3 * scale};
  r.stats.wall_s = wall_s;
  return r;
}

wr::CaseRun run(const std::string& name, sim::Method method, double damping_kg_s,
                sim::CaseResult r) {
  wr::CaseRun out;
  out.name = name;
  out.law = "Table 1";
  out.solver.method = method;
  out.solver.duration_s = 3600;
  out.solver.cells = 128;
  out.c = {name, 1.0, damping_kg_s, {}};
  out.result = std::move(r);
  return out;
}

wr::ReadingRun reading(sim::SoftnessArgument a, const std::string& name, double damping_kg_s,
                       sim::Phase stated, sim::Phase phase) {
  return {a, stated, run(name, sim::Method::kQuasiStatic, damping_kg_s, result(phase, 1, 0.01))};
}

wr::PhaseMap phase_map(std::vector<double> wavelengths_m, std::vector<std::string> spacing,
                       sim::Phase phase) {
  wr::PhaseMap map;
  map.parameters = {"wavelength_m", "damping_kg_s"};
  map.axis_values = {std::move(wavelengths_m), {1e4, 1e5}};
  map.spacing = std::move(spacing);
  for (std::size_t i = 0; i < map.axis_values[0].size() * 2; ++i) {
    sim::SweepCell cell;
    cell.phase = phase;
    map.result.cells.push_back(cell);
  }
  return map;
}

// A run like the default report's, in numbers small enough to follow.
wr::Facts facts() {
  using sim::Phase;
  using sim::SoftnessArgument;
  wr::Facts d;
  d.settings.solver.method = sim::Method::kMacCormack;
  d.settings.solver.duration_s = 3600;
  d.settings.vehicle = {};
  d.data_name = "built-in synthetic data";
  d.fit.specimen_diameter_m = 0.06;
  d.fit.specimen_height_m = 0.02;

  fit::MethodResult paper;
  paper.name = fit::kMethodPaper;
  fit::LoadResult light, heavy;
  light.mass_kg = 0.4;
  light.pressure_Pa = 1.4e3;
  light.excluded = true;
  heavy.mass_kg = 6.4;
  heavy.pressure_Pa = 22.2e3;
  paper.loads = {light, heavy};
  paper.vehicle.pressure_Pa = 61.3e3;
  paper.vehicle.alpha = estimate(0.104, 0.035);
  paper.vehicle.beta = estimate(5.8, 2.6);
  paper.vehicle.gamma_a = estimate(-8.62, 0.077);
  paper.vehicle.gamma_b = estimate(41, 19);
  paper.vehicle.dHc_mm = estimate(-8.74, 0.72);
  fit::MonteCarloSummary mc;
  mc.realisations = 200;
  mc.sigma = {0.021, 1.57, 0.0587, 11.4, 21.2};
  mc.sigma_robust = {0.02, 1.5, 0.058, 11, 1.2};
  paper.monte_carlo = mc;
  d.fit.methods = {paper};
  d.fit.truth = fit::TruthSummary{};

  d.cases = {run("fig9", sim::Method::kMacCormack, 2e4, result(Phase::kCorrugated, 1.009, 3.0)),
             run("fig10", sim::Method::kMacCormack, 1e5, result(Phase::kFlattened, 0.0055, 3.0))};
  d.cases_quasi = {
      run("fig9", sim::Method::kQuasiStatic, 2e4, result(Phase::kCorrugated, 1.012, 0.01, 1.002)),
      run("fig10", sim::Method::kQuasiStatic, 1e5, result(Phase::kFlattened, 0.0055, 0.01))};
  d.readings = {
      reading(SoftnessArgument::kHeight, "fig9", 2e4, Phase::kCorrugated, Phase::kCorrugated),
      reading(SoftnessArgument::kHeight, "fig10", 1e5, Phase::kFlattened, Phase::kFlattened),
      reading(SoftnessArgument::kSettlement, "fig9", 2e4, Phase::kCorrugated, Phase::kCorrugated),
      reading(SoftnessArgument::kSettlement, "fig10", 1e5, Phase::kFlattened, Phase::kMarginal)};
  d.sweep_height = phase_map({0.5, 1.0, 1.5}, {"linear", "log"}, Phase::kFlattened);
  d.sweep_settlement = phase_map({0.5, 1.0, 1.5}, {"linear", "log"}, Phase::kMarginal);

  d.linear_design = {2e-3, 1e-9, 1e-5, 2e4, 64};
  // k, analytic, MacCormack: 5 % off next to k = 1, 1 % at k = 0.5 and 1.6.
  const double rows[4][3] = {
      {0.5, 0.1, 0.101}, {0.9, 0.4, 0.42}, {1.1, -0.5, -0.52}, {1.6, -0.3, -0.303}};
  for (const auto& r : rows) {
    wr::LinearCheck check;
    check.wavenumber = r[0];
    check.analytic_per_s = r[1];
    check.maccormack_per_s = r[2];
    check.quasi_static_per_s = r[1];
    d.linear.push_back(check);
  }
  d.heun = {true, "heun-central blew up at t = 4.5 s (step 900)", 60, {}};
  return d;
}

std::string finding(const wr::Facts& d, const std::string& heading) {
  for (const wr::Finding& f : wr::report_findings(d)) {
    if (f.heading != heading) continue;
    std::string text = f.text + f.measured;
    for (const std::string& line : f.details) text += " " + line;
    return text;
  }
  FAIL("no finding \"" << heading << "\"");
  return "";
}

std::string caption(const wr::Facts& d, const std::string& number) {
  for (const wr::FigureSpec& f : wr::report_figures(d)) {
    if (f.number == number) return f.caption;
  }
  FAIL("no figure " << number);
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool leads_with(const std::string& text, const std::string& lead) {
  return text.rfind(lead, 0) == 0;
}

}  // namespace

TEST_CASE("findings: which reading reproduces the paper is chosen from the runs", "[report]") {
  wr::Facts d = facts();
  const std::string heading = "Two readings of c's argument";
  CHECK(has(finding(d, heading), "Only the height reading reproduces the paper's stated outcome"));
  CHECK(has(finding(d, heading), "with the settlement reading b = 2·10⁴ kg/s corrugated"));

  d.readings[3].run.result.phase = sim::Phase::kFlattened;  // settlement now agrees too
  CHECK(has(finding(d, heading), "Both readings reproduce"));

  d.readings[1].run.result.phase = sim::Phase::kMarginal;  // height no longer does
  CHECK(has(finding(d, heading), "Only the settlement reading reproduces"));
  CHECK_FALSE(has(finding(d, heading), "Only the height reading"));

  d.readings[3].run.outcome = {true, "blew up"};
  CHECK(has(finding(d, heading), "Neither reading reproduces"));
  CHECK(has(finding(d, heading), "b = 1·10⁵ kg/s failed"));
}

TEST_CASE("findings: the reading that reproduces the paper says how its start contradicts it",
          "[report]") {
  wr::Facts d = facts();
  const std::string heading = "Two readings of c's argument";
  // Table 1 and h0 = 10 mm: the crest's c is 10^(0.09 * 10) = 7.9 times virgin soil's; the
  // trough (-10 mm, past dHc = -9.227 mm) is on the secondary line, 10^(3.92 * -10 + 26.7 + 8.64).
  std::string text = finding(d, heading);
  CHECK(leads_with(text,
                   "Only the height reading reproduces the paper's stated outcome, and it "
                   "contradicts the paper's uniformly non-consolidated start: at t = 0 it has c "
                   "7.9 times virgin soil's at the crests and 1.4·10⁻⁴ times at the troughs."));
  CHECK(has(text, "the troughs at a = −10 mm, past δH_c"));
  CHECK(has(text, "(δH_c = -9.227 mm)"));
  CHECK(has(text, "the settlement reading starts every cell at a = 0, as the paper assumes"));
  CHECK(has(text,
            "with the settlement reading b = 2·10⁴ kg/s corrugated (G(T)/G(0) = 1), "
            "b = 1·10⁵ kg/s marginal"));

  // h0 = 5 mm: both ends on the primary line, 10^(+-0.45).
  d.settings.road.initial_amplitude_m = 0.005;
  text = finding(d, heading);
  CHECK(has(text,
            "at t = 0 it has c 2.8 times virgin soil's at the crests and 0.35 times at the "
            "troughs."));
  CHECK(has(text, "the troughs at a = −5 mm, short of δH_c"));

  // When the settlement reading reproduces the paper as well, there is no contradiction to say.
  d.readings[3].run.result.phase = sim::Phase::kFlattened;
  text = finding(d, heading);
  CHECK(leads_with(text,
                   "Both readings reproduce the paper's stated outcome; at t = 0 the height "
                   "reading has c 2.8 times"));
  CHECK_FALSE(has(text, "contradicts"));
}

TEST_CASE("findings: which fitted vehicle law keeps the paper's phases is said first", "[report]") {
  using sim::Phase;
  wr::Facts d = facts();
  auto fitted = [](const std::string& law, const std::string& name, double damping_kg_s,
                   Phase phase, double ratio) {
    wr::CaseRun r = run(name, sim::Method::kQuasiStatic, damping_kg_s, result(phase, ratio, 0.01));
    r.law = law;
    return r;
  };
  d.cases_fitted = {fitted("fit: paper", "fig9", 2e4, Phase::kMarginal, 1.0000017),
                    fitted("fit: paper", "fig10", 1e5, Phase::kFlattened, 0.004),
                    fitted("fit: global-ode", "fig9", 2e4, Phase::kCorrugated, 1.02),
                    fitted("fit: global-ode", "fig10", 1e5, Phase::kFlattened, 0.005)};
  const std::string heading = "The fitted vehicle laws in the road model";
  std::string text = finding(d, heading);
  CHECK(leads_with(text,
                   "The paper's stated outcome (b = 2.0·10⁴ kg/s corrugated and b = 1.0·10⁵ kg/s "
                   "flattened at λ = 1.0 m) holds with fit: global-ode but not with fit: paper "
                   "(\"fig9\" marginal, G(T)/G(0) = 1.0000017)."));
  CHECK(has(text, "\"fig9\" with fit: paper: marginal (1.0000017)"));

  d.cases_fitted[3].result.phase = Phase::kMarginal;
  text = finding(d, heading);
  CHECK(leads_with(text,
                   "The paper's stated outcome (b = 2.0·10⁴ kg/s corrugated and b = 1.0·10⁵ kg/s "
                   "flattened at λ = 1.0 m) holds with no fitted vehicle law: fit: paper"));
  CHECK(has(text, "fit: global-ode (\"fig10\" marginal, G(T)/G(0) = 0.005)"));

  d.cases_fitted[3].result.phase = Phase::kFlattened;
  d.cases_fitted[0].result = result(Phase::kCorrugated, 1.03, 0.01);
  CHECK(has(finding(d, heading),
            "holds with every fitted vehicle law: fit: paper, fit: global-ode."));
}

TEST_CASE("findings: the readings verdict does not depend on the phase diagram's grid",
          "[report]") {
  wr::Facts d = facts();
  // A grid without lambda = 1 m: the verdict comes from the runs of the paper's cases.
  d.sweep_height = phase_map({0.4, 0.6}, {"linear", "log"}, sim::Phase::kCorrugated);
  const std::string text = finding(d, "Two readings of c's argument");
  CHECK(has(text, "Only the height reading reproduces"));
  CHECK(has(text, "the phase diagram (Fig. 8a) has 4 corrugated, 0 flattened, 0 marginal"));
  CHECK(has(text, "The paper's cases at λ = 1 m, run with quasi-static for 3600 s"));
}

TEST_CASE("findings: the configured solver is named, never assumed", "[report]") {
  wr::Facts d = facts();
  CHECK(has(finding(d, "The appendix's scheme"),
            "The report's runs use MacCormack, as the paper's text says."));
  CHECK(has(finding(d, "The fast solver"), "against maccormack over the whole run"));

  d.settings.solver.method = sim::Method::kQuasiStatic;
  const std::string heun = finding(d, "The appendix's scheme");
  CHECK_FALSE(has(heun, "use MacCormack"));
  CHECK(has(heun, "The report's runs use quasi-static (the paper's text uses MacCormack)."));
  const std::string fast = finding(d, "The fast solver");
  CHECK(has(fast, "no second solver"));
  CHECK_FALSE(has(fast, "speed-up"));
}

TEST_CASE("findings: the linear check's design is read from the facts", "[report]") {
  wr::Facts d = facts();
  std::string text = finding(d, "Linear theory");
  CHECK(has(text, "μ = 2·10⁻³"));
  CHECK(has(text, "a 10 μm amplitude"));
  CHECK(has(text, "(MacCormack, 64 cells)"));
  CHECK(has(caption(d, "13"), "μ = 2·10⁻³) and h0 = 10 μm"));

  d.linear_design = {5e-3, 1e-9, 2e-5, 2e4, 128};
  text = finding(d, "Linear theory");
  CHECK(has(text, "μ = 5·10⁻³"));
  CHECK(has(text, "a 20 μm amplitude"));
  CHECK(has(text, "(MacCormack, 128 cells)"));
  CHECK(has(text, "dispersion at 128 cells"));
  CHECK(has(caption(d, "13"), "μ = 5·10⁻³) and h0 = 20 μm"));
}

TEST_CASE("findings: MacCormack's error away from the resonance is measured", "[report]") {
  wr::Facts d = facts();
  std::string text = finding(d, "Linear theory");
  CHECK(has(text, "to within 5 % (MacCormack"));
  CHECK(has(text, "largest error (at k = 0.9) lies next to the resonance"));
  CHECK(has(text, "away from it the errors are at most 1 %"));
  CHECK_FALSE(has(text, "about 1 %"));

  d.linear[3].maccormack_per_s = -0.33;  // 10 % off at k = 1.6
  text = finding(d, "Linear theory");
  CHECK(has(text, "largest error is at k = 1.6, away from the resonance"));

  d.linear[3].maccormack_per_s = -0.309;  // 3 % off: the largest is next to k = 1 again
  CHECK(has(finding(d, "Linear theory"), "away from it the errors are at most 3 %"));

  for (wr::LinearCheck& r : d.linear) r.analytic_per_s = std::fabs(r.analytic_per_s);
  CHECK(has(finding(d, "Linear theory"), "all growing"));
}

TEST_CASE("findings: the extrapolation's reach is the ratio of pressures", "[report]") {
  wr::Facts d = facts();
  std::string text = finding(d, "How sure the vehicle law is");
  CHECK(has(text, "to P_v = 61.3 kPa, 2.8 times the largest load's 22.2 kPa"));
  CHECK_FALSE(has(text, "about three times"));

  d.fit.methods[0].loads[1].pressure_Pa = 12.0e3;
  CHECK(has(finding(d, "How sure the vehicle law is"), "5.1 times the largest load's 12.0 kPa"));
  // The excluded load does not count as fitted.
  d.fit.methods[0].loads[0].pressure_Pa = 30e3;
  CHECK(has(finding(d, "How sure the vehicle law is"), "5.1 times the largest load's 12.0 kPa"));
}

TEST_CASE("findings: the delta method is overconfident only beyond the stated factor", "[report]") {
  wr::Facts d = facts();
  std::string text = finding(d, "How sure the vehicle law is");
  CHECK(has(text, "29 times as much"));
  CHECK(has(text, "overconfident"));
  CHECK(has(text, "For α, β, γ_a, γ_b the delta-method σ is 1.3–1.7 times the Monte-Carlo spread"));

  // A Monte-Carlo spread 1.5 times the delta sigma: within the factor, not overconfident.
  d.fit.methods[0].monte_carlo->sigma[4] = 1.5 * 0.72;
  text = finding(d, "How sure the vehicle law is");
  CHECK_FALSE(has(text, "overconfident"));
  CHECK(has(text, "within a factor 2 of each other"));

  // Spreads equal to the delta sigmas: no reason to give for a difference there is not.
  for (int k = 0; k < 4; ++k) {
    d.fit.methods[0].monte_carlo->sigma[k] = *wr::param_of(d.fit.methods[0].vehicle, k).sigma;
  }
  CHECK_FALSE(has(finding(d, "How sure the vehicle law is"), "for a reason"));

  // No Monte Carlo (real data): neither is mentioned.
  d.fit.methods[0].monte_carlo.reset();
  text = finding(d, "How sure the vehicle law is");
  CHECK_FALSE(has(text, "Monte-Carlo"));
  CHECK_FALSE(has(text, "overconfident"));
}

TEST_CASE("findings: real data have no synthetic truth or Monte Carlo in the vehicle note",
          "[report]") {
  wr::Facts d = facts();
  std::string note = wr::vehicle_table_note(d);
  CHECK(has(note, "the synthetic truth is the law"));
  CHECK(has(note, "σ (Monte Carlo) is the spread over re-fits of 200 noise realisations"));
  // Table 1's unstated choices, with the rates that make them the plausible reading: 10^-8.64 m/(Pa
  // s) times 61.3 kPa; in mm/(Pa s) a thousand times less; with ln, e^-8.64 times 61.3 kPa.
  CHECK(has(note,
            "Table 1's log is read as base 10 and c in m/(Pa s), which the paper does not "
            "state: then virgin soil under P_v settles at 10^γ_a P_v = 0.14 mm/s"));
  CHECK(has(note, "(c in mm/(Pa s) would give 1.4·10⁻⁴ mm/s, a natural log 11 m/s)"));
  CHECK(has(note, "where its two lines cross, -9.227 mm"));
  d.fit.methods[0].vehicle.pressure_Pa = 122.6e3;
  CHECK(has(wr::vehicle_table_note(d), "10^γ_a P_v = 0.28 mm/s"));

  d.fit.truth.reset();
  d.fit.methods[0].monte_carlo.reset();
  d.data_name = "site7.csv";
  note = wr::vehicle_table_note(d);
  CHECK_FALSE(has(note, "truth"));
  CHECK_FALSE(has(note, "Monte Carlo"));
  CHECK(has(note, "each method's estimate comes from site7.csv"));
}

TEST_CASE("figures: captions take the sweep's spacing and the specimen from the facts",
          "[report]") {
  wr::Facts d = facts();
  CHECK(has(caption(d, "8a"), "λ = 0.5–1.5 m, b = 10000–100000 kg/s (log)."));
  CHECK(has(caption(d, "3"), "of the 20 mm specimen"));
  CHECK(has(caption(d, "3"), "on the 60 mm specimen"));

  d.sweep_height.spacing = {"log", "linear"};
  CHECK(has(caption(d, "8a"), "λ = 0.5–1.5 m (log), b = 10000–100000 kg/s."));
  d.fit.specimen_height_m = 0.03;
  d.fit.specimen_diameter_m = 0.05;
  CHECK(has(caption(d, "3"), "of the 30 mm specimen"));
  CHECK(has(caption(d, "3"), "on the 50 mm specimen"));
}

// Through the binary, as a user meets it: the reduced report (tests/reduced_report.h).
namespace {

std::string reduced_report(const fs::path& root, const std::string& extra) {
  const auto r = washboard::testing::run_washboard(
      "report --out " + (root / "report").string() +
      washboard::testing::reduced_report_args(root / "cache") + extra);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return washboard::testing::slurp(root / "report" / "index.html");
}

}  // namespace

TEST_CASE("findings: a quasi-static report says it ran quasi-static", "[report]") {
  const fs::path root = washboard::testing::fresh_dir("findings-quasi-static");
  const std::string html = reduced_report(root, " --set solver.method=quasi-static");
  CHECK(has(html,
            "The report&apos;s runs use quasi-static (the paper&apos;s text uses "
            "MacCormack)."));
  CHECK_FALSE(has(html, "The report&apos;s runs use MacCormack"));
  CHECK(has(html, "no second solver to hold it against"));
  // The paper's cases ran in both readings, and summary.json lists them.
  const auto summary =
      nlohmann::json::parse(washboard::testing::slurp(root / "report" / "summary.json"));
  REQUIRE(summary["softness_readings"].size() == 4);
  for (const auto& r : summary["softness_readings"]) {
    CHECK(r["solver"] == "quasi-static");
    CHECK(r["status"] == "ok");
  }
}

TEST_CASE("findings: data without a known truth name no truth and no Monte Carlo", "[report]") {
  const fs::path root = washboard::testing::fresh_dir("findings-real-data");
  // The shipped data set without the lines that say it is synthetic: measurements, as far
  // as the program can tell.
  std::ifstream in(fs::path(WASHBOARD_SOURCE_DIR) / "samples/consolidation_synthetic.csv");
  std::ofstream out(root / "site.csv");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# synthetic:", 0) == 0 || line.rfind("# seed:", 0) == 0 ||
        line.rfind("# recipe:", 0) == 0 || line.rfind("# soil:", 0) == 0)
      continue;
    out << line << '\n';
  }
  out.close();
  const std::string html =
      reduced_report(root, " --set fit.data='\"" + (root / "site.csv").string() + "\"'");
  CHECK(has(html, "each method&apos;s estimate comes from site.csv."));
  CHECK_FALSE(has(html, "the synthetic truth is the law"));
  CHECK_FALSE(has(html, "noise realisation"));
  CHECK_FALSE(has(html, "overconfident"));
  // The vehicle table has no truth and no Monte-Carlo columns either.
  CHECK(has(html, "<th>&sigma; (delta)</th>"));
  CHECK_FALSE(has(html, "synthetic truth"));
  CHECK_FALSE(has(html, "Monte Carlo"));
}

TEST_CASE("findings: a softness law under which no reading reproduces the paper says so",
          "[report]") {
  // Constant softness (alpha = beta = 0): c does not depend on its argument, so both
  // readings give the same runs, and at 10^-10.5 m/(Pa s) b = 1e5 kg/s grows too.
  const fs::path root = washboard::testing::fresh_dir("findings-no-reading");
  const std::string html = reduced_report(
      root,
      " --set softness.source=custom --set softness.alpha_per_mm=0 --set softness.beta_per_mm=0"
      " --set softness.gamma_a=-10.5 --set softness.gamma_b=-10.5");
  CHECK(has(html, "Neither reading reproduces the paper&apos;s stated outcome"));
  CHECK_FALSE(has(html, "Only the height reading"));
  const auto summary =
      nlohmann::json::parse(washboard::testing::slurp(root / "report" / "summary.json"));
  REQUIRE(summary["softness_readings"].size() == 4);
  for (const auto& r : summary["softness_readings"]) CHECK(r["softness"] == "custom");
}

TEST_CASE("findings: a range of G(T)/G(0) whose ends print alike is one number", "[report]") {
  wr::Facts d = facts();
  // The uncertainty of one fit method, one case: its samples' G(T)/G(0).
  wr::UncertaintyMethod m;
  m.method = "paper";
  m.samples = 3;
  wr::UncertainCase c;
  c.name = "fig9";
  c.wavelength_m = 1.0;
  c.damping_kg_s = 2e4;
  c.counts = {3, 0, 0};
  c.growth_ratios = {1.01902, 1.01898, 1.01904};
  m.cases = {c};
  d.uncertainty.ran = true;
  d.uncertainty.axis_values = {{1.0}, {2e4}};
  d.uncertainty.methods = {m};
  const std::string heading = "How sure the phases are";
  CHECK(has(finding(d, heading), "of 3 sampled vehicle laws, G(T)/G(0) 1.019 in each"));
  d.uncertainty.methods[0].cases[0].growth_ratios[0] = 1.0312;
  CHECK(has(finding(d, heading), "of 3 sampled vehicle laws, G(T)/G(0) from 1.019 to 1.031"));

  // Mixed traffic: one phase over three shares.
  wr::TrafficMethod t;
  t.method = "paper";
  t.cases = {{{0.0, {}, sim::Phase::kMarginal, 1.0},
              {0.1, {}, sim::Phase::kFlattened, 0.99912},
              {0.2, {}, sim::Phase::kFlattened, 0.99908}}};
  d.traffic.ran = true;
  d.traffic.heavy_name = "van";
  d.traffic.case_names = {"fig9"};
  d.traffic.shares = {0.0, 0.1, 0.2};
  d.traffic.methods = {t};
  CHECK(has(finding(d, "Mixed traffic"),
            "\"fig9\" marginal at 0 (G(T)/G(0) 1), flattened at 0.1–0.2 (G(T)/G(0) 0.9991 "
            "throughout)"));
  d.traffic.methods[0].cases[0][2].growth_ratio = 0.9985;
  CHECK(has(finding(d, "Mixed traffic"), "flattened at 0.1–0.2 (G(T)/G(0) 0.9991 to 0.9985)"));
}

TEST_CASE("findings: a law extrapolated beyond 10 times is said in words and in summary.json",
          "[findings]") {
  wr::Facts d = facts();
  wr::TrafficMethod t;
  t.method = "paper";
  t.cases = {{{0.0, {}, sim::Phase::kMarginal, 1.0}, {0.1, {}, sim::Phase::kFlattened, 0.9991}}};
  d.traffic.ran = true;
  d.traffic.heavy_name = "lorry";
  d.traffic.case_names = {"fig9"};
  d.traffic.shares = {0.0, 0.1};
  d.traffic.methods = {t};
  d.traffic.fitted = {2000, 22198};
  d.traffic.heavy_pressure_Pa = 245166;
  d.traffic.outside_factor = 11.04;
  d.traffic.extrapolated = true;
  d.traffic.paper_factor = 2.76;
  d.traffic.far_limit = 10;
  d.traffic.far_extrapolated = true;
  const std::string said =
      "The lorry's law is the fit's P-laws 11 times beyond the fitted loads' pressures, more "
      "than 10 times: an extrapolation the data do not support";
  CHECK(has(finding(d, "Mixed traffic"), said));
  CHECK(wr::far_extrapolation_sentence(d.traffic).find(said) == 1);
  nlohmann::json j = nlohmann::json::parse(wr::summary_json(d, {}))["mixed_traffic"];
  CHECK(j["far_extrapolation"] == true);
  CHECK(j["far_extrapolation_limit"] == 10.0);
  CHECK(j["outside_fit_factor"] == 11.04);
  // 3.21 times (the paper's van): an extrapolation beyond the paper's, but not a far one.
  d.traffic.outside_factor = 3.21;
  d.traffic.far_extrapolated = false;
  CHECK_FALSE(has(finding(d, "Mixed traffic"), "do not support"));
  CHECK(wr::far_extrapolation_sentence(d.traffic).empty());
  j = nlohmann::json::parse(wr::summary_json(d, {}))["mixed_traffic"];
  CHECK(j["far_extrapolation"] == false);
}

TEST_CASE("findings: each leads with its result in one sentence of at most 40 words", "[report]") {
  using washboard::testing::first_sentence;
  using washboard::testing::word_count;
  // The splitting itself: an abbreviation or a number does not end the sentence.
  CHECK(first_sentence("G grows 2.5 times (Fig. 8a). Then it stops.") ==
        "G grows 2.5 times (Fig. 8a).");
  CHECK(word_count("one two  three") == 3);
  wr::Facts d = facts();
  const std::vector<wr::Finding> findings = wr::report_findings(d);
  REQUIRE(findings.size() >= 6);
  for (const wr::Finding& f : findings) {
    INFO(f.heading << ": " << f.text);
    const int words = word_count(first_sentence(f.text));
    CHECK(words >= 5);
    CHECK(words <= washboard::testing::kFirstSentenceWords);
    // The paragraph is the lead; the numbers after it are list items.
    CHECK(word_count(f.text) <= washboard::testing::kParagraphWords);
  }
}

namespace {

// A rough-road run whose relief goes from rms0 to rms1, its dominant wavelength `selected`.
wr::WavelengthRun rough_run(double v, double rms0, double rms1, double selected) {
  wr::WavelengthRun r;
  r.speed_m_s = v;
  r.lambda_star_m = 0.069 * v;
  r.run = run("roughness", sim::Method::kQuasiStatic, 2e4, result(sim::Phase::kMarginal, 1, 0.1));
  r.run.result.spectra.rms_m = {rms0, rms1};
  r.run.result.spectra.dominant_wavelength_m = {1.0, selected};
  return r;
}

wr::Facts with_rough_road(double rms1_at_10, double rms1_at_14) {
  wr::Facts d = facts();
  wr::WavelengthSelection& w = d.wavelength;
  w.ran = true;
  w.iso_class = "C";
  w.road.length_m = 20;
  w.at_speed = rough_run(10, 4e-3, rms1_at_10, 0.70);
  w.speeds = {rough_run(6, 4e-3, 1e-4, 0.42), w.at_speed, rough_run(14, 4e-3, rms1_at_14, 0.98)};
  return d;
}

}  // namespace

TEST_CASE("findings: the rough road says first what its rms did", "[report]") {
  // The rms falls at every speed: the road flattened, and what is named decays least.
  wr::Facts d = with_rough_road(5e-5, 2e-4);
  std::string text = finding(d, "The rough road flattens");
  CHECK(text.rfind("At v = 10 m/s the road flattened: its rms fell to 0.0125 of its initial "
                   "(4 to 0.05 mm after 60 min)",
                   0) == 0);
  CHECK(has(text, "The wavelength that decays least is 0.7 m, 1.01 times the linear theory's"));
  CHECK(has(text,
            "Over v = 6–14 m/s the rms fell at all 3 speeds (rms(T)/rms(0) 0.0125 to "
            "0.05)"));
  CHECK(has(text, "the wavelength that decays least spans 0.42–0.98 m"));
  CHECK_FALSE(has(text, "grows fastest"));
  // Both field ranges, each with its source, and the paper's choice of omega0 from one.
  CHECK(has(text, "field washboards' 0.3–0.9 m (Mays & Faybishenko 2000)"));
  CHECK(has(text,
            "The paper's §5 takes λ = 0.5–1 m at v = 10–15 m/s from field observations "
            "and chose ω0 from it"));
  CHECK(has(text, "by construction: 2 of the 2 speeds run in it lie inside"));

  // It grows at 14 m/s only: the sweep says so, and names the wavelength neither way.
  d = with_rough_road(5e-5, 8e-3);
  text = finding(d, "The rough road flattens");
  CHECK(has(text,
            "the rms grew at 1 (rms(T)/rms(0) 2) and fell at 2 (rms(T)/rms(0) 0.0125 to "
            "0.025) of the 3 speeds"));
  CHECK(has(text, "; the dominant wavelength spans"));
  // It grows at the vehicle's speed: the heading and the name follow.
  d = with_rough_road(1.2e-2, 8e-3);
  text = finding(d, "The rough road grows");
  CHECK(text.rfind("At v = 10 m/s the road grew: its rms rose to 3 times its initial", 0) == 0);
  CHECK(has(text, "The wavelength that grows fastest is 0.7 m"));
}

namespace {

wr::RoughnessRun scan_run(double rms0, double v, sim::SoftnessArgument a, double ratio) {
  wr::RoughnessRun r;
  r.rms0_m = rms0;
  r.speed_m_s = v;
  r.reading = a;
  r.cells = 1280;
  r.run = run("scan", sim::Method::kQuasiStatic, 2e4, result(sim::Phase::kMarginal, 1, 0.1));
  r.run.result.spectra.rms_m = {rms0, rms0 * ratio};
  return r;
}

wr::Facts with_scan(double settlement_ratio_at_10mm) {
  using A = sim::SoftnessArgument;
  wr::Facts d = with_rough_road(5e-5, 2e-4);
  wr::RoughnessScan& s = d.roughness;
  s.ran = true;
  s.rms_levels_m = {1e-5, 1e-3, 1e-2};
  s.speeds_m_s = {10};
  s.readings = {A::kHeight, A::kSettlement};
  s.runs = {scan_run(1e-5, 10, A::kHeight, 0.02),
            scan_run(1e-5, 10, A::kSettlement, 0.03),
            scan_run(1e-3, 10, A::kHeight, 0.05),
            scan_run(1e-3, 10, A::kSettlement, 0.04),
            scan_run(1e-2, 10, A::kHeight, 0.5),
            scan_run(1e-2, 10, A::kSettlement, settlement_ratio_at_10mm)};
  s.runs[4].refused = "too rough";
  return d;
}

}  // namespace

TEST_CASE("findings: the roughness scan says whether and where a rough road grows", "[report]") {
  wr::Facts d = with_scan(0.1);
  std::string text = finding(d, "Rougher roads flatten too");
  CHECK(text.rfind("Started from 0.01 to 10 mm rms, the rough road flattens in all 5 runs that "
                   "ran: rms(T)/rms(0) is 0.02–0.1",
                   0) == 0);
  // The refused road is where the model stops, named by its reading and level.
  CHECK(has(text, "The model refuses 1 of the 6 roads at t = 0 (the height reading's at 10 mm)"));
  CHECK(has(text, "0.01 mm: 0.02–0.03; 1 mm: 0.04–0.05; 10 mm: 0.1."));
  CHECK(has(text, "on 1280 cells"));
  CHECK_FALSE(has(text, "It grows"));
  // The settlement reading grows at 10 mm: the lead and the place say so.
  d = with_scan(2.5);
  text = finding(d, "Where a rough road grows");
  CHECK(text.rfind("Started from 0.01 to 10 mm rms, the rough road grows in 1 of 5 runs that ran "
                   "and flattens in the others (rms(T)/rms(0) 0.02–2.5).",
                   0) == 0);
  CHECK(has(text,
            "It grows with the height reading in 0 of 2 runs, with the settlement reading "
            "in 1 of 3 runs (at 10 mm)."));
  // Every run refused: none ran, and the finding says so rather than a range.
  for (wr::RoughnessRun& r : d.roughness.runs) r.refused = "too rough";
  text = finding(d, "Rougher roads flatten too");
  CHECK(text.rfind("No run of the roughness scan (from 0.01 to 10 mm rms) ran.", 0) == 0);
}

namespace {

// A 2 x 3 λ–b map whose cells end at G(T) = (1 + i/10) G(0), G(0) = 20 mm, with checks: the
// finer grid on cells 0 and 5, the other solver on cell 4.
wr::PhaseMap checked_map(sim::Phase phase) {
  wr::PhaseMap map;
  map.parameters = {"wavelength_m", "damping_kg_s"};
  map.axis_values = {{0.5, 1.5}, {5e3, 2e4, 1e5}};
  map.spacing = {"linear", "log"};
  for (std::size_t i = 0; i < 6; ++i) {
    sim::SweepCell cell;
    cell.values = {map.axis_values[0][i / 3], map.axis_values[1][i % 3]};
    cell.phase = phase;
    cell.other_rule_phase = phase;
    cell.growth_ratio = 1 + 0.1 * static_cast<double>(i);
    cell.final_amplitude_m = 0.02 * cell.growth_ratio;
    map.result.cells.push_back(cell);
    map.labels.push_back(phase);
  }
  map.refined.what = "the grid refined by 2";
  map.refined.cells = {0, 5};
  map.refined.runs = {map.result.cells[0], map.result.cells[5]};
  map.refined.runs[1].growth_ratio *= 1.02;
  map.solvers.what = "maccormack";
  map.solvers.cells = {4};
  map.solvers.runs = {map.result.cells[4]};
  map.solvers.runs[0].growth_ratio = 1.5;
  map.solvers.runs[0].final_amplitude_m = 0.03;
  map.quasi_static_min_gamma = 0.05;  // b < 10⁴ kg/s for the paper's car
  return map;
}

std::string details(const wr::Facts& d, const std::string& heading) {
  for (const wr::Finding& f : wr::report_findings(d)) {
    if (f.heading == heading) {
      std::string out;
      for (const std::string& line : f.details) out += line + "\n";
      return out;
    }
  }
  FAIL("no finding \"" << heading << "\"");
  return "";
}

std::size_t words(const std::string& text) {
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string w; in >> w;) ++n;
  return n;
}

}  // namespace

TEST_CASE("findings: the checked phase map leads with its undetermined rates", "[report]") {
  wr::Facts d = facts();
  d.settings.sweep_method = sim::Method::kQuasiStatic;
  d.sweep_height = checked_map(sim::Phase::kCorrugated);
  d.sweep_settlement = checked_map(sim::Phase::kFlattened);
  const std::string heading = "The phase map, checked";
  std::string lead;
  for (const wr::Finding& f : wr::report_findings(d))
    if (f.heading == heading) lead = f.text;
  CHECK(has(lead,
            "The checks leave 0 of 6 height-map labels (0 %) and 0 of 6 settlement-map "
            "labels (0 %) undetermined"));
  CHECK(words(lead) <= 40);
  std::string list = details(d, heading);
  CHECK(has(list, "Rule: the paper's (from t = 0, tolerance 7·10⁻⁴ G(0))"));
  CHECK(has(list,
            "Height map: 6 corrugated, 0 flattened, 0 marginal with the checks applied; "
            "the after_first_minute rule labels 0 of 6 cells, 0 % otherwise"));
  CHECK(has(list,
            "Height map: the grid refined by 2: 0 of 2 checked cells, 0 % change label; "
            "the largest change of G(T)/G(0) is 2 % (λ = 1.5 m, b = 1·10⁵ kg/s)"));
  // The other solver on G(T) − G(0) and the label: 20 · 0.4 = 8 mm against 10 mm.
  CHECK(has(list,
            "Height map: maccormack: 0 of 1 checked cells, 0 % change label; λ = 1.5 m, "
            "b = 2·10⁴ kg/s: G(T) − G(0) = 8 mm corrugated (quasi-static) against 10 mm "
            "corrugated (maccormack)"));
  CHECK(has(list,
            "Height map: outside the quasi-static solver's domain (b < 1·10⁴ kg/s, "
            "Γ < 0.05): 2 of 6 cells, 33 %; 0 of them checked with maccormack"));

  // Change the numbers: the sentences follow.
  d.sweep_height.labels[4] = sim::Phase::kUndetermined;
  d.sweep_height.solvers.runs[0].phase = sim::Phase::kMarginal;
  d.sweep_height.result.cells[1].other_rule_phase = sim::Phase::kMarginal;
  d.sweep_height.solvers.cells = {3};  // now below the domain's damping
  d.sweep_height.quasi_static_min_gamma = 0.3;
  d.settings.solver.phase_rule = sim::phase_rule(sim::PhaseStart::kAfterFirstMinute);
  CHECK(has(finding(d, heading), "The checks leave 1 of 6 height-map labels (17 %) and 0 of 6"));
  list = details(d, heading);
  CHECK(has(list, "Rule: after_first_minute (from t_1, tolerance 3·10⁻⁴ G(t_1))"));
  CHECK(has(list, "the paper rule labels 1 of 6 cells, 17 % otherwise"));
  CHECK(has(list,
            "maccormack: 1 of 1 checked cells, 100 % change label; λ = 1.5 m, "
            "b = 5·10³ kg/s: G(T) − G(0) = 6 mm corrugated (quasi-static) against 10 mm "
            "marginal (maccormack)"));
  CHECK(has(list, "(b < 6·10⁴ kg/s, Γ < 0.3): 4 of 6 cells, 67 %; 1 of them checked"));
  // A MacCormack map has no quasi-static domain to state.
  d.sweep_height.quasi_static_min_gamma = 0;
  CHECK_FALSE(has(details(d, heading), "Height map: outside"));
}

TEST_CASE("figures: the trend maps show the ratio the phase rule looks at", "[report]") {
  wr::Facts d = facts();
  // G(T)/G(0) = 100 and G(T)/G(t_1) = 1.5 in every cell: the scale follows the one shown.
  for (wr::PhaseMap* map : {&d.sweep_height, &d.sweep_settlement}) {
    for (sim::SweepCell& cell : map->result.cells) cell.growth_ratio = 100, cell.trend_ratio = 1.5;
  }
  REQUIRE(d.settings.solver.phase_rule.start == sim::PhaseStart::kPaper);
  for (const char* number : {"8c", "8d"}) {
    const std::string paper = caption(d, number);
    CHECK(
        has(paper, "log10 of G(T)/G(0), the change the paper's phase rule (from t = 0) looks at"));
    CHECK(has(paper, "The colour scale spans ±2 (a factor 100)"));
    CHECK_FALSE(has(paper, "G(t_1)"));
  }
  d.settings.solver.phase_rule = sim::phase_rule(sim::PhaseStart::kAfterFirstMinute);
  for (const char* number : {"8c", "8d"}) {
    const std::string minute = caption(d, number);
    CHECK(
        has(minute, "log10 of G(T)/G(t_1), the change the after_first_minute phase rule looks at"));
    CHECK(has(minute, "The colour scale spans ±0.2 (a factor 1.58)"));
  }
}
