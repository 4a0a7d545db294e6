// washboard report, end to end, on a reduced configuration (small sweep, short runs).
#include "catch.h"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "first_sentence.h"
#include "fit_fixtures.h"
#include "reduced_report.h"
#include "render/image.h"
#include "report/number_format.h"
#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The reduced configuration (tests/reduced_report.h).
std::string reduced(const fs::path& cache) {
  return washboard::testing::reduced_report_args(cache);
}

// A report built once per process and shared by the checks that only read it. CTest runs
// each test case in a process of its own, in parallel: hence the pid in the name.
const fs::path& shared_report() {
  static const fs::path dir = [] {
    const fs::path root = fresh_dir("report-e2e-" + std::to_string(::getpid()));
    const auto r =
        run_washboard("report --out " + (root / "report").string() + reduced(root / "cache"),
                      "SOURCE_DATE_EPOCH=1700000000");
    INFO(r.err);
    REQUIRE(r.status == 0);
    return root / "report";
  }();
  return dir;
}

// A plain scan, not std::regex: its recursion overflows the stack on a data URI.
std::vector<std::string> image_sources(const std::string& html) {
  std::vector<std::string> out;
  const std::string open = "<img src=\"";
  for (std::size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const std::size_t begin = at + open.size();
    out.push_back(html.substr(begin, html.find('"', begin) - begin));
  }
  return out;
}

// Removes what is allowed to differ between two builds: measured times and cache hits.
std::string without_volatile(std::string html) {
  return std::regex_replace(html, std::regex("<span data-volatile=\"time\">[^<]*</span>"), "");
}

