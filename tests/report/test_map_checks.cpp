// The report's checks of its phase maps (pipeline/map_checks.h; docs/model.md §2.4 d), through the
// binary on the reduced configuration: a 4 x 3 map, 10 minutes of road time. The end-to-end
// test is [slow] (its MacCormack runs on the grid rule cost a minute under the sanitizers);
// every report test runs the checks' code, on the paper's grid.
#include "catch.h"

#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/map_checks.h"
#include "reduced_report.h"
#include "run_washboard.h"

using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// "λ=…,b=…": a cell by its axis values, as summary.json names it.
std::string place(const json& at) {
  return std::to_string(at["wavelength_m"].get<double>()) + "," +
         std::to_string(at["damping_kg_s"].get<double>());
}

// The counts in "N corrugated, N flattened, N marginal[, N undetermined]".
std::map<std::string, int> counts(const std::string& text) {
  std::map<std::string, int> out;
  const std::regex part("([0-9]+) (corrugated|flattened|marginal|undetermined)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), part); it != std::sregex_iterator();
       ++it) {
    out[(*it)[2]] = std::stoi((*it)[1]);
  }
  return out;
}

}  // namespace

TEST_CASE("map checks: subgrids are every n-th point and the last, and centred points",
          "[report][map_checks]") {
  using washboard::app::centred_indices;
  using washboard::app::every_nth_index;
  CHECK(every_nth_index(32, 4) == std::vector<std::size_t>{0, 4, 8, 12, 16, 20, 24, 28, 31});
  CHECK(every_nth_index(4, 4) == std::vector<std::size_t>{0, 3});
  CHECK(every_nth_index(3, 1) == std::vector<std::size_t>{0, 1, 2});
  CHECK(every_nth_index(1, 4) == std::vector<std::size_t>{0});
  CHECK(centred_indices(32, 1) == std::vector<std::size_t>{16});
  CHECK(centred_indices(32, 2) == std::vector<std::size_t>{8, 24});
  CHECK(centred_indices(3, 1) == std::vector<std::size_t>{1});
  CHECK(centred_indices(2, 5) == std::vector<std::size_t>{0, 1});  // no more than the axis has
}

