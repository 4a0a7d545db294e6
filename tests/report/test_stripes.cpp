// The stripes' test and the sensitivity runs (docs/model.md §3.3, §3.4): the analysis and
// the findings are pure functions of the facts, so each test builds a map or a set of runs,
// changes one label, and checks that what is said changes with it.
#include "catch.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include "pipeline/stripes.h"
#include "report/facts.h"
#include "report/findings.h"
#include "report/stripes.h"

namespace wr = washboard::report;
namespace sim = washboard::sim;
using sim::Phase;

namespace {

constexpr double kStep = 0.03;

// A map at v, omega0 whose row at lambda has flattened(lambda / lambda_r) of its 2 cells
// flattened, the rest corrugated.
wr::StripeMap stripe_map(double v, double omega0, const std::function<int(double)>& flattened) {
  wr::StripeMap m;
  m.speed_m_s = v;
  m.omega0_rad_s = omega0;
  m.resonance_m = 2 * M_PI * v / omega0;
  m.wavelengths_m = washboard::app::stripe_wavelengths(m.resonance_m, kStep, 3);
  m.dampings_kg_s = {5e3, 1e4};
  for (double l : m.wavelengths_m) {
    const int f = flattened(l / m.resonance_m);
    for (int j = 0; j < 2; ++j) m.labels.push_back(j < f ? Phase::kFlattened : Phase::kCorrugated);
  }
  return m;
}

// As the default report's runs: every cell flattened below 1.02 lambda_r, a stripe of two
// rows less than a grid step above 2 lambda_r (its lower row the more flattened), one of one
// row less than a step above 3 lambda_r.
int measured_like(double x) {
  if (x < 1.02) return 2;
  if (x > 2.0 && x < 2.06) return 2;
  if (x >= 2.06 && x < 2.122) return 1;
  if (x > 3.0 && x < 3.09) return 1;
  return 0;
}

// Sets the flattened cells of one row.
void set_row(wr::StripeMap& m, std::size_t row, int flattened) {
  for (int j = 0; j < 2; ++j)
    m.labels[row * 2 + j] = j < flattened ? Phase::kFlattened : Phase::kCorrugated;
}

wr::Stripes stripes(const std::function<int(double)>& flattened) {
  wr::Stripes s;
  s.ran = true;
  s.step = kStep;
  s.harmonics = 3;
  for (double v : {8.0, 10.0, 12.0}) {
    for (double omega0 : {80.0, 100.0, 125.0}) s.maps.push_back(stripe_map(v, omega0, flattened));
  }
  return s;
}

std::string finding(const wr::Facts& d, const std::string& heading) {
  for (const wr::Finding& f : wr::report_findings(d)) {
    if (f.heading != heading) continue;
    std::string text = f.text;
    for (const std::string& line : f.details) text += " " + line;  // the list after the lead
    return text;
  }
  FAIL("no finding \"" << heading << "\"");
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The words of the finding's first sentence (up to its first ". ").
int lead_words(const std::string& text) {
  std::istringstream words(text.substr(0, text.find(". ")));
  int n = 0;
  for (std::string w; words >> w;) ++n;
  return n;
}

// A 3 x 2 map of one phase, its labels its runs'.
wr::PhaseMap small_map(Phase phase) {
  wr::PhaseMap map;
  map.parameters = {"wavelength_m", "damping_kg_s"};
  map.axis_values = {{0.5, 1.0, 1.5}, {1e4, 1e5}};
  map.spacing = {"linear", "log"};
  for (int i = 0; i < 6; ++i) {
    sim::SweepCell cell;
    cell.phase = phase;
    map.result.cells.push_back(cell);
    map.labels.push_back(phase);
  }
  return map;
}

// What report_findings needs besides the facts under test: the paper's fit method, two maps.
wr::Facts bare_facts() {
  wr::Facts d;
  washboard::fit::MethodResult paper;
  paper.name = washboard::fit::kMethodPaper;
  d.fit.methods = {paper};
  d.sweep_height = small_map(Phase::kCorrugated);
  d.sweep_settlement = small_map(Phase::kMarginal);
  return d;
}

}  // namespace

TEST_CASE("stripes: every map's wavelengths lie on one log grid", "[report][stripes]") {
  const std::vector<double> a = washboard::app::stripe_wavelengths(0.628, 0.03, 3);
  const std::vector<double> b = washboard::app::stripe_wavelengths(0.942, 0.03, 3);
  REQUIRE(a.size() > 40);
  CHECK(a.front() >= 0.8 * 0.628);
  CHECK(a.front() < 0.8 * 0.628 * 1.03);
  CHECK(a.back() <= 3.4 * 0.628);
  CHECK(a.back() > 3.4 * 0.628 / 1.03);
  for (std::size_t i = 1; i < a.size(); ++i) CHECK(a[i] / a[i - 1] == Approx(1.03).epsilon(1e-12));
  // A row of one map is a row of the other, bit for bit, where both reach.
  const double shared = b.front();
  CHECK(std::find(a.begin(), a.end(), shared) != a.end());
}

TEST_CASE("stripes: located above the decaying band, each at its most flattened row",
          "[report][stripes]") {
  const wr::StripeMap m = stripe_map(10, 100, measured_like);
  const std::size_t end = wr::decaying_band_end(m);
  REQUIRE(end > 0);
  CHECK(m.wavelengths_m[end] / m.resonance_m >= 1.02);
  CHECK(m.wavelengths_m[end] / m.resonance_m < 1.02 * 1.03);
  const std::vector<wr::Stripe> found = wr::locate_stripes(m, kStep);
  REQUIRE(found.size() == 2);
  CHECK(found[0].n == 2);
  CHECK(found[0].flattened == 2);
  CHECK(found[0].follows());
  CHECK(wr::stripe_offset(m, found[0]) > 0);
  CHECK(wr::stripe_offset(m, found[0]) < 0.03);
  CHECK(found[0].last > found[0].first);  // the row with one flattened cell is the stripe's too
  CHECK(found[1].n == 3);
  CHECK(found[1].flattened == 1);
  CHECK(found[1].follows());

  // A stripe half-way between two harmonics follows neither.
  const wr::StripeMap astray = stripe_map(10, 100, [](double x) {
    return x < 1.02 ? 2 : x > 2.4 && x < 2.45 ? 2 : 0;
  });
  const std::vector<wr::Stripe> off = wr::locate_stripes(astray, kStep);
  REQUIRE(off.size() == 1);
  CHECK_FALSE(off[0].follows());
  CHECK(std::fabs(off[0].offset_steps) > 5);
}

TEST_CASE("stripes: the row nearest a harmonic is held against the rows beside it",
          "[report][stripes]") {
  wr::StripeMap m = stripe_map(10, 100, [](double x) { return x < 1.02 ? 2 : 0; });
  const wr::HarmonicRow one = wr::harmonic_row(m, 1);
  CHECK(one.in_scan);
  CHECK(one.in_band);
  CHECK_FALSE(one.stands_out());  // the row below is as flattened as it
  const std::size_t near = wr::harmonic_row(m, 2).row;
  CHECK(std::fabs(std::log(m.wavelengths_m[near] / (2 * m.resonance_m))) <= std::log(1.03) / 2);
  // The stripe's most flattened row one above the row nearest 2 lambda_r, as n = 3 on the
  // default map: the harmonic's row does not stand out.
  set_row(m, near, 1);
  set_row(m, near + 1, 2);
  wr::HarmonicRow two = wr::harmonic_row(m, 2);
  CHECK(two.flattened == 1);
  CHECK(two.below == 0);
  CHECK(two.above == 2);
  CHECK_FALSE(two.stands_out());
  set_row(m, near, 2);
  set_row(m, near + 1, 1);
  two = wr::harmonic_row(m, 2);
  CHECK(two.flattened == 2);
  CHECK(two.above == 1);
  CHECK(two.stands_out());
  CHECK_FALSE(two.in_band);
  CHECK_FALSE(wr::harmonic_row(m, 4).in_scan);
}

TEST_CASE("stripes: the finding leads with whether the stripes follow the harmonics",
          "[report][stripes]") {
  wr::Facts d = bare_facts();
  d.stripes = stripes(measured_like);
  std::string text = finding(d, "The flattened stripes, tested");
  CHECK(has(text,
            "The flattened stripes follow λ = n·2πv/ω0: in 9 runs (v = 8–12 m/s, ω0 = "
            "80–125 rad/s) each of the 18 stripes lies within one grid step (3 %) of a "
            "harmonic n ≥ 2."));
  CHECK(lead_words(text) <= 40);
  CHECK(has(text, "always above it"));
  CHECK(has(text, "With 2πv/ω0 from 0.4021 to 0.9425 m, a following stripe's most flattened row"));
  CHECK(has(text, "The harmonic n = 1 is no stripe: below 1.0"));
  int standing = 0;
  for (const wr::StripeMap& m : d.stripes.maps) standing += wr::harmonic_row(m, 2).stands_out();
  CHECK(standing > 0);
  CHECK(
      has(text, "in 0 of 9 runs for n = 1, " + std::to_string(standing) + " of 9 runs for n = 2"));
  CHECK(has(text, "b = 5·10³, 1·10⁴ kg/s"));

  // One run's n = 3 stripe moved to 3.3 lambda_r: that stripe is off, n = 3 is missing there.
  d.stripes.maps[4] = stripe_map(10, 100, [](double x) {
    return x > 3.0 && x < 3.09 ? 0 : x > 3.2 && x < 3.3 ? 1 : measured_like(x);
  });
  text = finding(d, "The flattened stripes, tested");
  CHECK(has(text,
            "The stripes do not all follow λ = n·2πv/ω0: in 9 runs, 17 of 18 stripes lie "
            "within one grid step (3 %) of a harmonic, and 1 of 18 harmonics n ≥ 2 have no "
            "stripe there."));
  CHECK(lead_words(text) <= 40);
  CHECK(has(text, "Off a harmonic: v = 10 m/s, ω0 = 100 rad/s: λ = "));
  CHECK(has(text, "from n = 3"));

  d.stripes.maps[0].outcome = {true, "over the budget"};
  text = finding(d, "The flattened stripes, tested");
  CHECK(has(text, "in the 8 of 9 runs that ran"));
  CHECK(has(text, "v = 8 m/s, ω0 = 80 rad/s: the run failed (over the budget)"));
  CHECK(has(wr::report_failures(d).back(), "the stripes' map at v = 8 m/s, ω0 = 80 rad/s"));
}

TEST_CASE("stripes: a stripe centred on its harmonic stands out, and the finding counts it",
          "[report][stripes]") {
  wr::Facts d = bare_facts();
  d.stripes = stripes([](double x) {
    return x < 1.02 ? 2 : std::fabs(std::log(x / 2)) < std::log(1.03) / 2 ? 2 : 0;
  });
  const std::string text = finding(d, "The flattened stripes, tested");
  // n = 3 has no stripe in any run.
  CHECK(has(text,
            "9 of 9 stripes lie within one grid step (3 %) of a harmonic, and 9 of 18 "
            "harmonics n ≥ 2 have no stripe there."));
  CHECK(has(text, "9 of 9 runs for n = 2"));
  CHECK_FALSE(has(text, "always above it"));
}

namespace {

// The paper's cases in both readings at h0 = 1, 3, 10 mm and T = 0.5, 1, 2 h: the height
// reading as the paper but at 1 mm (marginal), the settlement reading never flattening.
wr::Sensitivity sensitivity() {
  wr::Sensitivity s;
  s.ran = true;
  s.amplitudes_m = {1e-3, 3e-3, 1e-2};
  s.durations_s = {1800, 3600, 7200};
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    for (double h0 : s.amplitudes_m) {
      for (const wr::PaperCase& p : wr::paper_cases()) {
        for (double T : s.durations_s) {
          wr::SensitivityCell c{reading, h0, T, p.name, p.damping_kg_s, p.stated, p.stated, 1, {}};
          const bool fig9 = p.stated == Phase::kCorrugated;
          c.growth_ratio = fig9 ? 1.01 + T / 7200 : 0.01;
          if (reading == sim::SoftnessArgument::kHeight && h0 == 1e-3) c.phase = Phase::kMarginal;
          if (reading == sim::SoftnessArgument::kSettlement && !fig9) {
            c.phase = Phase::kMarginal;
            c.growth_ratio = 1.1;
          }
          s.cells.push_back(c);
        }
      }
    }
  }
  return s;
}

}  // namespace