json without_timings(json j) {
  if (j.is_object()) {
    j.erase("timings");
    j.erase("wall_s");
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

}  // namespace

static void check_files(const fs::path& dir);
static void check_images(const fs::path& dir);
static void check_tables(const fs::path& dir);
static void check_wavelength_selection(const fs::path& dir);
static void check_uncertainty(const fs::path& dir);
static void check_mixed_traffic(const fs::path& dir);
static void check_stripes_and_sensitivity(const fs::path& dir);
static void check_grading(const fs::path& dir);

TEST_CASE("report: files, figures and tables of a reduced report", "[report][e2e]") {
  const fs::path& dir = shared_report();
  SECTION("every file the contract names exists") {
    check_files(dir);
  }
  SECTION("every image resolves and summary.json's checksums are its pixels") {
    check_images(dir);
  }
  SECTION("the tables show the numbers of fit.json") {
    check_tables(dir);
  }
  SECTION("the wavelength selection: the rough road's runs, figures and table") {
    check_wavelength_selection(dir);
  }
  SECTION("the doubt: sampled laws' phases, their binomial errors, figures and finding") {
    check_uncertainty(dir);
  }
  SECTION("mixed traffic: a van's share, each class's law at its pressure, extrapolation stated") {
    check_mixed_traffic(dir);
  }
  SECTION("the stripes' maps and the sensitivity runs: summary, tables and findings") {
    check_stripes_and_sensitivity(dir);
  }
  SECTION("when the road needs grading: the clock over the runs' G(t), table, figure, finding") {
    check_grading(dir);
  }
}

// data/grading.json's rows recomputed here from its runs' G(t): the first crossing, linear
// between outputs, and days = t / (N a l / v) with a = 2 and l = sqrt(0.16 m² / 4) = 0.2 m.
static void check_grading(const fs::path& dir) {
  const json g = json::parse(slurp(dir / "data" / "grading.json"));
  const std::string html = slurp(dir / "index.html");
  CHECK(html.find("<h3 id=\"grading\">When the road needs grading</h3>") != std::string::npos);
  CHECK(html.find("_grading_calendar.png") != std::string::npos);
  CHECK(html.find("<strong>When the road needs grading.</strong> At 10 m/s the corrugated case") !=
        std::string::npos);
  CHECK(html.find("no recovery of the soil between passes") != std::string::npos);
  CHECK(html.find("<th>P(corrugated)</th>") != std::string::npos);  // [uncertainty] is on
  REQUIRE(g["runs"].size() == 16);  // 2 readings x 2 cases x 4 speeds
  CHECK(g["added_runs"] == 12);     // 10 m/s is the readings' runs'
  REQUIRE(g["rows"].size() == 32);
  const std::vector<double> volumes = g["vehicles_per_day"];
  REQUIRE(volumes == std::vector<double>{50, 100, 250, 500, 1000});
  int reached = 0;
  for (std::size_t i = 0; i < g["rows"].size(); ++i) {
    const json& row = g["rows"][i];
    const json& run = g["runs"][i / 2];
    INFO(row.dump());
    REQUIRE(run["status"] == "ok");
    REQUIRE(row["case"] == run["case"]);
    const std::vector<double> t = run["t_s"], G = run["amplitude_m"];
    REQUIRE(t.size() == 61);  // the reduced report's 600 s, outputs every 10 s
    const double trigger = row["trigger"] == "depth" ? 0.025 : 2 * G.front();
    CHECK(row["trigger_m"].get<double>() == Approx(trigger).epsilon(1e-15));
    double at = -1;
    for (std::size_t k = 1; k < t.size() && at < 0 && G[0] < trigger; ++k) {
      if (G[k] >= trigger)
        at = t[k - 1] + (trigger - G[k - 1]) / (G[k] - G[k - 1]) * (t[k] - t[k - 1]);
    }
    CHECK(row["reached"].get<bool>() == (at >= 0));
    CHECK(row["final_amplitude_m"].get<double>() == G.back());
    if (at < 0) {
      for (const json& days : row["days"]) CHECK(days.get<double>() == -1);
      continue;
    }
    ++reached;
    const double v = run["speed_m_s"];
    CHECK(row["loading_s"].get<double>() > (1 - 1e-9) * at);
    CHECK(row["loading_s"].get<double>() < (1 + 1e-9) * at);
    CHECK(row["passes"].get<double>() == Approx(at * v / 0.2).epsilon(1e-9));
    for (std::size_t n = 0; n < volumes.size(); ++n) {
      const double days = at / (volumes[n] * 2 * 0.2 / v);
      CHECK(row["days"][n].get<double>() > (1 - 1e-9) * days);
      CHECK(row["days"][n].get<double>() < (1 + 1e-9) * days);
    }
  }
  // The settlement reading's corrugated case passes 25 mm at 10 m/s before the first output
  // (10 s), so the lead bounds it; the height reading's does not within the 600 s.
  CHECK(reached >= 1);
  CHECK(reached < 32);
  const std::string lead = "needs grading (25 mm) by ";
  CHECK(html.find(lead) != std::string::npos);
}

static void check_stripes_and_sensitivity(const fs::path& dir) {
  const json summary = json::parse(slurp(dir / "summary.json"));
  const std::string html = slurp(dir / "index.html");
  const json& stripes = summary["stripes"];
  REQUIRE(stripes.is_object());
  REQUIRE(stripes["maps"].size() == 1);
  const json& m = stripes["maps"][0];
  CHECK(m["status"] == "ok");
  CHECK(m["resonance_m"].get<double>() == Approx(2 * M_PI * 10 / 100).epsilon(1e-12));
  // 0.8 to 3.4 resonance wavelengths in steps of 10 %: 15 or 16 rows.
  CHECK(m["wavelengths_m"].size() >= 15);
  CHECK(m["wavelengths_m"].size() <= 16);
  CHECK(m["flattened"].size() == m["wavelengths_m"].size());
  for (const json& st : m["stripes"]) {
    INFO(st.dump());
    CHECK(st["follows"] == (std::fabs(st["offset_steps"].get<double>()) <= 1));
  }
  CHECK(html.find("<h3 id=\"stripes\">The flattened stripes</h3>") != std::string::npos);
  CHECK(html.find("<strong>The flattened stripes, tested.</strong>") != std::string::npos);

  // The onset maps (3 dampings x 6 speeds per reading, model.md §3.5): every row has a
  // verdict, and v_c where it has one lies on the speed grid, at or below the highest
  // corrugated speed; the refined rows are the first, the last and the quoted one.
  const json& onset = summary["onset"];
  REQUIRE(onset.is_object());
  REQUIRE(onset["maps"].size() == 2);
  REQUIRE(onset["speeds_m_s"].size() == 6);
  CHECK(onset["speeds_m_s"][0] == 2.0);
  CHECK(onset["speeds_m_s"][5] == 25.0);
  for (const json& m : onset["maps"]) {
    INFO(m.dump());
    REQUIRE(m["status"] == "ok");
    REQUIRE(m["rows"].size() == 3);
    for (const json& r : m["rows"]) {
      const int corrugated = r["corrugated_speeds"];
      CHECK(corrugated >= 0);
      CHECK(corrugated <= 6);
      CHECK(r.contains("onset_m_s") == (corrugated > 0));
      if (corrugated == 0) continue;
      CHECK(r["onset_m_s"].get<double>() >= 2.0);
      CHECK(r["onset_m_s"].get<double>() <= r["top_m_s"].get<double>());
    }
    REQUIRE(m["refined"]["status"] == "ok");
    CHECK(m["refined"]["rows"].size() >= 2);
    CHECK(m["refined"]["rows"].size() <= 3);
  }
  CHECK(summary["timings"].contains("onset"));
  CHECK(html.find("<h3 id=\"onset\">The onset speed</h3>") != std::string::npos);
  CHECK(html.find("<strong>The onset speed.</strong>") != std::string::npos);

  // Tyres that leave the road (model.md §2.12; tests/reduced_report.h: 60 s on 32 cells per
  // wavelength, 3 dampings of the 4 x 3 map's column at λ = 1 m): every run ran, each
  // airborne fraction is a fraction, the column's cell at fig10's damping is fig10's run.
  const json& contact = summary["contact"];
  REQUIRE(contact.is_object());
  CHECK(contact["solver"] == "characteristics");
  CHECK(contact["duration_s"] == 60.0);
  CHECK(contact["cells_per_wavelength"] == 32);
  CHECK(contact["column_wavelength_m"] == 1.0);
  REQUIRE(contact["cases"].size() == 2);
  REQUIRE(contact["column"].size() == 3);
  int changed = 0;
  for (const json* list : {&contact["cases"], &contact["column"]}) {
    for (const json& r : *list) {
      INFO(r.dump());
      REQUIRE(r["bilateral"]["status"] == "ok");
      REQUIRE(r["unilateral"]["status"] == "ok");
      for (const char* c : {"bilateral", "unilateral"}) {
        CHECK(r[c]["growth_ratio"].get<double>() > 0);
        CHECK(r[c]["growth_ratio"].get<double>() < 10);
      }
      const double airborne = r["unilateral"]["airborne_time_mean"];
      CHECK(airborne >= 0);
      CHECK(airborne <= 1);
      CHECK(r["bilateral"]["tensile_time_mean"].get<double>() >= 0);
      CHECK(r["bilateral"]["tensile_time_mean"].get<double>() <= 1);
      CHECK(r["phase_changed"] == (r["bilateral"]["phase"] != r["unilateral"]["phase"]));
      if (list == &contact["column"]) changed += r["phase_changed"].get<bool>();
    }
  }
  CHECK(contact["column_phase_changes"] == changed);
  // fig9's 1 cm sine against a static compression of 0.98 mm: its tyre leaves the road.
  CHECK(contact["cases"][0]["unilateral"]["airborne_time_mean"].get<double>() > 0.05);
  const json& last = contact["column"][2];
  REQUIRE(last["damping_kg_s"] == 1e5);
  CHECK(last["unilateral"]["growth_ratio"] == contact["cases"][1]["unilateral"]["growth_ratio"]);
  CHECK(last["bilateral"]["growth_ratio"] == contact["cases"][1]["bilateral"]["growth_ratio"]);
  const json contact_data = json::parse(slurp(dir / "data" / "contact.json"));
  CHECK(contact_data["cases"][0]["unilateral"]["lifted_fraction"].size() == 13);
  CHECK(contact_data["column"][0]["bilateral"]["t_s"].size() == 13);
  CHECK(summary["timings"].contains("contact"));
  CHECK(html.find("<h3 id=\"contact\">Tyres that leave the road</h3>") != std::string::npos);
  CHECK(html.find("<strong>Tyres that leave the road.</strong>") != std::string::npos);
  CHECK(fs::exists(dir / "figures" / "fig23_contact.png"));

  const json& sens = summary["sensitivity"];
  REQUIRE(sens.is_object());
  REQUIRE(sens["cells"].size() == 2 * 3 * 2 * 2);
  int matched = 0;
  for (const json& c : sens["cells"]) {
    INFO(c.dump());
    REQUIRE(c["status"] == "ok");
    if (c["initial_amplitude_m"] != 0.01 || c["duration_s"] != 600.0) continue;
    // At the paper's amplitude and the report's road time, the run is the readings' own.
    for (const json& r : summary["softness_readings"]) {
      if (r["name"] != c["name"] || r["softness_argument"] != c["softness_argument"]) continue;
      CHECK(r["growth_ratio"] == c["growth_ratio"]);
      CHECK(r["phase"] == c["phase"]);
      ++matched;
    }
  }
  CHECK(matched == 4);
  CHECK(html.find("<h3 id=\"sensitivity\">Sensitivity</h3>") != std::string::npos);
  CHECK(html.find("<th>T = 5 min</th><th>T = 10 min</th>") != std::string::npos);
  CHECK(html.find("<strong>Sensitivity to the initial amplitude and the road time.</strong> The "
                  "paper&apos;s two outcomes hold in ") != std::string::npos);
}

static void check_mixed_traffic(const fs::path& dir) {
  const json summary = json::parse(slurp(dir / "summary.json"));
  const json& t = summary["mixed_traffic"];
  CHECK(t["heavy"]["pressure_Pa"].get<double>() == Approx(1600 * 9.80665 / 0.22));
  CHECK(t["fitted_max_pressure_Pa"].get<double>() == Approx(6.4 * 9.80665 / (M_PI * 0.03 * 0.03)));
  CHECK(t["paper_extrapolation_factor"].get<double>() == Approx(2.7612).epsilon(1e-4));
  // 3.21 times: beyond the paper's, not beyond the 10 times the page would put in words.
  CHECK(t["outside_fit_factor"].get<double>() == Approx(3.2130).epsilon(1e-4));
  CHECK(t["far_extrapolation"] == false);
  CHECK(t["far_extrapolation_limit"] == 10.0);
  REQUIRE(t["methods"].size() == 2);
  const std::string html = slurp(dir / "index.html");
  CHECK(html.find("the data do not support") == std::string::npos);
  CHECK(html.find("3.21 times the largest fitted load: its law is an extrapolation") !=
        std::string::npos);
  for (const json& m : t["methods"]) {
    INFO(m["method"]);
    REQUIRE(m["status"] == "ok");
    CHECK(m["extrapolated"] == true);
    CHECK(m["outside_fit_factor"].get<double>() == Approx(3.2130).epsilon(1e-4));
    CHECK(m["heavy_law"]["gamma_a"] != m["vehicle_law"]["gamma_a"]);
    // No van: the report's own quasi-static run of the case with that fit's law, bit for bit.
    const json& fig9 = m["cases"][0];
    REQUIRE(fig9["case"] == "fig9");
    const json& none = fig9["runs"][0];
    REQUIRE(none["share"] == 0.0);
    bool found = false;
    for (const json& c : summary["cases"]) {
      if (c["name"] == "fig9" && c["softness"] == "fit: " + m["method"].get<std::string>()) {
        CHECK(none["growth_ratio"] == c["growth_ratio"]);
        found = true;
      }
    }
    CHECK(found);
    CHECK(fig9["runs"][1]["growth_ratio"] != none["growth_ratio"]);  // half the time a van
  }
  CHECK(fs::exists(dir / "figures" / "fig18_mixed_traffic.png"));
  // The onset figures come after every other numbered one: none of those is renumbered.
  CHECK(fs::exists(dir / "figures" / "fig19_onset_height.png"));
  CHECK(fs::exists(dir / "figures" / "fig20_onset_settlement.png"));
  CHECK(fs::exists(dir / "figures" / "fig21_onset_rough_road.png"));
}

static void check_uncertainty(const fs::path& dir) {
  const json u = json::parse(slurp(dir / "data" / "phase_uncertainty.json"));
  CHECK(u["source"] == "covariance");
  const int n = u["samples"].get<int>();
  CHECK(n == 6);  // tests/reduced_report.h
  REQUIRE(u["methods"].size() == 2);
  const std::string html = slurp(dir / "index.html");
  const json summary = json::parse(slurp(dir / "summary.json"));
  for (const json& m : u["methods"]) {
    INFO(m["method"]);
    REQUIRE(m["status"] == "ok");
    REQUIRE(m["cells"].size() == 9);  // points = 3 per axis
    for (const json& cell : m["cells"]) {
      const int ran = n - cell["failed"].get<int>();
      int total = 0;
      for (const char* phase : {"corrugated", "flattened", "marginal"}) {
        const json& p = cell["phases"][phase];
        const int k = p["count"].get<int>();
        total += k;
        if (ran == 0) continue;
        const double prob = static_cast<double>(k) / ran;
        CHECK(p["p"].get<double>() == Approx(prob).epsilon(1e-15));
        CHECK(p["se"].get<double>() == Approx(std::sqrt(prob * (1 - prob) / ran)).margin(1e-15));
      }
      CHECK(total == ran);
    }
    const json& fig9 = m["cases"][0];
    CHECK(fig9["case"] == "fig9");
    const std::string sentence =
        "is corrugated in " + std::to_string(fig9["phases"]["corrugated"]["count"].get<int>()) +
        ", flattened in " + std::to_string(fig9["phases"]["flattened"]["count"].get<int>());
    CHECK(html.find(sentence) != std::string::npos);
    CHECK(fs::exists(dir / "figures" /
                     ("fig08" + std::string(m["method"] == "paper" ? "e" : "f") + "_uncertainty_" +
                      m["method"].get<std::string>() + ".png")));
  }
  CHECK(summary["uncertainty"]["methods"][0].contains("uncertain_cells"));
  CHECK_FALSE(summary["uncertainty"]["methods"][0].contains("cells"));
  const std::string csv = slurp(dir / "data" / "phase_uncertainty.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 9);
}

static void check_wavelength_selection(const fs::path& dir) {
  const json summary = json::parse(slurp(dir / "summary.json"));
  const json& w = summary["wavelength_selection"];
  REQUIRE(w.is_object());
  CHECK(w["road_length_m"] == 5.0);
  CHECK(w["iso_class"] == "D");
  CHECK(w["gd_n0_m3"].get<double>() == Approx(1024e-6));
  // The roughness scan: 6 levels at 8, 10 and 12 m/s in both readings, each ran or refused.
  const json& scan = summary["roughness_scan"];
  REQUIRE(scan["runs"].size() == 36);
  for (const json& r : scan["runs"]) {
    INFO(r.dump());
    CHECK((r["status"] == "ok" || r["status"] == "refused"));
    if (r["status"] == "ok") CHECK(r["rms_ratio"].get<double>() > 0);
  }
  REQUIRE(w["speeds"].size() == 2);
  const std::string html = slurp(dir / "index.html");
  CHECK(html.find("<h2 id=\"wavelength\">3. Wavelength selection</h2>") != std::string::npos);
  CHECK(html.find("4. Checks of the numerics") != std::string::npos);
  for (const json& r : w["speeds"]) {
    INFO(r.dump());
    CHECK(r["status"] == "ok");
    // The dominant wavelength lies in the band (0.333 .. 2.5 m), and rms(T)/rms(0) is the
    // ratio of the two rms heights.
    const double l = r["selected_wavelength_m"].get<double>();
    CHECK(l >= 1 / 3.0);
    CHECK(l <= 2.5);
    CHECK(r["rms_ratio"].get<double>() ==
          Approx(r["rms_m"][1].get<double>() / r["rms_m"][0].get<double>()).epsilon(1e-12));
    // lambda* = 2 pi v / (k* w0): proportional to speed.
    CHECK(r["lambda_star_m"].get<double>() / r["speed_m_s"].get<double>() ==
          Approx(w["at_speed"]["lambda_star_m"].get<double>() / 10.0).epsilon(1e-9));
    // Its row in the page's table.
    char speed[32];
    std::snprintf(speed, sizeof speed, "<tr><td>%g</td>", r["speed_m_s"].get<double>());
    CHECK(html.find(speed) != std::string::npos);
  }
  for (const char* f :
       {"wavelength_space_time", "wavelength_spectra", "wavelength_speed", "roughness_scan"}) {
    INFO(f);
    bool found = false;
    for (const json& fig : summary["figures"])
      found = found || fig["file"].get<std::string>().find(f) != std::string::npos;
    CHECK(found);
  }
}

static void check_files(const fs::path& dir) {
  for (const char* f :
       {"index.html", "summary.json", "data/fit.json", "data/phase.csv", "data/phase.json",
        "data/cases/fig9.json", "data/cases/fig10.json", "data/config.toml"}) {
    INFO(f);
    CHECK(fs::is_regular_file(dir / f));
  }
  CHECK(fs::is_directory(dir / "figures"));
  // Nothing is left over from staging beside it.
  for (const auto& e : fs::directory_iterator(dir.parent_path())) {
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  }
}

static void check_images(const fs::path& dir) {
  const std::string html = slurp(dir / "index.html");
  const json summary = json::parse(slurp(dir / "summary.json"));
  const auto sources = image_sources(html);
  REQUIRE(sources.size() >= 11);
  std::set<std::string> listed;
  for (const auto& f : summary["figures"]) listed.insert(f["file"].get<std::string>());
  for (const std::string& src : sources) {
    INFO(src);
    CHECK(fs::is_regular_file(dir / src));
    CHECK(listed.count(src) == 1);
  }
  for (const auto& f : summary["figures"]) {
    const washboard::render::Image image =
        washboard::render::read_png((dir / f["file"].get<std::string>()).string());
    CHECK(image.pixel_sha256() == f["pixel_sha256"].get<std::string>());
    CHECK(image.width == f["width"].get<int>());
    CHECK(image.height == f["height"].get<int>());
    CHECK_FALSE(f["caption"].get<std::string>().empty());
  }
  // Alt text on every figure; no external resources.
  CHECK(std::regex_search(html, std::regex("<img src=\"[^\"]+\" alt=\"[^\"]+\"")));
  CHECK_FALSE(std::regex_search(html, std::regex("(src|href)=\"(https?:)?//")));
}

TEST_CASE("report: no legend or text label of any figure covers a data mark or another label",
          "[report][e2e]") {
  const json summary = json::parse(slurp(shared_report() / "summary.json"));
  REQUIRE(summary["figures"].size() >= 15);
  for (const auto& f : summary["figures"]) {
    INFO(f["file"].get<std::string>() << ":\n" << f["layout_overlaps"].dump(1));
    REQUIRE(f["layout_overlaps"].is_array());
    CHECK(f["layout_overlaps"].empty());
  }
}

TEST_CASE(
    "report: every finding leads with its result in one sentence of at most 40 words, "
    "its numbers in a list",
    "[report][e2e]") {
  using washboard::testing::first_sentence;
  using washboard::testing::word_count;
  const std::string html = slurp(shared_report() / "index.html");
  const std::string open = "<p class=\"finding\"><strong>";
  int findings = 0;
  for (auto at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const auto head_end = html.find("</strong>", at);
    const auto end = html.find("</p>", at);
    REQUIRE(head_end < end);
    std::string heading = html.substr(at + open.size(), head_end - at - open.size());
    if (!heading.empty() && heading.back() == '.') heading.pop_back();
    // The text without its tags (the measured times' span).
    const std::string text = std::regex_replace(html.substr(head_end + 9, end - head_end - 9),
                                                std::regex("<[^>]*>"), "");
    const std::string lead = first_sentence(text);
    INFO(heading << ": " << lead);
    ++findings;
    CHECK(word_count(lead) >= 5);
    CHECK(word_count(lead) <= washboard::testing::kFirstSentenceWords);
    CHECK(word_count(text) <= washboard::testing::kParagraphWords);  // the rest: a list
  }
  CHECK(findings >= 8);
}

static void check_tables(const fs::path& dir) {
  const std::string html = slurp(dir / "index.html");
  const json fit = json::parse(slurp(dir / "data/fit.json"));
  const json& paper = fit["methods"]["paper"];
  int checked = 0;
  for (const auto& load : paper["loads"]) {
    for (const char* p : {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"}) {
      const json& e = load[p];
      if (!e["value"].is_number() || !e["sigma"].is_number()) continue;
      // Two significant digits of sigma, the value to the same place (the page's rule).
      const std::string cell =
          washboard::report::with_uncertainty(e["value"].get<double>(), e["sigma"].get<double>());
      INFO(load["mass_kg"] << " " << p << ": " << cell);
      CHECK(html.find("<td>" + cell + "</td>") != std::string::npos);
      ++checked;
    }
  }
  CHECK(checked >= 20);
  for (const auto& [name, method] : fit["methods"].items()) {
    for (const char* p : {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"}) {
      const json& e = method["vehicle"][p];
      if (!e["value"].is_number()) continue;
      INFO(name << " vehicle " << p);
      const auto rounded = washboard::report::round_to_uncertainty(
          e["value"].get<double>(), e["sigma"].is_number() ? e["sigma"].get<double>() : 0.0);
      CHECK(html.find("<td>" + rounded.value + "</td>") != std::string::npos);
    }
  }
  // And summary.json's vehicle table is fit.json's.
  const json summary = json::parse(slurp(dir / "summary.json"));
  CHECK(summary["vehicle"]["methods"]["paper"]["beta"]["value"] ==
        paper["vehicle"]["beta"]["value"]);
  CHECK(summary["config_sha256"].get<std::string>().size() == 64);
  CHECK(summary["built_utc"] == "2023-11-14T22:13:20Z");
}

TEST_CASE("report: the same inputs give the same files but for measured times", "[report][e2e]") {
  const fs::path& first = shared_report();
  const fs::path root = fresh_dir("report-repro");
  const auto r = run_washboard(
      "report --no-cache --out " + (root / "report").string() + reduced(root / "cache"),
      "SOURCE_DATE_EPOCH=1700000000");
  REQUIRE(r.status == 0);
  std::size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(first)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), first);
    INFO(rel.string());
    REQUIRE(fs::exists(root / "report" / rel));
    const std::string a = slurp(e.path()), b = slurp(root / "report" / rel);
    if (rel.extension() == ".json") {
      CHECK(without_timings(json::parse(a)) == without_timings(json::parse(b)));
    } else if (rel.extension() == ".html") {
      CHECK(without_volatile(a) == without_volatile(b));
    } else if (rel == ".washboard-report") {
      // The marker's checksums: equal but for the files that hold measured times.
      auto stable = [](const std::string& marker) {
        std::string out;
        std::istringstream lines(marker);
        for (std::string line; std::getline(lines, line);) {
          const bool volatile_file =
              line.size() > 5 && (line.ends_with(".json") || line.ends_with(".html"));
          out += (volatile_file ? line.substr(line.rfind(' ')) : line) + "\n";
        }
        return out;
      };
      CHECK(stable(a) == stable(b));
    } else {
      CHECK(a == b);  // PNG, CSV, TOML: byte for byte
    }
    ++compared;
  }
  CHECK(compared >= 18);
}

TEST_CASE("report: --single-file embeds every figure", "[report][e2e]") {
  const fs::path root = fresh_dir("report-single");
  const auto r = run_washboard("report --single-file --out " + (root / "report").string() +
                               reduced(root / "cache"));
  REQUIRE(r.status == 0);
  const std::string html = slurp(root / "report" / "index.html");
  const auto sources = image_sources(html);
  REQUIRE(sources.size() >= 11);
  for (const auto& src : sources) CHECK(src.rfind("data:image/png;base64,", 0) == 0);
}

TEST_CASE("report: failures leave the previous report untouched and say what happened",
          "[report][e2e]") {
  const fs::path root = fresh_dir("report-fail");
  const fs::path out = root / "report";
  const auto good =
      run_washboard("report --out " + out.string() +
                    reduced(fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "report-e2e" / "cache"));
  REQUIRE(good.status == 0);
  const std::string before = slurp(out / "index.html");
  auto expect_failure = [&](const std::string& extra, int status, const std::string& fragment) {
    const auto r = run_washboard("report --out " + out.string() + reduced(root / "cache") + extra);
    INFO(extra << " -> " << r.err);
    CHECK(r.status == status);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.rfind("washboard: error: ", 0) == 0);
    CHECK(r.err.find(fragment) != std::string::npos);
    CHECK(slurp(out / "index.html") == before);
    for (const auto& e : fs::directory_iterator(root)) {
      CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    }
  };
  // A bad configuration: refused before any work.
  expect_failure(" --set solver.cells=2", 2, "solver.cells must be >= 8");
  // A solver blow-up inside the report.
  expect_failure(" --set solver.method='\"heun-central\"'", 1, "heun-central scheme went unstable");
  // A fit that cannot be made: too few loads left once the lightest are excluded.
  expect_failure(" --set 'fit.exclude_masses_kg=[0.4, 0.8, 1.6]'", 2, "load");
  // Data that are not there.
  expect_failure(" --set fit.data='\"/nonexistent/data.csv\"'", 2, "/nonexistent/data.csv");
}

