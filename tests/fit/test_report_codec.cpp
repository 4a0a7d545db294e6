// The FitReport codec (fit/report_codec.h) the report's stage cache keeps fits in: a real fit
// of the built-in data comes back field for field, every double bit for bit (NaN, ±inf, -0,
// a subnormal; a sigma that is absent and one that is a NaN), and bytes that are not an
// encoded report (not MessagePack, MessagePack of something else, truncated, trailing
// bytes) are refused with std::runtime_error, never decoded into a partial report.
#include "catch.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/fit.h"
#include "fit/report_codec.h"
#include "fit/synthetic.h"

namespace wf = washboard::fit;

namespace {

// Every field of a report, one line each, a double as its 64 bits: two reports are the same
// field for field exactly when their lists are equal. Written here, apart from the codec, so
// that a field the codec drops or rounds shows as a difference.
class Fields {
 public:
  std::vector<std::string> lines;

  void add(const std::string& path, double v) {
    char bits[32];
    std::snprintf(bits, sizeof bits, "%016llx",
                  static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(v)));
    lines.push_back(path + " = " + bits);
  }
  void add(const std::string& path, long long v) {
    lines.push_back(path + " = " + std::to_string(v));
  }
  void add(const std::string& path, int v) { add(path, static_cast<long long>(v)); }
  void add(const std::string& path, std::uint64_t v) {
    lines.push_back(path + " = u" + std::to_string(v));
  }
  void add(const std::string& path, bool v) {
    lines.push_back(path + (v ? " = true" : " = false"));
  }
  void add(const std::string& path, const std::string& v) {
    lines.push_back(path + " = '" + v + "' (" + std::to_string(v.size()) + ")");
  }
  void absent(const std::string& path) { lines.push_back(path + " absent"); }

