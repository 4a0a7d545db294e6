// summary.json (report/summary_json.h) from facts made here, no run: its keys, every number
// at full precision, a failed run as a status and a message with null results, a map cell
// named by its axis values in grid order, and the optional sections only when they ran.
// (A whole report's summary.json: tests/report/test_report_e2e.cpp.)
#include "catch.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/facts.h"
#include "report/figure_data.h"
#include "report/summary_json.h"

namespace wr = washboard::report;
namespace ws = washboard::sim;
using nlohmann::json;

namespace {

ws::SweepCell cell(ws::Phase phase, double ratio) {
  ws::SweepCell c;
  c.phase = c.other_rule_phase = phase;
  c.growth_ratio = ratio;
  return c;
}

// A 2 x 3 map over wavelength (slowest) and damping, all flattened.
wr::PhaseMap small_map() {
  wr::PhaseMap m;
  m.parameters = {"wavelength_m", "damping_kg_s"};
  m.axis_values = {{0.5, 1.0}, {1e4, 2e4, 5e4}};
  m.spacing = {"linear", "log"};
  for (double wavelength_m : m.axis_values[0]) {
    for (double damping_kg_s : m.axis_values[1]) {
      m.result.cells.push_back(cell(ws::Phase::kFlattened, 0.5));
      m.result.cells.back().values = {wavelength_m, damping_kg_s};
    }
  }
  m.labels.assign(6, ws::Phase::kFlattened);
  return m;
}

wr::CaseRun case_run(const std::string& name, ws::Method method, ws::Phase phase, double ratio) {
  wr::CaseRun r;
  r.name = name;
  r.law = "Table 1";
  r.solver.method = method;
  r.result.phase = phase;
  r.result.growth_ratio = ratio;
  return r;
}

wr::Facts facts() {
  wr::Facts d;
  d.provenance.program_version = "9.9.9";
  d.provenance.git_commit = "abc123";
  d.provenance.git_dirty = true;
  d.provenance.built_utc = "2026-12-25T00:00:00Z";
  d.settings.sha256 = "f00d";
  washboard::fit::MethodResult paper;
  paper.name = washboard::fit::kMethodPaper;
  washboard::fit::MethodResult broken;
  broken.name = "broken";
  broken.status = "no convergence";
  broken.failure = "the fit did not converge";
  d.fit.methods = {paper, broken};
  d.sweep_height = small_map();
  d.sweep_settlement = small_map();
  d.timings = {{"fit", 1.0 / 3}, {"cases", 2.5}};
  return d;
}

}  // namespace