namespace {

using washboard::testing::runaway_csv;

// Every case and check entry of summary.json says "ok", or "failed" with a message.
int failed_entries(const json& summary) {
  int failed = 0;
  auto check = [&](const json& entry) {
    INFO(entry.dump());
    REQUIRE(entry.contains("status"));
    if (entry["status"] == "failed") {
      ++failed;
      CHECK(entry["message"].is_string());
      CHECK_FALSE(entry["message"].get<std::string>().empty());
    } else {
      CHECK(entry["status"] == "ok");
    }
  };
  for (const auto& c : summary["cases"]) check(c);
  for (const auto& c : summary["linear_theory"]) check(c);
  check(summary["heun_central"]);
  for (const auto& [name, m] : summary["vehicle"]["methods"].items()) check(m);
  return failed;
}

}  // namespace

TEST_CASE("report: a side run that fails is recorded and the report still written",
          "[report][e2e]") {
  const fs::path root = fresh_dir("report-side-failure");
  // A 2 t car: the fitted laws, extrapolated to twice the pressure, make the quasi-static
  // re-run of a case unstable. The configured cases (Table 1, maccormack) run. Without the
  // sampled laws and the traffic example: their runs under such laws fail too, each only
  // once its step has collapsed (seconds apiece, minutes under the sanitizers), and the
  // recording of a failure is the same.
  const auto r =
      run_washboard("report --out " + (root / "report").string() + reduced(root / "cache") +
                    " --set vehicle.mass_kg=2000 --set fit.monte_carlo_realisations=1"
                    " --set uncertainty.enabled=false --set mixed_traffic.enabled=false");
  INFO(r.err);
  // Written, and exit 1 all the same: an unattended run must not pass a failure as success.
  REQUIRE(r.status == 1);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("report: written, but ") != std::string::npos);
  CHECK(r.err.find("quasi-static scheme went unstable") != std::string::npos);
  CHECK(r.out == (root / "report").string() + "\n");
  const json summary = json::parse(slurp(root / "report" / "summary.json"));
  CHECK(failed_entries(summary) > 0);
  for (const auto& c : summary["cases"]) {
    if (c["softness"] == "Table 1") CHECK(c["status"] == "ok");
    if (c["status"] == "failed") {
      CHECK(c["phase"].is_null());
      CHECK(c["growth_ratio"].is_null());
      CHECK(c["message"].get<std::string>().find("unstable") != std::string::npos);
    }
  }
  const std::string html = slurp(root / "report" / "index.html");
  CHECK(html.find("Runs and checks that failed") != std::string::npos);
  CHECK(html.find("<td>failed: quasi-static scheme went unstable") != std::string::npos);
  CHECK(html.find("re-fits of 1 noise realisation of") != std::string::npos);
}