TEST_CASE(
    "map checks: the report checks each map, and a label a check does not confirm is "
    "undetermined",
    "[report][map_checks][e2e][slow]") {
  const fs::path root = fresh_dir("map-checks");
  // The grid rule, not the reduced configuration's paper grid: the paper's grid is then a
  // check of its own.
  const auto r = run_washboard("report --out " + (root / "report").string() +
                               washboard::testing::reduced_report_args(root / "cache") +
                               " --set 'solver.grid=\"resonance\"'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json summary = json::parse(slurp(root / "report" / "summary.json"));
  const std::string page = slurp(root / "report" / "index.html");
  for (const char* reading : {"height", "settlement"}) {
    INFO(reading);
    const json& m = summary["phase_map_checks"][reading];
    CHECK(m["grid"] == "resonance");
    // 4 x 3 map: lambda indices {0, 3} x b indices {0, 2} refined; the centre (2, 1) and the
    // row nearest 2 x 2πv/ω0 = 1.257 m (index 2, 1.5 m) at its two lowest dampings (the
    // centre's and index 0) with the other solver.
    REQUIRE(m["refined"]["status"] == "ok");
    REQUIRE(m["solvers"]["status"] == "ok");
    CHECK(m["refined"]["checked"] == 4);
    CHECK(m["refined"]["cells"].size() == 4);
    CHECK(m["solvers"]["what"] == "maccormack");
    CHECK(m["solvers"]["checked"] == 2);
    CHECK(m["solvers"]["cells"][0]["at"]["wavelength_m"] == 1.5);
    CHECK(m["solvers"]["cells"][1]["at"]["wavelength_m"] == 1.5);
    CHECK(m["solvers"]["cells"][1]["at"]["damping_kg_s"] == 1e4);
    // The undetermined cells are exactly those where some check gives another label.
    std::set<std::string> disagree, undetermined;
    long long changed = 0;
    for (const char* check : {"refined", "solvers"}) {
      for (const json& c : m[check]["cells"]) {
        if (c["phase"] != c["check_phase"]) disagree.insert(place(c["at"])), ++changed;
      }
      CHECK(m[check]["changed"].get<long long>() <= m[check]["checked"].get<long long>());
    }
    CHECK(m["refined"]["changed"].get<long long>() + m["solvers"]["changed"].get<long long>() ==
          changed);
    for (const json& at : m["undetermined"]) undetermined.insert(place(at));
    CHECK(undetermined == disagree);
    // Every cell has one label; the summary's counts are the checked labels'.
    const auto n = counts(m["labels"].get<std::string>());
    int total = 0;
    for (const auto& [label, count] : n) total += count;
    CHECK(total == 12);
    CHECK((n.count("undetermined") ? n.at("undetermined") : 0) ==
          static_cast<int>(undetermined.size()));
    CHECK(summary["phase_diagrams"][reading] == m["labels"]);
    // The other phase rule's changes and the cells outside the quasi-static domain, typed:
    // as the page states them, and as the map's own phase data count them.
    CHECK(m["other_rule"] == "after_first_minute");
    REQUIRE(m["other_rule_changes"].is_number_integer());
    const long long rule = m["other_rule_changes"];
    CHECK(rule >= 0);
    CHECK(rule <= 12);
    CHECK(page.find("the after_first_minute rule labels " + std::to_string(rule) +
                    " of 12 cells") != std::string::npos);
    const json& domain = m["quasi_static_domain"];
    REQUIRE(domain.is_object());
    const double below = domain["min_damping_kg_s"];
    CHECK(domain["min_gamma"] == washboard::app::kQuasiStaticMinGamma);
    CHECK(below == Approx(domain["min_gamma"].get<double>() * 2 * 1000.0 * 100.0));  // paper.toml
    const std::string csv =
        slurp(root / "report" / "data" /
              (std::string(reading) == "height" ? "phase.csv" : "phase_settlement.csv"));
    long long outside = 0, rows = 0;
    const std::regex row("\n[0-9.e+-]+,([0-9.e+-]+),");
    for (auto it = std::sregex_iterator(csv.begin(), csv.end(), row); it != std::sregex_iterator();
         ++it) {
      ++rows, outside += std::stod((*it)[1]) < below;
    }
    CHECK(rows == 12);
    CHECK(outside > 0);  // 1e4 kg/s of 1e4 .. 1e5: not vacuous
    CHECK(outside < 12);
    CHECK(domain["cells_outside"] == outside);
    long long checked_outside = 0;
    for (const json& c : m["solvers"]["cells"])
      checked_outside += c["at"]["damping_kg_s"].get<double>() < below;
    CHECK(domain["outside_checked"] == checked_outside);
    CHECK(page.find("Γ &lt; 0.1): " + std::to_string(outside) + " of 12 cells") !=
          std::string::npos);
    // The paper's grid was run over the whole map and compared.
    CHECK(m["paper_grid_changes"].is_number_integer());
    CHECK(m["paper_grid_changes"].get<long long>() >= 0);
    CHECK(m["paper_grid_changes"].get<long long>() <= 12);
  }
  // The finding and the table say it, with the numbers of the run.
  const json& h = summary["phase_map_checks"]["height"];
  CHECK(page.find("The phase map, checked") != std::string::npos);
  CHECK(page.find("the grid refined by 2: " + std::to_string(h["refined"]["changed"].get<int>()) +
                  " of 4 checked cells, ") != std::string::npos);
  CHECK(page.find("maccormack: " + std::to_string(h["solvers"]["changed"].get<int>()) +
                  " of 2 checked cells, ") != std::string::npos);
  // The continuous companions, with the resonance harmonics, are drawn.
  CHECK(fs::exists(root / "report" / "figures" / "fig08c_trend_height.png"));
  CHECK(fs::exists(root / "report" / "figures" / "fig08d_trend_settlement.png"));
}