  template <class Sequence>
  void all(const std::string& path, const Sequence& v) {
    lines.push_back(path + " size " + std::to_string(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) add(path + "[" + std::to_string(i) + "]", v[i]);
  }
  void matrix(const std::string& path, const wf::Matrix& m) {
    lines.push_back(path + " rows " + std::to_string(m.size()));
    for (std::size_t i = 0; i < m.size(); ++i) all(path + "[" + std::to_string(i) + "]", m[i]);
  }
  void matrix(const std::string& path, const std::optional<wf::Matrix>& m) {
    if (m) {
      matrix(path, *m);
    } else {
      absent(path);
    }
  }
  void estimate(const std::string& path, const wf::Estimate& e) {
    add(path + ".value", e.value);
    if (e.sigma) {
      add(path + ".sigma", *e.sigma);
    } else {
      absent(path + ".sigma");
    }
  }
  void law(const std::string& path, const washboard::law::SoftnessLaw& l) {
    all(path, l.parameters());
  }
  void statistics(const std::string& p, const wf::FitStatistics& s) {
    add(p + ".status", s.status);
    add(p + ".message", s.message);
    add(p + ".covariance_scaling", s.covariance_scaling);
    add(p + ".points", s.points);
    add(p + ".parameters", s.parameters);
    add(p + ".iterations", s.iterations);
    add(p + ".chi2", s.chi2);
    add(p + ".reduced_chi2", s.reduced_chi2);
    add(p + ".aic", s.aic);
    add(p + ".bic", s.bic);
    all(p + ".parameter_names", s.parameter_names);
    matrix(p + ".correlation", s.correlation);
  }
  void line(const std::string& p, const wf::LineFit& l) {
    add(p + ".slope", l.slope);
    add(p + ".intercept", l.intercept);
    if (l.covariance) {
      all(p + ".covariance", *l.covariance);
    } else {
      absent(p + ".covariance");
    }
    add(p + ".dH_min_mm", l.dH_min_mm);
    add(p + ".dH_max_mm", l.dH_max_mm);
    statistics(p + ".statistics", l.statistics);
  }
  void load(const std::string& p, const wf::LoadResult& l) {
    add(p + ".mass_kg", l.mass_kg);
    add(p + ".pressure_Pa", l.pressure_Pa);
    add(p + ".excluded", l.excluded);
    add(p + ".first_line", l.first_line);
    lines.push_back(p + ".readings size " + std::to_string(l.readings.size()));
    for (std::size_t i = 0; i < l.readings.size(); ++i) {
      const std::string r = p + ".readings[" + std::to_string(i) + "]";
      add(r + ".time_s", l.readings[i].time_s);
      add(r + ".settlement_mm", l.readings[i].settlement_mm);
      add(r + ".line", l.readings[i].line);
    }
    lines.push_back(p + ".points size " + std::to_string(l.points.size()));
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      const std::string q = p + ".points[" + std::to_string(i) + "]";
      const wf::SoftnessPoint& s = l.points[i];
      add(q + ".dH_mid_mm", s.dH_mid_mm);
      add(q + ".c_m_per_Pa_s", s.c_m_per_Pa_s);
      add(q + ".log10_c", s.log10_c);
      add(q + ".interval", s.interval);
      add(q + ".right", s.right);
      add(q + ".left", s.left);
    }
    add(p + ".dropped", l.dropped);
    line(p + ".right", l.right);
    line(p + ".left", l.left);
    all(p + ".model_settlement_mm", l.model_settlement_mm);
    estimate(p + ".alpha", l.alpha);
    estimate(p + ".beta", l.beta);
    estimate(p + ".gamma_a", l.gamma_a);
    estimate(p + ".gamma_b", l.gamma_b);
    estimate(p + ".dHc_mm", l.dHc_mm);
  }
  void method(const std::string& p, const wf::MethodResult& m) {
    add(p + ".name", m.name);
    add(p + ".description", m.description);
    add(p + ".status", m.status);
    add(p + ".failure", m.failure);
    lines.push_back(p + ".loads size " + std::to_string(m.loads.size()));
    for (std::size_t i = 0; i < m.loads.size(); ++i)
      load(p + ".loads[" + std::to_string(i) + "]", m.loads[i]);
    lines.push_back(p + ".plaws size " + std::to_string(m.plaws.size()));
    for (std::size_t i = 0; i < m.plaws.size(); ++i) {
      const std::string q = p + ".plaws[" + std::to_string(i) + "]";
      const wf::PressureLaw& l = m.plaws[i];
      add(q + ".parameter", l.parameter);
      add(q + ".pressure_scale_Pa", l.pressure_scale_Pa);
      all(q + ".coefficients_P", l.coefficients_P);
      all(q + ".coefficients_p", l.coefficients_p);
      matrix(q + ".covariance_P", l.covariance_P);
      matrix(q + ".covariance_p", l.covariance_p);
      all(q + ".masses_kg", l.masses_kg);
      statistics(q + ".statistics", l.statistics);
    }
    add(p + ".vehicle.pressure_Pa", m.vehicle.pressure_Pa);
    estimate(p + ".vehicle.alpha", m.vehicle.alpha);
    estimate(p + ".vehicle.beta", m.vehicle.beta);
    estimate(p + ".vehicle.gamma_a", m.vehicle.gamma_a);
    estimate(p + ".vehicle.gamma_b", m.vehicle.gamma_b);
    estimate(p + ".vehicle.dHc_mm", m.vehicle.dHc_mm);
    matrix(p + ".vehicle.covariance", m.vehicle.covariance);
    statistics(p + ".statistics", m.statistics);
    if (m.monte_carlo) {
      const wf::MonteCarloSummary& mc = *m.monte_carlo;
      add(p + ".mc.realisations", mc.realisations);
      add(p + ".mc.failed", mc.failed);
      add(p + ".mc.seed", mc.seed);
      all(p + ".mc.mean", mc.mean);
      all(p + ".mc.sigma", mc.sigma);
      all(p + ".mc.sigma_robust", mc.sigma_robust);
      lines.push_back(p + ".mc.refits size " + std::to_string(mc.refits.size()));
      for (std::size_t i = 0; i < mc.refits.size(); ++i)
        all(p + ".mc.refits[" + std::to_string(i) + "]", mc.refits[i]);
      add(p + ".mc.wall_s", mc.wall_s);
    } else {
      absent(p + ".mc");
    }
    add(p + ".wall_s", m.wall_s);
  }

  explicit Fields(const wf::FitReport& r) {
    add("source", r.source);
    add("synthetic", r.synthetic);
    lines.push_back("metadata size " + std::to_string(r.metadata.size()));
    for (const auto& [k, v] : r.metadata) add("metadata[" + k + "]", v);
    add("specimen_diameter_m", r.specimen_diameter_m);
    add("specimen_height_m", r.specimen_height_m);
    const wf::FitOptions& o = r.options;
    all("options.exclude_masses_kg", o.exclude_masses_kg);
    add("options.right_points", o.right_points);
    add("options.left_points", o.left_points);
    add("options.vehicle_pressure_Pa", o.vehicle_pressure_Pa);
    add("options.monte_carlo_realisations", o.monte_carlo_realisations);
    add("options.monte_carlo_seed", o.monte_carlo_seed);
    all("options.methods", o.methods);
    add("options.global_smooth_min_width_log10c", o.global_smooth_min_width_log10c);
    add("options.global_ode_rtol", o.global_ode_rtol);
    lines.push_back("methods size " + std::to_string(r.methods.size()));
    for (std::size_t i = 0; i < r.methods.size(); ++i)
      method("methods[" + std::to_string(i) + "]", r.methods[i]);
    if (r.truth) {
      lines.push_back("truth.loads size " + std::to_string(r.truth->loads.size()));
      for (std::size_t i = 0; i < r.truth->loads.size(); ++i) {
        const auto& l = r.truth->loads[i];
        const std::string p = "truth.loads[" + std::to_string(i) + "]";
        add(p + ".mass_kg", l.mass_kg);
        add(p + ".pressure_Pa", l.pressure_Pa);
        law(p + ".parameters", l.parameters);
      }
      law("truth.vehicle", r.truth->vehicle);
      add("truth.vehicle_pressure_Pa", r.truth->vehicle_pressure_Pa);
      add("truth.seed", r.truth->seed);
    } else {
      absent("truth");
    }
  }
};