TEST_CASE("report: its own stages that fail are exit 1 with the one line, the report written",
          "[report][e2e]") {
  const fs::path root = fresh_dir("report-stage-failures");
  struct Failing {
    std::string what, args, said;
  };
  for (const Failing& f :
       {Failing{"sampled laws from refits the fit did not make",
                " --set fit.monte_carlo_realisations=0 --set 'uncertainty={samples=6, "
                "points=3, source=\"monte-carlo\"}' --set mixed_traffic.enabled=false",
                "uncertainty (paper): method paper has 0 Monte-Carlo refits"},
        Failing{"a heavy class whose runs fail",
                " --set uncertainty.enabled=false --set 'mixed_traffic={shares=[0.0, 0.5], "
                "mass_kg=20000, contact_area_m2=0.01}'",
                "mixed traffic (paper) on case \"fig9\" at a share of 0.5: "}}) {
    INFO(f.what);
    const fs::path out = root / "report";
    fs::remove_all(out);
    const auto r = run_washboard("report --out " + out.string() + reduced(root / "cache") + f.args);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(out.string() + ": written, but ") != std::string::npos);
    CHECK(r.err.find(f.said) != std::string::npos);
    CHECK(fs::is_regular_file(out / "summary.json"));
  }
  // The last, 20 t on 0.01 m^2 (19.6 MPa, some 880 times the largest fitted load): a law the
  // data do not support, said in the finding and the section, not only in summary.json.
  const json t = json::parse(slurp(root / "report" / "summary.json"))["mixed_traffic"];
  CHECK(t["far_extrapolation"] == true);
  CHECK(t["outside_fit_factor"].get<double>() > 800);
  CHECK(t["outside_fit_factor"].get<double>() < 1000);
  const std::string html = slurp(root / "report" / "index.html");
  std::size_t said = 0;
  for (std::size_t at = html.find("an extrapolation the data do not support");
       at != std::string::npos; at = html.find("an extrapolation the data do not support", at + 1))
    ++said;
  CHECK(said == 2);  // the finding and the mixed-traffic section
}

