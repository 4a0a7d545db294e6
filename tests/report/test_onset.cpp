// The onset speed (docs/model.md §3.5): the rows' analysis and the finding are pure functions
// of the facts, so each test builds rows of labels, changes one, and checks that what is said
// changes with it.
#include "catch.h"

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/onset.h"
#include "report/facts.h"
#include "report/first_sentence.h"
#include "report/onset.h"

namespace wr = washboard::report;
namespace sim = washboard::sim;
using sim::Phase;

namespace {

constexpr Phase C = Phase::kCorrugated, F = Phase::kFlattened, M = Phase::kMarginal;

const std::vector<double> kSpeeds = {2, 4, 6, 8, 10, 12, 14};

std::vector<sim::SweepCell> cells_of(const std::vector<std::vector<Phase>>& rows) {
  std::vector<sim::SweepCell> out;
  for (const auto& row : rows) {
    for (Phase p : row) {
      sim::SweepCell c;
      c.phase = p;
      out.push_back(c);
    }
  }
  return out;
}

// Facts with an onset map per reading of `height` and `settlement` rows (dampings 2e4, 4e4, ...
// kg/s: ζ = 0.1, 0.2, ... for the default vehicle), the first row refined as `refined`.
wr::Facts onset_facts(const std::vector<std::vector<Phase>>& height,
                      const std::vector<std::vector<Phase>>& settlement,
                      const std::vector<Phase>& refined) {
  wr::Facts d;
  washboard::fit::MethodResult paper;
  paper.name = washboard::fit::kMethodPaper;
  d.fit.methods = {paper};
  wr::Onset& o = d.onset;
  o.ran = true;
  o.wavelength_m = 1.0;
  o.speeds_m_s = kSpeeds;
  for (std::size_t r = 0; r < height.size(); ++r) o.dampings_kg_s.push_back(2e4 * (r + 1.0));
  for (const auto* rows : {&height, &settlement}) {
    wr::OnsetMap m;
    m.reading =
        rows == &height ? sim::SoftnessArgument::kHeight : sim::SoftnessArgument::kSettlement;
    m.cells = cells_of(*rows);
    m.refined_rows = {0};
    m.refined = cells_of({refined});
    o.maps.push_back(m);
  }
  return d;
}

// The finding alone (no figures listed).
std::vector<wr::Finding> findings_of(const wr::Facts& d) {
  std::vector<wr::Finding> out;
  wr::onset_finding(d, {}, out);
  return out;
}

}  // namespace

TEST_CASE("onset: a row's crossings, windows and edges", "[report][onset]") {
  const wr::RowOnset band = wr::row_onset({F, F, C, C, C, M, F}, kSpeeds);
  CHECK(std::string(band.verdict()) == "band");
  CHECK(band.onset_m_s == 6);
  CHECK(band.below_m_s == 4);
  CHECK(band.top_m_s == 10);
  CHECK(band.crossings == 2);
  CHECK(band.windows == 1);
  CHECK(band.corrugated == 3);
  CHECK(band.has_onset());

  const wr::RowOnset onset = wr::row_onset({M, M, M, M, C, C, C}, kSpeeds);
  CHECK(std::string(onset.verdict()) == "onset");
  CHECK(onset.onset_m_s == 10);
  CHECK(onset.top_m_s == 14);
  CHECK(onset.crossings == 1);

  // A marginal speed inside the corrugated ones makes two windows; v_c stays the lowest.
  const wr::RowOnset holes = wr::row_onset({F, C, M, C, C, F, F}, kSpeeds);
  CHECK(std::string(holes.verdict()) == "several windows");
  CHECK(holes.windows == 2);
  CHECK(holes.crossings == 4);
  CHECK(holes.onset_m_s == 4);
  CHECK(holes.top_m_s == 10);

  const wr::RowOnset none = wr::row_onset({F, F, M, M, F, F, F}, kSpeeds);
  CHECK(std::string(none.verdict()) == "none in range");
  CHECK(std::isnan(none.onset_m_s));
  CHECK(std::isnan(none.top_m_s));
  CHECK_FALSE(none.has_onset());

  const wr::RowOnset all = wr::row_onset(std::vector<Phase>(7, C), kSpeeds);
  CHECK(std::string(all.verdict()) == "corrugated throughout");
  CHECK(std::isnan(all.below_m_s));
  CHECK_FALSE(all.has_onset());

  const wr::RowOnset low = wr::row_onset({C, C, F, F, F, F, F}, kSpeeds);
  CHECK(std::string(low.verdict()) == "from the lowest speed");
  CHECK(low.top_m_s == 4);
}