// The lines where two reports differ (at most 10), for the failure message.
std::string differences(const wf::FitReport& a, const wf::FitReport& b) {
  const Fields fa(a), fb(b);
  std::string out;
  int shown = 0;
  const std::size_t n = std::max(fa.lines.size(), fb.lines.size());
  for (std::size_t i = 0; i < n && shown < 10; ++i) {
    const std::string la = i < fa.lines.size() ? fa.lines[i] : "(none)";
    const std::string lb = i < fb.lines.size() ? fb.lines[i] : "(none)";
    if (la != lb) {
      out += la + "  vs  " + lb + "\n";
      ++shown;
    }
  }
  return out;
}

// A real fit of the built-in data with its recipe as the truth: both methods, the Monte Carlo
// (a few realisations), the truth columns.
const wf::FitReport& real_fit() {
  static const wf::FitReport report = [] {
    const wf::SynthRecipe recipe;
    const wf::Dataset data =
        wf::parse_consolidation_csv(wf::synthesize_csv(recipe), "built-in synthetic data");
    wf::FitOptions options;
    options.monte_carlo_realisations = 6;
    return wf::fit_consolidation(data, options, &recipe);
  }();
  return report;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

}  // namespace

TEST_CASE("report codec: a real fit comes back field for field, bit for bit", "[fit][codec]") {
  const wf::FitReport& fresh = real_fit();
  REQUIRE(fresh.methods.size() == 2);
  REQUIRE(fresh.truth.has_value());
  REQUIRE(fresh.methods[0].monte_carlo.has_value());
  REQUIRE(fresh.methods[0].monte_carlo->refits.size() > 2);
  REQUIRE(fresh.methods[0].loads.front().readings.size() > 10);

  const std::string bytes = wf::encode_report(fresh);
  const wf::FitReport back = wf::decode_report(bytes);
  INFO(differences(fresh, back));
  CHECK(Fields(back).lines == Fields(fresh).lines);
  CHECK(wf::to_json_text(back) == wf::to_json_text(fresh));
  CHECK(wf::encode_report(back) == bytes);  // and again the same bytes
  CHECK(back.options.stop == nullptr);
  // The list is long enough to hold every reading and point, not a few summary numbers.
  CHECK(Fields(fresh).lines.size() > 2000);
}