TEST_CASE("sensitivity: the finding counts where the paper's outcomes hold", "[report][stripes]") {
  wr::Facts d = bare_facts();
  d.sensitivity = sensitivity();
  const std::string heading = "Sensitivity to the initial amplitude and the road time";
  std::string text = finding(d, heading);
  CHECK(has(text,
            "The paper's two outcomes hold in 6 of 9 combinations of initial amplitude h0 "
            "and road time T with the height reading and in 0 of 9 with the settlement "
            "reading."));
  CHECK(lead_words(text) <= 40);
  CHECK(has(text,
            "Height reading: b = 2·10⁴ kg/s corrugated in 6 of 9 (marginal at h0 = 1 mm, "
            "T = 0.5 h, 1 h, 2 h), G(T)/G(0) 1.26 to 2.01"));
  CHECK(has(text,
            "Settlement reading: b = 2·10⁴ kg/s corrugated in 9 of 9, G(T)/G(0) 1.26 to "
            "2.01; b = 1·10⁵ kg/s flattened in 0 of 9 (marginal at h0 = 1 mm, T = 0.5 h, 1 h, "
            "2 h; marginal at h0 = 3 mm"));
  CHECK(has(text, "h0 = 1 mm, 3 mm, 1 cm; T = 0.5 h, 1 h, 2 h"));

  // One more cell off with the height reading: one combination fewer.
  d.sensitivity.cells[2 * 3 * 2 + 4].phase = Phase::kMarginal;  // h0 = 1 cm, fig10, T = 1 h
  text = finding(d, heading);
  CHECK(has(text, "hold in 5 of 9 combinations"));
  CHECK(has(text, "flattened in 5 of 9"));
  CHECK(has(text, "marginal at h0 = 1 cm, T = 1 h"));

  d.sensitivity.cells[6].outcome = {true, "blew up"};  // h0 = 3 mm, fig9, T = 0.5 h
  text = finding(d, heading);
  CHECK(has(text, "hold in 4 of 9 combinations"));
  CHECK(has(text, "corrugated in 5 of 8"));
  CHECK(has(text, "(failed: h0 = 3 mm, T = 0.5 h: blew up)"));
  CHECK(has(wr::report_failures(d).back(), "the sensitivity run of \"fig9\" with the height"));
}