TEST_CASE("onset: the refined rows are spread evenly, the ends among them", "[report][onset]") {
  using washboard::app::onset_refined_rows;
  CHECK(onset_refined_rows(32, 3) == std::vector<std::size_t>{0, 16, 31});
  CHECK(onset_refined_rows(32, 1) == std::vector<std::size_t>{15});
  CHECK(onset_refined_rows(3, 5) == std::vector<std::size_t>{0, 1, 2});
  CHECK(onset_refined_rows(32, 0).empty());
}

TEST_CASE("onset: the finding quotes the row nearest the damping ratio, from the labels",
          "[report][onset]") {
  // Rows at ζ = 0.1, 0.2, 0.3 (b = 2, 4, 6·10⁴ kg/s; M = 1000 kg, ω0 = 100 rad/s).
  const std::vector<std::vector<Phase>> height = {
      {F, F, F, C, C, M, F}, {F, F, F, F, F, F, F}, {F, F, F, F, F, F, F}};
  const std::vector<std::vector<Phase>> settlement = {
      {M, C, C, C, C, C, M}, {M, M, C, C, M, M, M}, {M, M, M, M, M, M, M}};
  wr::Facts d = onset_facts(height, settlement, {F, F, F, C, C, M, F});
  std::vector<wr::Finding> all = findings_of(d);
  REQUIRE(all.size() == 1);
  const wr::Finding* f = &all[0];
  const std::string lead = washboard::testing::first_sentence(f->text);
  CHECK(washboard::testing::word_count(lead) <= washboard::testing::kFirstSentenceWords);
  CHECK(lead.find("At ζ = 0.1 ") != std::string::npos);
  CHECK(lead.find("v_c = 8 m/s nor above 10 m/s") != std::string::npos);
  CHECK(lead.find("settlement reading, none below 4 m/s nor above 12 m/s") != std::string::npos);
  REQUIRE(f->details.size() >= 4);
  CHECK(f->details[0].find("1 of 3 rows") != std::string::npos);
  CHECK(f->details[0].find("2 rows (ζ = 0.2–0.3) corrugate at no speed") != std::string::npos);
  CHECK(f->details[1].find("2 of 3 rows (ζ = 0.1–0.2)") != std::string::npos);
  CHECK(f->details[2].find("1 of 1 rows (ζ = 0.1) keep") != std::string::npos);
  // Beside the experiments' threshold: the height row is a window, the settlement rows too.
  CHECK(f->details.back().find("height reading 0 of the 1 rows that corrugate have such a "
                               "threshold (corrugated up to 14 m/s) and 1 a lower edge") !=
        std::string::npos);
  CHECK(f->details.back().find("settlement reading 0 of the 2 rows") != std::string::npos);

  // One label moved: the lead follows it, and the refined row now differs from the map's.
  d.onset.maps[0].cells[2].phase = C;
  all = findings_of(d);
  REQUIRE(all.size() == 1);
  f = &all[0];
  CHECK(f->text.find("v_c = 6 m/s nor above 10 m/s") != std::string::npos);
  CHECK(f->details[2].find("0 of 1 rows") != std::string::npos);
  CHECK(f->details[2].find("6 m/s → 8 m/s") != std::string::npos);

  // A quoted ratio nearer the second row quotes that row: no corrugation there.
  d.onset.quoted_damping_ratio = 0.21;
  all = findings_of(d);
  REQUIRE(all.size() == 1);
  f = &all[0];
  CHECK(f->text.find("At ζ = 0.2 ") != std::string::npos);
  CHECK(f->text.find("height reading, corrugated at no speed from 2 m/s to 14 m/s") !=
        std::string::npos);
}

TEST_CASE("onset: summary.json has each row's verdict and v_c, none where there is none",
          "[report][onset]") {
  const wr::Facts d =
      onset_facts({{F, F, C, C, F, F, F}, {F, F, F, F, F, F, F}},
                  {{M, M, M, M, M, M, M}, {C, C, C, C, C, C, C}}, {F, F, C, C, F, F, F});
  const nlohmann::json j = wr::onset_json(d);
  const auto& height = j["maps"][0]["rows"];
  REQUIRE(height.size() == 2);
  CHECK(height[0]["verdict"] == "band");
  CHECK(height[0]["onset_m_s"] == 6.0);
  CHECK(height[0]["top_m_s"] == 8.0);
  CHECK(height[1]["verdict"] == "none in range");
  CHECK_FALSE(height[1].contains("onset_m_s"));
  CHECK(j["maps"][1]["rows"][1]["verdict"] == "corrugated throughout");
  CHECK(j["maps"][0]["refined"]["rows"][0]["same_as_map"] == true);
  CHECK(j["maps"][1]["refined"]["rows"][0]["same_as_map"] == false);
  CHECK(j.dump().find("null") == std::string::npos);
}