TEST_CASE("report codec: NaN, infinities, -0, a subnormal and absent values survive",
          "[fit][codec]") {
  wf::FitReport r = real_fit();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double payload_nan = std::bit_cast<double>(std::uint64_t(0xfff8'0000'dead'beefULL));
  wf::MethodResult& paper = r.methods[0];
  wf::LoadResult& load = paper.loads[1];
  load.alpha.sigma.reset();  // absent
  load.beta.sigma = nan;     // present, NaN: not the same as absent
  load.gamma_a.value = -inf;
  load.gamma_b.value = payload_nan;  // a NaN with a sign and a payload
  load.dHc_mm.value = -0.0;
  load.right.covariance.reset();
  load.left.slope = std::numeric_limits<double>::denorm_min();
  load.points.front().log10_c = inf;
  load.readings.back().settlement_mm = -std::numeric_limits<double>::max();
  load.right.statistics.correlation.clear();
  load.right.statistics.chi2 = nan;
  paper.plaws[2].covariance_P.reset();
  paper.plaws[2].covariance_p = wf::Matrix{};  // present and empty, not absent
  paper.vehicle.covariance.reset();
  paper.monte_carlo->mean[4] = -nan;
  paper.monte_carlo->refits.push_back({nan, inf, -inf, -0.0, 1e-310});
  paper.failure = "a failure, with \"quotes\" and \u00e9";
  r.methods[1].monte_carlo.reset();
  r.metadata["odd key\n"] = std::string("a\0b", 3);
  r.options.exclude_masses_kg.clear();
  r.options.monte_carlo_seed = std::numeric_limits<std::uint64_t>::max();

  const wf::FitReport back = wf::decode_report(wf::encode_report(r));
  INFO(differences(r, back));
  CHECK(Fields(back).lines == Fields(r).lines);
  const wf::LoadResult& l = back.methods[0].loads[1];
  CHECK_FALSE(l.alpha.sigma.has_value());
  REQUIRE(l.beta.sigma.has_value());
  CHECK(std::isnan(*l.beta.sigma));
  CHECK(bits(l.gamma_b.value) == 0xfff8'0000'dead'beefULL);
  CHECK(std::signbit(l.dHc_mm.value));
  CHECK(l.dHc_mm.value == 0.0);
  CHECK(l.left.slope == std::numeric_limits<double>::denorm_min());
  CHECK_FALSE(l.right.covariance.has_value());
  CHECK(l.left.covariance.has_value());
  CHECK_FALSE(back.methods[0].plaws[2].covariance_P.has_value());
  REQUIRE(back.methods[0].plaws[2].covariance_p.has_value());
  CHECK(back.methods[0].plaws[2].covariance_p->empty());
  CHECK_FALSE(back.methods[1].monte_carlo.has_value());
  CHECK(back.metadata.at("odd key\n") == std::string("a\0b", 3));
  CHECK(back.options.monte_carlo_seed == std::numeric_limits<std::uint64_t>::max());
  CHECK(wf::to_json_text(back) == wf::to_json_text(r));

  // No truth, no methods: absent stays absent. Bytes that are no UTF-8 (which fit.json could
  // not write) are kept as they are.
  wf::FitReport bare;
  bare.source = "bare \xff\xfe";
  const wf::FitReport bare_back = wf::decode_report(wf::encode_report(bare));
  CHECK_FALSE(bare_back.truth.has_value());
  CHECK(bare_back.methods.empty());
  CHECK(Fields(bare_back).lines == Fields(bare).lines);
  CHECK(bare_back.source == "bare \xff\xfe");
}

TEST_CASE("report codec: bytes that are not an encoded report are refused", "[fit][codec]") {
  const std::string bytes = wf::encode_report(real_fit());
  REQUIRE(bytes.size() > 1000);
  auto packed = [](const nlohmann::json& j) {
    const std::vector<std::uint8_t> v = nlohmann::json::to_msgpack(j);
    return std::string(v.begin(), v.end());
  };
  // Not MessagePack.
  CHECK_THROWS_AS(wf::decode_report(""), std::runtime_error);
  CHECK_THROWS_AS(wf::decode_report("{\"source\": \"text, not MessagePack\"}"), std::runtime_error);
  CHECK_THROWS_AS(wf::decode_report(std::string("\xc1\xc1\xc1", 3)), std::runtime_error);
  // MessagePack of something else: a number, a case run's kind of object, fit.json's tree.
  CHECK_THROWS_AS(wf::decode_report(packed(42)), std::runtime_error);
  CHECK_THROWS_AS(wf::decode_report(packed({{"amplitude_m", {1.0, 2.0}}, {"name", "fig9"}})),
                  std::runtime_error);
  CHECK_THROWS_AS(wf::decode_report(packed(wf::to_json(real_fit()))), std::runtime_error);
  // The report's own tree with one thing changed: another format version, a field dropped,
  // a field of another type.
  nlohmann::json tree = nlohmann::json::from_msgpack(bytes);
  REQUIRE_NOTHROW(wf::decode_report(packed(tree)));
  nlohmann::json other = tree;
  other["format"] = "washboard fit report 0";
  CHECK_THROWS_AS(wf::decode_report(packed(other)), std::runtime_error);
  other = tree;
  other["methods"][0]["loads"][0].erase("points");
  CHECK_THROWS_AS(wf::decode_report(packed(other)), std::runtime_error);
  other = tree;
  other["methods"][0]["vehicle"]["alpha"][0] = "0.1";
  CHECK_THROWS_AS(wf::decode_report(packed(other)), std::runtime_error);
  other = tree;
  other["methods"][0]["loads"][0]["readings"]["line"].erase(0);  // a short column
  CHECK_THROWS_AS(wf::decode_report(packed(other)), std::runtime_error);
  other = tree;
  other["specimen_height_m"] = 1;  // an integer where a double was written
  CHECK_THROWS_AS(wf::decode_report(packed(other)), std::runtime_error);
  // Truncated anywhere, or with a byte more.
  for (std::size_t n : {std::size_t(1), std::size_t(17), bytes.size() / 3, bytes.size() / 2,
                        bytes.size() - 9, bytes.size() - 1}) {
    INFO("the first " << n << " of " << bytes.size() << " bytes");
    CHECK_THROWS_AS(wf::decode_report(bytes.substr(0, n)), std::runtime_error);
  }
  CHECK_THROWS_AS(wf::decode_report(bytes + '\0'), std::runtime_error);
}
