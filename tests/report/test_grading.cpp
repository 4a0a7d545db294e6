// The section "When the road needs grading" (report/grading.h) on facts made here: its rows'
// days, passes and "not within the run" against the clock worked out by hand from G(t), its
// finding's lead, and data/grading.json.
#include "catch.h"

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "first_sentence.h"
#include "report/grading.h"

using namespace washboard::report;
namespace sim = washboard::sim;

namespace {

GradingRun run_of(sim::SoftnessArgument reading, const PaperCase& p, double speed_m_s,
                  std::vector<double> g_m) {
  GradingRun r;
  r.reading = reading;
  r.name = p.name;
  r.wavelength_m = p.wavelength_m;
  r.damping_kg_s = p.damping_kg_s;
  r.stated = p.stated;
  r.speed_m_s = speed_m_s;
  for (std::size_t k = 0; k < g_m.size(); ++k) r.t_s.push_back(60.0 * k);
  r.amplitude_m = std::move(g_m);
  return r;
}

// Facts with the defaults' clock (2 axles, 20 cm patches, the 25 mm depth) and four runs.
Facts grading_facts() {
  Facts d;
  Grading& g = d.grading;
  g.ran = true;
  g.volumes = {50, 100, 250, 500, 1000};
  g.figure_volumes = {50, 1000};
  g.speeds_m_s = {10, 20};
  const PaperCase& corrugated = paper_cases()[0];
  const PaperCase& flattened = paper_cases()[1];
  const auto settlement = sim::SoftnessArgument::kSettlement;
  // 20 mm to 30 mm by 0.5 mm a minute: 25 mm at 600 s.
  std::vector<double> growing = {0.020};
  for (int k = 1; k <= 20; ++k) growing.push_back(0.020 + 0.0005 * k);
  g.runs.push_back(run_of(settlement, corrugated, 10, growing));
  g.runs.push_back(run_of(settlement, corrugated, 20, growing));
  // Falling to 0.5 mm and staying there: neither trigger, saturated.
  std::vector<double> falling = {0.020, 0.010, 0.002};
  for (int k = 3; k <= 20; ++k) falling.push_back(0.0005);
  g.runs.push_back(run_of(settlement, flattened, 10, falling));
  g.runs.push_back(run_of(settlement, flattened, 20, falling));
  return d;
}

}  // namespace

TEST_CASE("grading: the table's days, passes and triggers from G(t) by hand", "[report]") {
  const Facts d = grading_facts();
  const std::vector<GradingRow> rows = grading_rows(d);
  REQUIRE(rows.size() == 8);  // four runs, two triggers each
  // The corrugated case at 10 m/s, the 25 mm depth: 600 s of loading; a vehicle loads a point
  // 2 x 0.2 / 10 = 0.04 s, so N vehicles a day give 0.04 N s a day.
  const GradingRow& depth10 = rows[0];
  CHECK(depth10.trigger == "depth");
  REQUIRE(depth10.time.reached);
  CHECK(depth10.time.loading_s == Approx(600).epsilon(1e-12));
  CHECK(depth10.passes == Approx(600 * 10 / 0.2).epsilon(1e-12));
  REQUIRE(depth10.days.size() == 5);
  const double volumes[5] = {50, 100, 250, 500, 1000};
  for (int i = 0; i < 5; ++i) {
    INFO(volumes[i] << " vehicles a day");
    CHECK(depth10.days[i] > 0.999999 * 600 / (0.04 * volumes[i]));
    CHECK(depth10.days[i] < 1.000001 * 600 / (0.04 * volumes[i]));
  }
  CHECK(depth10.days[0] == Approx(300).epsilon(1e-12));  // 600 s at 2 s a day
  // 2 G(0) = 40 mm: not within the run, G(T) = 30 mm, still growing.
  const GradingRow& doubling10 = rows[1];
  CHECK(doubling10.trigger == "doubling");
  CHECK(doubling10.time.trigger_m == Approx(0.040).epsilon(1e-12));
  CHECK_FALSE(doubling10.time.reached);
  CHECK(doubling10.days.empty());
  CHECK(doubling10.time.final_amplitude_m == Approx(0.030).epsilon(1e-12));
  CHECK_FALSE(doubling10.time.saturated);
  CHECK(not_reached_text(doubling10.time).find("G(T) = 30 mm, growing") == 0);
  // The same G(t) at 20 m/s: the same loading, twice the passes, twice the days.
  const GradingRow& depth20 = rows[2];
  REQUIRE(depth20.time.reached);
  CHECK(depth20.passes == Approx(2 * depth10.passes).epsilon(1e-12));
  CHECK(depth20.days[4] == Approx(2 * depth10.days[4]).epsilon(1e-12));
  // The flattened case: neither trigger, saturated at 0.5 mm.
  for (std::size_t i = 4; i < 8; ++i) {
    CHECK_FALSE(rows[i].time.reached);
    CHECK(rows[i].time.saturated);
    CHECK(rows[i].passes == -1);
  }
  CHECK(rows[4].p_corrugated.empty());  // no uncertainty stage
}