TEST_CASE("report: a fit method that fails is recorded unless the softness law comes from it",
          "[report][e2e]") {
  const fs::path root = fresh_dir("report-fit-failure");
  std::ofstream(root / "runaway.csv") << runaway_csv();
  const std::string data = " --set fit.data='\"" + (root / "runaway.csv").string() + "\"'";
  const auto r =
      run_washboard("report --out " + (root / "report").string() + reduced(root / "cache") + data);
  INFO(r.err);
  REQUIRE(r.status == 1);  // written, but a method of its own failed
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find(": written, but ") != std::string::npos);
  CHECK(r.err.find("fit method global-ode: did not converge") != std::string::npos);
  const json summary = json::parse(slurp(root / "report" / "summary.json"));
  CHECK(failed_entries(summary) > 0);
  const json& global = summary["vehicle"]["methods"]["global-ode"];
  CHECK(global["status"] == "failed");
  CHECK(global["message"].get<std::string>().find("did not converge") != std::string::npos);
  const json fit = json::parse(slurp(root / "report" / "data" / "fit.json"));
  CHECK(fit["methods"]["global-ode"]["failure"].is_string());
  CHECK(slurp(root / "report" / "index.html").find("failed: did not converge") !=
        std::string::npos);

  // With softness.source = "fit" from that method, the report depends on it: exit 1.
  const fs::path previous = root / "report" / "index.html";
  const std::string before = slurp(previous);
  // A copy beside the report: an input inside the output directory is refused (exit 2).
  fs::copy_file(root / "report" / "data" / "fit.json", root / "fit.json");
  const auto fitted =
      run_washboard("report --out " + (root / "report").string() + reduced(root / "cache") + data +
                    " --set softness.source='\"fit\"' --set softness.fit_method='\"global-ode\"'"
                    " --set softness.fit_file='\"" +
                    (root / "fit.json").string() + "\"'");
  CHECK(fitted.status == 1);
  CHECK(count_lines(fitted.err) == 1);
  CHECK(fitted.err.find("fit method global-ode (softness.fit_method): did not converge") !=
        std::string::npos);
  CHECK(slurp(previous) == before);
}

