// Tyres that leave the road (docs/model.md §2.12): the column's choice, the airborne time
// mean, the labels and the finding are pure functions of the facts, so each test builds runs
// by hand, changes one, and checks that what is said changes with it; the [contact] table's
// refusals are one line each.
#include "catch.h"

#include <cmath>
#include <string>
#include <vector>

#include "config/config.h"
#include "pipeline/contact.h"
#include "report/contact.h"
#include "report/facts.h"
#include "report/first_sentence.h"

namespace wr = washboard::report;
namespace wa = washboard::app;
namespace sim = washboard::sim;
using sim::Phase;

namespace {

// A run that ended with `phase` at G(T)/G(0) = `ratio`, its lifted fraction `lifted` at
// t = 0, 100, 200 s.
wr::CaseRun run_of(Phase phase, double ratio, const std::vector<double>& lifted) {
  wr::CaseRun run;
  run.solver.method = sim::Method::kCharacteristics;
  run.result.t_s = {0, 100, 200};
  run.result.amplitude_m = {0.02, 0.02 * (1 + ratio) / 2, 0.02 * ratio};
  run.result.phase = phase;
  run.result.growth_ratio = ratio;
  run.result.lifted_fraction = lifted;
  return run;
}

wr::ContactRun row_of(const std::string& name, double b, Phase bi, double bi_ratio, Phase uni,
                      double uni_ratio, Phase map = Phase::kCorrugated) {
  wr::ContactRun row;
  row.name = name;
  row.wavelength_m = 1.0;
  row.damping_kg_s = b;
  row.speed_m_s = 10;
  row.map_phase = map;
  row.bilateral = run_of(bi, bi_ratio, {0, 0.4, 0.4});
  row.unilateral = run_of(uni, uni_ratio, {0, 0.8, 0.6});
  return row;
}

// The paper's two cases and a column of three dampings, one of whose labels changes.
wr::Facts contact_facts() {
  wr::Facts d;
  wr::ContactComparison& o = d.contact;
  o.ran = true;
  o.duration_s = 200;
  o.cells = 64;
  o.outputs = 2;
  o.map_duration_s = 3600;
  o.column_wavelength_m = 1.0194;
  o.column_axis = "damping_kg_s";
  o.cases = {row_of("fig9", 2e4, Phase::kMarginal, 1.0001, Phase::kFlattened, 0.0235),
             row_of("fig10", 1e5, Phase::kFlattened, 0.033, Phase::kFlattened, 0.0238)};
  o.cases[0].stated = Phase::kCorrugated;
  o.cases[1].stated = Phase::kFlattened;
  o.column = {row_of("", 5e3, Phase::kCorrugated, 1.2, Phase::kFlattened, 0.02),
              row_of("", 3e4, Phase::kFlattened, 0.5, Phase::kFlattened, 0.03),
              row_of("", 2e5, Phase::kFlattened, 0.01, Phase::kFlattened, 0.02)};
  return d;
}

wr::Finding finding_of(const wr::Facts& d) {
  std::vector<wr::Finding> out;
  wr::contact_finding(d, {}, out);
  REQUIRE(out.size() == 1);
  return out.front();
}

std::string all_text(const wr::Finding& f) {
  std::string s = f.text;
  for (const std::string& x : f.details) s += "\n" + x;
  return s;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    wa::load_config("", overrides);
  } catch (const wa::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("contact: the airborne time mean is the trapezoid over the outputs",
          "[report][contact]") {
  sim::CaseResult r;
  r.t_s = {0, 1, 2, 4};
  r.lifted_fraction = {0, 1, 1, 0};
  // (0.5 + 1 + 1) / 4
  CHECK(wr::airborne_time_mean(r) == Approx(0.625).epsilon(1e-15));
  r.lifted_fraction = {0.25, 0.25, 0.25, 0.25};
  CHECK(wr::airborne_time_mean(r) == Approx(0.25).epsilon(1e-15));
  r.lifted_fraction.pop_back();  // not one a sample
  CHECK(std::isnan(wr::airborne_time_mean(r)));
  r.lifted_fraction.clear();
  CHECK(std::isnan(wr::airborne_time_mean(r)));
}

TEST_CASE("contact: a pair's labels and ratios, and a failed run", "[report][contact]") {
  wr::ContactRun row = row_of("fig9", 2e4, Phase::kMarginal, 1.0001, Phase::kFlattened, 0.0235);
  wr::ContactPair p = wr::contact_pair(row);
  REQUIRE(p.ok);
  CHECK(p.changed());
  CHECK(p.bilateral_ratio == 1.0001);
  CHECK(p.unilateral_ratio == 0.0235);
  // {0, 0.8, 0.6} over 0, 100, 200 s: (40 + 70) / 200.
  CHECK(p.unilateral_airborne == Approx(0.55).epsilon(1e-12));
  CHECK(p.bilateral_lifted == Approx(0.3).epsilon(1e-12));
  CHECK(p.unilateral_final_airborne == 0.6);
  row.unilateral.result.phase = Phase::kMarginal;
  CHECK_FALSE(wr::contact_pair(row).changed());
  row.unilateral.outcome = {true, "characteristics scheme went unstable"};
  p = wr::contact_pair(row);
  CHECK_FALSE(p.ok);
  CHECK_FALSE(p.changed());
}

TEST_CASE("contact: the map's column nearest the wavelength asked for", "[report][contact]") {
  std::vector<double> lambdas, dampings;
  for (int i = 0; i < 32; ++i) lambdas.push_back(0.4 + i * 1.6 / 31);
  for (int i = 0; i < 32; ++i) dampings.push_back(5e3 * std::pow(40.0, i / 31.0));
  const wa::ContactColumn c =
      wa::contact_column({"wavelength_m", "damping_kg_s"}, {lambdas, dampings}, 1.0, 8);
  REQUIRE(c.missing.empty());
  CHECK(c.wavelength_m == lambdas[12]);  // 1.0194 m
  CHECK(c.axis == "damping_kg_s");
  REQUIRE(c.cells.size() == 8);
  CHECK(c.cells.front() == 12 * 32);
  CHECK(c.cells.back() == 12 * 32 + 31);
  CHECK(c.values.front() == dampings.front());
  CHECK(c.values.back() == dampings.back());
  // The axes the other way round: the wavelength the faster one.
  const wa::ContactColumn t =
      wa::contact_column({"damping_kg_s", "wavelength_m"}, {dampings, lambdas}, 1.0, 2);
  REQUIRE(t.cells.size() == 2);
  CHECK(t.cells.front() == 12);
  CHECK(t.cells.back() == 31 * 32 + 12);
  CHECK(wa::contact_column({"speed_m_s", "damping_kg_s"}, {{10}, {1e4}}, 1.0, 2).missing ==
        "the phase map has no wavelength_m axis");
  CHECK(wa::contact_column({"wavelength_m"}, {lambdas}, 1.0, 2).missing ==
        "the phase map has 1 axes, not two");
  CHECK(wa::contact_column({"wavelength_m", "omega0_rad_s"}, {lambdas, {100}}, 1.0, 2)
            .missing.find("not damping_kg_s or speed_m_s") != std::string::npos);
}

TEST_CASE("contact: the finding says what changes, from the runs' numbers", "[report][contact]") {
  wr::Facts d = contact_facts();
  const wr::Finding f = finding_of(d);
  const std::string text = all_text(f);
  CHECK(f.heading == "Tyres that leave the road");
  CHECK(has(f.text, "G(T)/G(0) = 0.0235 (fig9, flattened) and 0.0238 (fig10, flattened)"));
  CHECK(has(f.text, "against bilateral 1 (marginal) and 0.033 (flattened)"));
  CHECK(has(f.text, "off the road 55 % and 55 % of the time"));
  CHECK(has(f.text, "1 of 3 column labels change"));
  CHECK(has(f.text, "200 s on 64 cells per wavelength"));
  CHECK(has(text, "b = 5·10³ kg/s: corrugated → flattened"));
  CHECK(has(text, "lower in 2 of 3 cells"));  // 0.03 < 0.5, 0.02 < 1.2, not 0.02 < 0.01
  CHECK(has(text, "fig9 (λ = 1 m, b = 2·10⁴ kg/s; the paper: corrugated): bilateral marginal"));
  CHECK(has(text, "(the label changes)"));
  // The map's own labels (all corrugated here) against the short bilateral runs.
  CHECK(has(text, "the same label in 1 of 3 cells"));
  CHECK(has(text, "of the map's 3600 s"));
  const std::string lead = washboard::testing::first_sentence(f.text);
  CHECK(washboard::testing::word_count(lead) <= washboard::testing::kFirstSentenceWords);
  CHECK(washboard::testing::word_count(f.text) <= washboard::testing::kParagraphWords);

  CHECK_FALSE(has(text, "last off the road"));  // off the road at T
  // Tyres back on the road before T: the mean is said to be of the hops before.
  d.contact.cases[1].unilateral.result.lifted_fraction = {0, 0.5, 0};
  CHECK(has(all_text(finding_of(d)),
            "0 % of the loop at T (last off the road at t = 100 s: the mean is of the hops "
            "before, and falls with a longer run than 200 s)"));
  CHECK(wr::contact_pair(d.contact.cases[1]).last_airborne_s == 100);
  d.contact.cases[1].unilateral.result.lifted_fraction = {0, 0, 0};
  CHECK(has(all_text(finding_of(d)), "0 % of the loop at T, never off the road"));
  CHECK(wr::contact_pair(d.contact.cases[1]).last_airborne_s == -1);
  // A second label that changes is counted and named.
  d.contact.column[2].unilateral.result.phase = Phase::kCorrugated;
  const std::string two = all_text(finding_of(d));
  CHECK(has(two, "2 of 3 column labels change"));
  CHECK(has(two, "b = 2·10⁵ kg/s: flattened → corrugated"));
  // A failed run is left out of the counts and said.
  d.contact.column[0].unilateral.outcome = {true, "it blew up"};
  const std::string failed = all_text(finding_of(d));
  CHECK(has(failed, "1 of 2 column labels change"));
  d.contact.cases[0].bilateral.outcome = {true, "it blew up"};
  CHECK(has(all_text(finding_of(d)), "fig9: a run failed: it blew up"));
  // No column: the reason is said.
  d.contact.column.clear();
  d.contact.column_wavelength_m = 0;
  d.contact.column_missing = "the phase map has no wavelength_m axis";
  CHECK(has(all_text(finding_of(d)),
            "No column of the map: the phase map has no wavelength_m axis."));
}

TEST_CASE("contact: summary.json's entry counts the changed labels", "[report][contact]") {
  wr::Facts d = contact_facts();
  const nlohmann::json j = wr::contact_json(d);
  CHECK(j["duration_s"] == 200.0);
  CHECK(j["cells_per_wavelength"] == 64);
  CHECK(j["column_phase_changes"] == 1);
  CHECK(j["column_compared"] == 3);
  CHECK(j["column"][0]["phase_changed"] == true);
  CHECK(j["column"][0]["map_phase"] == "corrugated");
  CHECK(j["cases"][0]["unilateral"]["airborne_time_mean"].get<double>() ==
        Approx(0.55).epsilon(1e-12));
  CHECK(j["cases"][0]["bilateral"].contains("tensile_time_mean"));
  CHECK_FALSE(j["cases"][0].contains("t_s"));
  const nlohmann::json data = nlohmann::json::parse(wr::contact_data_json(d));
  CHECK(data["cases"][1]["unilateral"]["lifted_fraction"].size() == 3);
}

TEST_CASE("config: the [contact] table is refused where absurd, one line each",
          "[config][contact]") {
  CHECK(error_of({"contact.duration_s=0.0"}).find("contact.duration_s must be > 0 (got 0)") !=
        std::string::npos);
  CHECK(error_of({"contact.duration_s=7200.0"})
            .find("contact.duration_s must be at most 3600 s (got 7200)") != std::string::npos);
  CHECK(error_of({"contact.cells=4"}).find("contact.cells must be >= 8 (got 4)") !=
        std::string::npos);
  CHECK(error_of({"contact.outputs=1"}).find("contact.outputs must be >= 2 (got 1)") !=
        std::string::npos);
  CHECK(error_of({"contact.dampings=-1"}).find("contact.dampings must be >= 0") !=
        std::string::npos);
  CHECK(error_of({"contact.wavelength_m=1000.0"})
            .find("contact.wavelength_m must be in [0.01, 100] m") != std::string::npos);
  CHECK(error_of({"contact.colour=1"}).find("contact.colour") != std::string::npos);
  for (const std::string& e : {error_of({"contact.cells=4"}), error_of({"contact.outputs=1"})})
    CHECK(e.find('\n') == std::string::npos);
  const wa::Config c = wa::load_config("", {"contact={duration_s=60.0, cells=32, dampings=3}"});
  CHECK(c.contact.enabled);
  CHECK(c.contact.duration_s == 60.0);
  CHECK(c.contact.cells == 32);
  CHECK(c.contact.dampings == 3);
  CHECK(c.contact.outputs == 60);
  CHECK_FALSE(wa::load_config("", {"contact.enabled=false"}).contact.enabled);
  // Not in the built-in defaults: a configuration without the table keeps its checksum.
  CHECK(wa::load_config("", {}).effective_toml.find("[contact]") == std::string::npos);
}