TEST_CASE("summary json: every section's key, the optional ones only when they ran",
          "[report][summary_json]") {
  wr::Facts d = facts();
  const std::string text = wr::summary_json(d, {});
  CHECK(text.back() == '\n');
  const json j = json::parse(text);
  for (const char* key :
       {"versions", "built_utc", "config_sha256", "timings", "figures", "cases", "vehicle",
        "phase_diagrams", "phase_map_checks", "softness_readings", "heun_central", "linear_theory",
        "wavelength_selection", "roughness_scan"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  for (const char* key : {"uncertainty", "mixed_traffic", "stripes", "sensitivity", "onset"}) {
    INFO(key);
    CHECK_FALSE(j.contains(key));
  }
  CHECK(j["wavelength_selection"].is_null());
  CHECK(j["roughness_scan"].is_null());
  CHECK(j["versions"]["program"] == "9.9.9");
  CHECK(j["versions"]["git_dirty"] == true);
  CHECK(j["built_utc"] == "2026-12-25T00:00:00Z");
  CHECK(j["config_sha256"] == "f00d");
  // A stage that ran adds its section.
  d.stripes.ran = true;
  d.stripes.step = 0.03;
  d.stripes.harmonics = 3;
  wr::StripeMap failed;
  failed.speed_m_s = 10;
  failed.outcome = {true, "over the budget"};
  d.stripes.maps = {failed};
  const json s = json::parse(wr::summary_json(d, {}))["stripes"];
  CHECK(s["step"] == 0.03);
  CHECK(s["harmonics"] == 3);
  REQUIRE(s["maps"].size() == 1);
  CHECK(s["maps"][0]["status"] == "failed");
  CHECK(s["maps"][0]["message"] == "over the budget");
  CHECK_FALSE(s["maps"][0].contains("flattened"));
}

TEST_CASE("summary json: numbers at full precision, non-finite ones null",
          "[report][summary_json]") {
  wr::Facts d = facts();
  const double ratio = 0.1 + 0.2;  // 0.30000000000000004: not the page's rounding
  d.cases = {case_run("fig9", ws::Method::kMacCormack, ws::Phase::kCorrugated, ratio)};
  wr::LinearCheck linear;
  linear.wavelength_m = 1.0;
  linear.analytic_per_s = 1e-5 / 3;
  linear.maccormack_per_s = std::numeric_limits<double>::quiet_NaN();
  linear.quasi_static_per_s = HUGE_VAL;
  d.linear = {linear};
  const json j = json::parse(wr::summary_json(d, {}));
  CHECK(j["cases"][0]["growth_ratio"].get<double>() == ratio);
  CHECK(j["timings"]["fit"].get<double>() == 1.0 / 3);
  CHECK(j["timings"]["cases"] == 2.5);
  CHECK(j["linear_theory"][0]["analytic_per_s"].get<double>() == 1e-5 / 3);
  CHECK(j["linear_theory"][0]["maccormack_per_s"].is_null());
  CHECK(j["linear_theory"][0]["quasi_static_per_s"].is_null());
  CHECK(j["linear_theory"][0]["status"] == "ok");
}

TEST_CASE("summary json: a failed run is a status and a message, its results null",
          "[report][summary_json]") {
  wr::Facts d = facts();
  wr::CaseRun failed = case_run("fig10", ws::Method::kMacCormack, ws::Phase::kFlattened, 0.9);
  failed.outcome = {true, "maccormack scheme went unstable"};
  d.cases = {case_run("fig9", ws::Method::kMacCormack, ws::Phase::kCorrugated, 1.5), failed};
  d.cases_quasi = {case_run("fig9", ws::Method::kQuasiStatic, ws::Phase::kMarginal, 1.0)};
  d.cases_fitted = {case_run("fig9", ws::Method::kQuasiStatic, ws::Phase::kFlattened, 0.7)};
  d.cases_fitted[0].law = "fit: paper";
  const json j = json::parse(wr::summary_json(d, {}));
  // In order: the configured runs, then quasi-static, then each fitted law's.
  REQUIRE(j["cases"].size() == 4);
  CHECK(j["cases"][0]["phase"] == "corrugated");
  CHECK(j["cases"][0]["status"] == "ok");
  CHECK_FALSE(j["cases"][0].contains("message"));
  CHECK(j["cases"][1]["name"] == "fig10");
  CHECK(j["cases"][1]["status"] == "failed");
  CHECK(j["cases"][1]["message"] == "maccormack scheme went unstable");
  CHECK(j["cases"][1]["phase"].is_null());
  CHECK(j["cases"][1]["growth_ratio"].is_null());
  CHECK(j["cases"][2]["solver"] == "quasi-static");
  CHECK(j["cases"][2]["phase"] == "marginal");
  CHECK(j["cases"][3]["softness"] == "fit: paper");
  // A fit method that failed, beside the paper's.
  const json& methods = j["vehicle"]["methods"];
  CHECK(methods["paper"]["status"] == "ok");
  CHECK_FALSE(methods["paper"].contains("message"));
  CHECK(methods["broken"]["status"] == "failed");
  CHECK(methods["broken"]["fit_status"] == "no convergence");
  CHECK(methods["broken"]["message"] == "the fit did not converge");
  for (const char* k : {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"}) {
    INFO(k);
    CHECK(j["vehicle"]["table1"].contains(k));
  }
}

TEST_CASE("summary json: a map's cells are named by their axis values, first axis slowest",
          "[report][summary_json]") {
  wr::Facts d = facts();
  wr::PhaseMap& m = d.sweep_height;
  m.labels[4] = ws::Phase::kUndetermined;  // row 1 (1.0 m), column 1 (2e4 kg/s)
  m.refined.what = "the grid refined by 2";
  m.refined.outcome = {true, "over the budget"};
  m.solvers.what = "maccormack";
  m.solvers.cells = {3};
  m.solvers.runs = {cell(ws::Phase::kCorrugated, 1.2)};
  const json j = json::parse(wr::summary_json(d, {}))["phase_map_checks"];
  const json& h = j["height"];
  REQUIRE(h["undetermined"].size() == 1);
  CHECK(h["undetermined"][0] == json{{"wavelength_m", 1.0}, {"damping_kg_s", 2e4}});
  CHECK(h["refined"] == json{{"what", "the grid refined by 2"},
                             {"status", "failed"},
                             {"message", "over the budget"}});
  CHECK(h["solvers"]["status"] == "ok");
  CHECK(h["solvers"]["checked"] == 1);
  CHECK(h["solvers"]["changed"] == 1);
  REQUIRE(h["solvers"]["cells"].size() == 1);
  const json& checked = h["solvers"]["cells"][0];
  CHECK(checked["at"] == json{{"wavelength_m", 1.0}, {"damping_kg_s", 1e4}});
  CHECK(checked["phase"] == "flattened");
  CHECK(checked["check_phase"] == "corrugated");
  CHECK(checked["check_growth_ratio"] == 1.2);
  // No quasi-static domain unless the map has one; the other map untouched.
  CHECK_FALSE(h.contains("quasi_static_domain"));
  CHECK(j["settlement"]["undetermined"].empty());
  d.sweep_height.quasi_static_min_gamma = 0.1;
  const json domain =
      json::parse(wr::summary_json(d, {}))["phase_map_checks"]["height"]["quasi_static_domain"];
  const double min_damping = 0.1 * 2 * d.settings.vehicle.mass_kg * d.settings.vehicle.omega0_rad_s;
  REQUIRE(min_damping == 2e4);  // the default car: the column at 1e4 lies below it
  CHECK(domain["min_gamma"] == 0.1);
  CHECK(domain["min_damping_kg_s"] == min_damping);
  CHECK(domain["cells_outside"] == 2);
  CHECK(domain["outside_checked"] == 1);  // the solver check's cell 3
}

TEST_CASE("summary json: the figures as drawn", "[report][summary_json]") {
  wr::DrawnFigure f;
  f.number = "8a";
  f.file = "figures/phase.png";
  f.caption = "The phase map";
  f.width = 640;
  f.height = 480;
  f.pixel_sha256 = "beef";
  f.overlaps = {"legend over data"};
  const json j = json::parse(wr::summary_json(facts(), {f, f}))["figures"];
  REQUIRE(j.size() == 2);
  CHECK(j[0] == json{{"file", "figures/phase.png"},
                     {"number", "8a"},
                     {"caption", "The phase map"},
                     {"pixel_sha256", "beef"},
                     {"width", 640},
                     {"height", 480},
                     {"layout_overlaps", {"legend over data"}}});
}