namespace {

const char* const kChromium = "/usr/bin/chromium";

// Flags for a headless Chromium on a machine without network or display.
std::string chromium(const fs::path& profile) {
  return std::string(kChromium) +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --user-data-dir=" +
         profile.string();
}

// Loads the probe page `probe` (which sets data-result on its body), removes it, and returns
// that attribute from the DOM Chromium dumps to `dom`; "no result" if none.
std::string probe_result(const fs::path& probe, const fs::path& dom, const fs::path& profile) {
  std::system((chromium(profile) +
               " --allow-file-access-from-files --virtual-time-budget=10000 --dump-dom file://" +
               probe.string() + " >" + dom.string() + " 2>/dev/null")
                  .c_str());
  fs::remove(probe);
  const std::string text = slurp(dom);
  const auto at = text.find("data-result=\"");
  if (at == std::string::npos) return "no result";
  const auto begin = at + 13;
  return text.substr(begin, text.find('"', begin) - begin);
}

// Loads `page` in an iframe of a probe page and reports how many of its images decoded.
std::string probe_images(const fs::path& page, const fs::path& work) {
  const fs::path probe = page.parent_path() / "probe.html";
  std::ofstream(probe)
      << "<!DOCTYPE html><html><body><iframe id=\"r\" src=\"" << page.filename().string()
      << "\" style=\"width:1200px;height:900px\"></iframe><script>"
         "document.getElementById('r').addEventListener('load', function () {"
         "  var imgs = Array.prototype.slice.call(this.contentDocument.images);"
         "  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });"
         "  document.body.setAttribute('data-result', 'images=' + imgs.length + ' broken=' + "
         "bad.length);"
         "});</script></body></html>";
  return probe_result(probe, work / "dom.html", work / "profile-probe");
}

// Loads `page` in an iframe `width` px wide and reports what does not fit: the page wider
// than the frame, a figure reaching past it, a table wider than its box where that box does
// not scroll, a scrolling box past the page; and, when `tables_fit`, a table that needs its
// box's scroll bar. "fits (N images, M tables)" when all is well.
std::string probe_layout(const fs::path& page, const fs::path& work, int width, bool tables_fit) {
  const fs::path probe = page.parent_path() / "layout-probe.html";
  std::ofstream(probe)
      << "<!DOCTYPE html><html><body style=\"margin:0\"><iframe id=\"r\" src=\""
      << page.filename().string() << "\" style=\"border:0;width:" << width
      << "px;height:844px\"></iframe><script>"
         "document.getElementById('r').addEventListener('load', function () {"
         "  var d = this.contentDocument, w = d.documentElement.clientWidth, out = [];"
         "  if (d.documentElement.scrollWidth > w) out.push('page ' + "
         "d.documentElement.scrollWidth + ' > ' + w);"
         "  var imgs = d.images, tables = d.querySelectorAll('table');"
         "  for (var i = 0; i < imgs.length; ++i) { var r = imgs[i].getBoundingClientRect();"
         "    if (r.right > w + 0.5 || r.left < -0.5) out.push('figure ' + "
         "imgs[i].getAttribute('src').slice(0, 60) + ' ' + r.left + '..' + r.right); }"
         "  for (var k = 0; k < tables.length; ++k) { var t = tables[k], p = t.parentElement;"
         "    var o = getComputedStyle(p).overflowX, scrolls = o == 'auto' || o == 'scroll';"
         "    if (!scrolls && t.getBoundingClientRect().right > w + 0.5) out.push('table ' + k + "
         "' cut');"
         "    if (scrolls && p.getBoundingClientRect().right > w + 0.5) out.push('table box ' + k "
         "+ ' past the page');"
         "    if ("
      << (tables_fit ? "true" : "false")
      << " && t.scrollWidth > p.clientWidth) "
         "out.push('table ' + k + ' scrolls: ' + t.scrollWidth + ' > ' + p.clientWidth); }"
         "  document.body.setAttribute('data-result', out.length ? out.join('; ') : "
         "'fits (' + imgs.length + ' images, ' + tables.length + ' tables)');"
         "});</script></body></html>";
  return probe_result(probe, work / ("layout-" + std::to_string(width) + ".html"),
                      work / "profile-layout");
}

struct Browsed {
  std::string log, dom;  // Chromium's stderr (console messages among them) and the page's DOM
};

// Loads `page` with its console messages logged to stderr.
Browsed browse_logged(const fs::path& page, const fs::path& work, const std::string& name) {
  const fs::path log = work / (name + "-console.txt"), dom = work / (name + "-dom.html");
  std::system((chromium(work / ("profile-" + name)) +
               " --enable-logging=stderr --v=0 --virtual-time-budget=5000 --dump-dom file://" +
               page.string() + " >" + dom.string() + " 2>" + log.string())
                  .c_str());
  return {slurp(log), slurp(dom)};
}

std::string title_of(const std::string& html) {
  const auto begin = html.find("<title>"), end = html.find("</title>");
  return begin == std::string::npos || end == std::string::npos ? ""
                                                                : html.substr(begin, end - begin);
}

}  // namespace