TEST_CASE("stripes: the phase map's harmonic rows are held against the rows beside them",
          "[report][stripes]") {
  wr::Facts d = bare_facts();
  wr::PhaseMap& map = d.sweep_height;
  map.parameters = {"wavelength_m", "damping_kg_s"};
  map.axis_values = {{1.2, 1.25, 1.3}, {1e4, 1e5}};
  map.spacing = {"linear", "log"};
  map.result.cells.resize(6);
  map.labels = {Phase::kFlattened, Phase::kCorrugated, Phase::kFlattened,
                Phase::kFlattened, Phase::kCorrugated, Phase::kCorrugated};
  std::string text = finding(d, "The phase map, checked");
  // 2 pi v / omega0 = 0.628 m: n = 2 at 1.26 m, nearest the row 1.25 m.
  CHECK(has(text,
            "n = 2 (1.26 m; row λ = 1.25 m): 2 of 2 flattened, the rows beside it 1 at 1.2 m "
            "and 0 at 1.3 m; over the whole map 3 of 6 cells are flattened."));
  CHECK_FALSE(has(text, "meets the resonance"));
  map.labels[4] = Phase::kFlattened;
  d.stripes = stripes(measured_like);
  text = finding(d, "The phase map, checked");
  CHECK(has(text, "the rows beside it 1 at 1.2 m and 1 at 1.3 m; over the whole map 4 of 6"));
  CHECK(
      has(text, "(whether the stripes follow the harmonics: \"The flattened stripes, tested\")."));
}