TEST_CASE("grading: the finding leads with the days, the JSON holds the rows", "[report]") {
  const Facts d = grading_facts();
  std::vector<Finding> out;
  grading_finding(d, {}, out);
  REQUIRE(out.size() == 1);
  const std::string& lead = out[0].text;
  INFO(lead);
  CHECK(washboard::testing::word_count(washboard::testing::first_sentence(lead)) <=
        washboard::testing::kFirstSentenceWords);
  // 600 s at 40 s a day (1000 vehicles) is 15 days, at 2 s a day (50) 300 days.
  CHECK(lead.find("needs grading (25 mm) after 15–300 days with the settlement reading") !=
        std::string::npos);
  CHECK(lead.find("the flattened case does not") != std::string::npos);
  bool limits = false;
  for (const std::string& item : out[0].details)
    limits = limits || item.find("no recovery of the soil between passes") != std::string::npos;
  CHECK(limits);

  const nlohmann::json j = nlohmann::json::parse(grading_json(d));
  REQUIRE(j["rows"].size() == 8);
  CHECK(j["rows"][0]["days"][0].get<double>() == Approx(300).epsilon(1e-12));
  CHECK(j["rows"][1]["days"][0].get<double>() == -1);
  CHECK(j["runs"][0]["amplitude_m"].size() == 21);
}

TEST_CASE("grading: a trigger crossed before the first output is bounded by it", "[report]") {
  Facts d = grading_facts();
  // G jumps from 20 to 30 mm by the first output (60 s): 25 mm is interpolated at 30 s, known
  // only to lie in (0, 60 s]: by 60 / 40 = 1.5 days at 1000 vehicles a day, 30 days at 50.
  std::vector<double> jump = {0.020};
  for (int k = 1; k <= 20; ++k) jump.push_back(0.030);
  d.grading.runs[0].amplitude_m = jump;
  const std::vector<GradingRow> rows = grading_rows(d);
  REQUIRE(rows[0].time.reached);
  CHECK(rows[0].time.loading_s == Approx(30).epsilon(1e-12));
  CHECK(early(rows[0]));
  CHECK_FALSE(early(rows[2]));  // 20 m/s: still the 600 s run
  std::vector<Finding> out;
  grading_finding(d, {}, out);
  REQUIRE(out.size() == 1);
  INFO(out[0].text);
  CHECK(out[0].text.find("needs grading (25 mm) by 1.5–30 days with the settlement reading") !=
        std::string::npos);
  bool bound = false;
  for (const std::string& item : out[0].details)
    bound = bound || item.find(
                         "1 of the 2 triggers reached are crossed before the first output, "
                         "at t = 60 s") != std::string::npos;
  CHECK(bound);
}