TEST_CASE("report: headless Chromium decodes every image, logs no console message, and shoots it",
          "[report][e2e][browser][slow]") {
  if (!fs::exists(kChromium)) {
    WASHBOARD_SKIP("no " << kChromium << " (scripts/setup.sh test installs Debian's chromium)");
  }
  const fs::path& dir = shared_report();
  const fs::path work = fresh_dir("report-browser");
  const std::size_t expected = image_sources(slurp(dir / "index.html")).size();
  CHECK(probe_images(dir / "index.html", work) ==
        "images=" + std::to_string(expected) + " broken=0");

  // The probe can fail: a page with a missing figure is caught.
  const fs::path broken = dir / "broken-copy.html";
  std::string html = slurp(dir / "index.html");
  const auto png = html.find(".png\"");
  REQUIRE(png != std::string::npos);
  html.replace(png, 4, ".gone.png");
  std::ofstream(broken) << html;
  CHECK(probe_images(broken, work) == "images=" + std::to_string(expected) + " broken=1");
  fs::remove(broken);

  // "No console message" means something only if Chromium logs them: a page that logs one
  // line must show it, so that a Chromium that writes no log (a flag it ignores, a crash)
  // fails here instead of passing for want of messages.
  {
    const fs::path control = work / "console-probe.html";
    std::ofstream(control) << "<!DOCTYPE html><html><body><script>"
                              "console.log('washboard-console-probe');</script></body></html>";
    const Browsed probe = browse_logged(control, work, "log-probe");
    INFO("Chromium's log of a page that logs one line:\n" << probe.log);
    CHECK(probe.log.find(":CONSOLE") != std::string::npos);
    CHECK(probe.log.find("washboard-console-probe") != std::string::npos);
  }
  {
    const Browsed page = browse_logged(dir / "index.html", work, "log");
    INFO("Chromium's log of the report:\n" << page.log);
    const std::string title = title_of(slurp(dir / "index.html"));
    REQUIRE_FALSE(title.empty());
    CHECK(page.dom.find(title) != std::string::npos);  // it loaded the report
    CHECK(page.log.find(":CONSOLE") == std::string::npos);
  }

  // Kept as test artifacts: tests/output/report-browser/screenshot-{desktop,phone}.png, for
  // a person to look at (a desktop width and a phone's 390 px).
  for (const auto& [name, width, height] :
       {std::tuple{"desktop", 1280, 2400}, std::tuple{"phone", 390, 844}}) {
    INFO(name);
    const fs::path shot = work / (std::string("screenshot-") + name + ".png");
    std::system((chromium(work / "profile-shot") +
                 " --hide-scrollbars --window-size=" + std::to_string(width) + "," +
                 std::to_string(height) + " --screenshot=" + shot.string() + " file://" +
                 (dir / "index.html").string() + " >/dev/null 2>&1")
                    .c_str());
    REQUIRE(fs::exists(shot));
    const washboard::render::Image image = washboard::render::read_png(shot.string());
    CHECK(image.width == width);
    CHECK(image.height == height);
  }
  // Nothing overflows the page, at either width; at the desktop's every table fits unscrolled.
  const std::string desktop = probe_layout(dir / "index.html", work, 1280, true);
  const std::string phone = probe_layout(dir / "index.html", work, 390, false);
  INFO(desktop << "\n" << phone);
  CHECK(desktop.rfind("fits (" + std::to_string(expected) + " images", 0) == 0);
  CHECK(phone.rfind("fits (" + std::to_string(expected) + " images", 0) == 0);
  // The probe can fail: a figure wider than the phone's page is caught.
  const fs::path wide = dir / "wide-copy.html";
  std::string html_wide = slurp(dir / "index.html");
  const auto head = html_wide.find("</head>");
  REQUIRE(head != std::string::npos);
  html_wide.insert(head, "<style>figure img { width: 1200px; }</style>");
  std::ofstream(wide) << html_wide;
  CHECK(probe_layout(wide, work, 390, false).find("figure ") != std::string::npos);
  fs::remove(wide);
}
