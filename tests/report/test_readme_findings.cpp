// The README's "What it finds" is held against a fresh default report: every number it
// quotes is what `washboard report` (no arguments) computes today. The same run (the only
// full default report of the suite: about a minute) also holds every figure it draws to the
// layout rule that the e2e tests hold the reduced report's to: no legend or text label over
// a data mark or another label.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "report/number_format.h"
#include "run_washboard.h"

using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string findings_section() {
  const std::string readme = slurp(fs::path(WASHBOARD_SOURCE_DIR) / "README.md");
  const auto begin = readme.find("What it finds");
  const auto end = readme.find("\n## ", begin);
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  return readme.substr(begin, end - begin);
}

std::string fixed(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

const json& find_case(const json& summary, const std::string& name, const std::string& solver) {
  for (const json& c : summary["cases"]) {
    if (c["name"] == name && c["solver"] == solver && c["softness"] == "Table 1") return c;
  }
  FAIL("no case " << name << " with " << solver);
  static const json none;
  return none;
}

}  // namespace

TEST_CASE("readme: the findings quote the default report's numbers and its figures overlap nothing",
          "[report][slow]") {
  const fs::path dir = fresh_dir("readme-findings");
  const auto r = run_washboard("report --quiet --out report", "cd " + dir.string() + " &&");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json summary = json::parse(slurp(dir / "report" / "summary.json"));

  // Every figure of the default report: the renderer's own layout boxes, as summary.json
  // lists them (render::overlaps), empty; and every figure listed has them.
  REQUIRE(summary["figures"].size() >= 17);
  for (const json& f : summary["figures"]) {
    INFO(f["file"].get<std::string>() << ":\n" << f["layout_overlaps"].dump(1));
    REQUIRE(f["layout_overlaps"].is_array());
    CHECK(f["layout_overlaps"].empty());
  }
  // Collapse the README's line breaks so a number split over two lines still matches.
  const std::string text = std::regex_replace(findings_section(), std::regex("\\s+"), " ");
  INFO(text);

  const json& paper = summary["vehicle"]["methods"]["paper"]["beta"];
  const json& global = summary["vehicle"]["methods"]["global-ode"]["beta"];
  using washboard::report::with_uncertainty;
  CHECK(text.find("β = " + with_uncertainty(paper["value"], paper["sigma"]) + " /mm") !=
        std::string::npos);
  CHECK(text.find("truth of " + fixed("%.3g", summary["vehicle"]["truth"]["beta"])) !=
        std::string::npos);
  CHECK(text.find("gives " + with_uncertainty(global["value"], global["sigma"])) !=
        std::string::npos);

  // "only when c's argument is read as the height H": the paper's cases run both ways.
  CHECK(text.find("only when c's argument is read as the height H") != std::string::npos);
  for (const json& r : summary["softness_readings"]) {
    INFO(r.dump());
    const bool reproduced = r["status"] == "ok" && r["phase"] == r["stated_phase"];
    if (r["softness_argument"] == "height") CHECK(reproduced);
    if (r["softness_argument"] == "settlement" && r["name"] == "fig10") CHECK_FALSE(reproduced);
  }
  CHECK(summary["softness_readings"].size() == 4);

  // The rough road: what its rms did at the vehicle's speed and over the speeds, and what
  // the wavelength that decays least is.
  const json& w = summary["wavelength_selection"];
  using washboard::report::table_number;
  const json& at = w["at_speed"];
  const double l = at["selected_wavelength_m"].get<double>();
  REQUIRE(at["rms_ratio"].get<double>() < 1);
  CHECK(text.find("at 10 m/s its rms falls to " + table_number(at["rms_ratio"].get<double>()) +
                  " of its initial (" + table_number(1e3 * at["rms_m"][0].get<double>()) + " to " +
                  table_number(1e3 * at["rms_m"][1].get<double>()) + " mm in 1 h)") !=
        std::string::npos);
  CHECK(text.find("The wavelength that decays least is " + table_number(l) + " m at 10 m/s (" +
                  fixed("%.2f", l / at["lambda_star_m"].get<double>()) + " λ*)") !=
        std::string::npos);
  double lo = HUGE_VAL, hi = 0, r_lo = HUGE_VAL, r_hi = 0;
  int inside = 0;
  for (const json& r : w["speeds"]) {
    const double s = r["selected_wavelength_m"].get<double>(), ratio = r["rms_ratio"];
    REQUIRE(ratio < 1);  // "at all 9 speeds"
    lo = std::min(lo, s), hi = std::max(hi, s);
    r_lo = std::min(r_lo, ratio), r_hi = std::max(r_hi, ratio);
    inside += s >= 0.3 && s <= 0.9;
  }
  CHECK(text.find("at all " + std::to_string(w["speeds"].size()) + " speeds of 4–20 m/s to " +
                  table_number(r_lo) + "–" + table_number(r_hi)) != std::string::npos);
  CHECK(text.find("but " + table_number(lo) + "–" + table_number(hi) + " m over the speeds") !=
        std::string::npos);
  CHECK(text.find("at " + std::to_string(inside) + " of " + std::to_string(w["speeds"].size()) +
                  " speeds") != std::string::npos);
  // The roughness scan: where it grows, per reading.
  for (const char* reading : {"height", "settlement"}) {
    int ran = 0, grew = 0;
    for (const json& r : summary["roughness_scan"]["runs"]) {
      if (r["reading"] != reading || r["status"] != "ok") continue;
      ++ran, grew += r["rms_ratio"].get<double>() >= 1;
      if (std::string(reading) == "height" && r["rms_ratio"].get<double>() >= 1)
        CHECK(r["rms0_m"].get<double>() == 1e-5);  // "only at 0.01 mm"
    }
    CHECK(text.find(std::string(reading) + " reading in " + std::to_string(grew) + " of " +
                    std::to_string(ran)) != std::string::npos);
  }

  // "blows up after 2.5 s": the time in the check's message, to one decimal.
  std::smatch m;
  const std::string heun = summary["heun_central"]["message"];
  REQUIRE(std::regex_search(heun, m, std::regex("at t = ([0-9.]+) s")));
  CHECK(text.find("blows up after " + fixed("%.1f", std::stod(m[1])) + " s") != std::string::npos);

  // The paper's cases: fig10 flattened by both solvers; fig9 marginal with MacCormack under the
  // paper's rule (its start-up dip), corrugated with quasi-static.
  CHECK(find_case(summary, "fig10", "maccormack")["phase"] == "flattened");
  CHECK(find_case(summary, "fig9", "quasi-static")["phase"] == "corrugated");
  const json& mac9 = find_case(summary, "fig9", "maccormack");
  CHECK(mac9["phase"] == "marginal");
  CHECK(text.find("MacCormack's fig9 is marginal") != std::string::npos);
  const json fig9 = json::parse(slurp(dir / "report" / "data" / "cases" / "fig9.json"));
  const double g0 = fig9["amplitude_m"][0].get<double>();
  CHECK(text.find("its G is " + fixed("%.4f", fig9["amplitude_m"][1].get<double>() / g0) +
                  " of G(0) at the first output (" + fixed("%.0f", fig9["t_s"][1].get<double>()) +
                  " s) and then grows to " + fixed("%.4f", mac9["growth_ratio"].get<double>())) !=
        std::string::npos);
  CHECK(fig9["amplitude_m"][1].get<double>() < g0);
}

TEST_CASE("readme: a five-minute read whose links resolve", "[report]") {
  const fs::path root = fs::weakly_canonical(WASHBOARD_SOURCE_DIR);
  const std::string readme = slurp(root / "README.md");
  CHECK(std::count(readme.begin(), readme.end(), '\n') <= 150);
  // Every relative link of the README and of docs/ names a file of the repository.
  for (const fs::path& page : {root / "README.md", root / "docs" / "user-guide.md"}) {
    const std::string text = slurp(page);
    const std::regex link(R"(\]\(([^)#:]+)(#[^)]*)?\))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link);
         it != std::sregex_iterator(); ++it) {
      const fs::path target = page.parent_path() / (*it)[1].str();
      INFO(page.filename().string() << " links to " << (*it)[1].str());
      CHECK(fs::exists(target));
      CHECK(fs::weakly_canonical(target).string().rfind(root.string(), 0) == 0);
    }
  }
}
