#include "report/page.h"

#include <kainjow/mustache.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/task_pool.h"
#include "report/contact.h"
#include "report/figure_data.h"
#include "report/findings.h"
#include "report/grading.h"
#include "report/number_format.h"
#include "report/onset.h"
#include "report/stripes.h"
#include "report/summary_json.h"
#include "report/uncertainty_data.h"
#include "sim/case_json.h"

namespace washboard::report {

namespace templates {
extern const char* const index_html;
}

namespace fs = std::filesystem;
using kainjow::mustache::data;

namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

bool any_monte_carlo(const Facts& d) {
  for (const fit::MethodResult& m : d.fit.methods) {
    if (m.monte_carlo) return true;
  }
  return false;
}

std::string with_sigma(const fit::Estimate& e) {
  return with_uncertainty(e.value, e.sigma ? *e.sigma : std::nan(""));
}

// The figures as the page shows them: drawn, written, and listed per group.
class FigureWriter {
 public:
  FigureWriter(std::string dir, bool embed) : dir_(std::move(dir)), embed_(embed) {
    fs::create_directories(fs::path(dir_) / "figures");
  }

  // Draws every figure and writes its PNG, on up to `jobs` threads (each draws in a GL
  // context of its own, render::GlLease; the pixels do not depend on the thread). A stop
  // request (SIGINT, SIGTERM) is seen between figures: core::Interrupted.
  void add_all(const std::vector<FigureSpec>& specs, int jobs) {
    drawn_.assign(specs.size(), {});
    std::vector<std::function<void()>> tasks;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      tasks.push_back([this, &specs, i] {
        const FigureSpec& spec = specs[i];
        const Drawing drawing = spec.draw();
        const render::Image& image = drawing.image;
        const std::string path = (fs::path(dir_) / spec.file).string();
        image.write_png(path, "washboard figure " + spec.number + ": " + spec.alt);
        drawn_[i] = {spec.number,
                     spec.file,
                     spec.caption,
                     image.width,
                     image.height,
                     image.pixel_sha256(),
                     render::overlaps(drawing.boxes)};
      });
    }
    core::run_parallel(tasks, jobs);
    for (const FigureSpec& spec : specs) specs_.push_back(&spec);
  }

  const std::vector<DrawnFigure>& drawn() const { return drawn_; }

  // The figures of one group as the template lists them.
  kainjow::mustache::data group(const std::string& name) const {
    kainjow::mustache::data list{kainjow::mustache::data::type::list};
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      const FigureSpec& e = *specs_[i];
      if (e.group != name) continue;
      kainjow::mustache::data item;
      item.set("number", e.number);
      item.set("id", e.id);
      item.set("src", embed_ ? data_uri(e.file) : e.file);
      item.set("alt", e.alt);
      item.set("caption", e.caption);
      item.set("width", std::to_string(drawn_[i].width));
      item.set("height", std::to_string(drawn_[i].height));
      list << item;
    }
    return list;
  }

 private:
  std::string data_uri(const std::string& file) const {
    std::ifstream in(fs::path(dir_) / file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return "data:image/png;base64," + base64(bytes.str());
  }

  static std::string base64(const std::string& in) {
    static const char* const table =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
      const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                         (static_cast<unsigned char>(in[i + 1]) << 8) |
                         static_cast<unsigned char>(in[i + 2]);
      out += table[v >> 18];
      out += table[(v >> 12) & 63];
      out += table[(v >> 6) & 63];
      out += table[v & 63];
    }
    if (i < in.size()) {
      unsigned v = static_cast<unsigned char>(in[i]) << 16;
      if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
      out += table[v >> 18];
      out += table[(v >> 12) & 63];
      out += i + 1 < in.size() ? table[(v >> 6) & 63] : '=';
      out += '=';
    }
    return out;
  }

  std::string dir_;
  bool embed_;
  std::vector<const FigureSpec*> specs_;
  std::vector<DrawnFigure> drawn_;
};

kainjow::mustache::data text_list(const std::vector<std::pair<std::string, std::string>>& rows,
                                  const char* k1, const char* k2) {
  kainjow::mustache::data list{kainjow::mustache::data::type::list};
  for (const auto& [a, b] : rows) {
    kainjow::mustache::data item;
    item.set(k1, a);
    item.set(k2, b);
    item.set("volatile", a == "built (UTC)");
    list << item;
  }
  return list;
}

void set_header(const Facts& d, const FigureWriter& figures, data& view) {
  const Provenance& p = d.provenance;
  view.set("title",
           "Corrugation of an unpaved road surface under vehicle weight — regenerated and checked");
  view.set("subtitle",
           "The figures of Matsuyama, Tanaka, Sato and Shima, computed anew by washboard, with the "
           "checks the paper could not make.");
  view.set("version", p.program_version);
  view.set("built", p.built_utc);
  view.set("config_name", d.settings.source_file.empty()
                              ? "built-in defaults"
                              : fs::path(d.settings.source_file).filename().string());
  view.set("config_sha256_short", d.settings.sha256.substr(0, 16));
  view.set("data_description",
           d.fit.synthetic
               ? "synthetic (" + d.data_name +
                     ", generated by washboard synth from the recipe of docs/model.md §4: the "
                     "paper's measurements are not published)"
               : "measurements from " + d.data_name);
  data finding_list{data::type::list};
  for (const Finding& f : report_findings(d)) {
    data item;
    item.set("heading", f.heading);
    item.set("text", f.text);
    item.set("measured", f.measured);
    data details{data::type::list};
    for (const std::string& line : f.details) details << data(line);
    item.set("details", details);
    item.set("has_details", !f.details.empty());
    finding_list << item;
  }
  view.set("findings", finding_list);
  view.set("figures_consolidation", figures.group("consolidation"));
  view.set("figures_road", figures.group("road"));
  view.set("figures_phase", figures.group("phase"));
  view.set("figures_trend", figures.group("trend"));
  view.set("figures_profiles", figures.group("profiles"));
  view.set("figures_wavelength", figures.group("wavelength"));
  view.set("figures_traffic", figures.group("traffic"));
  view.set("figures_checks", figures.group("checks"));
}

void set_fit_tables(const Facts& d, data& view) {
  const fit::MethodResult& paper = paper_method(d);
  data load_rows{data::type::list};
  for (const fit::LoadResult& l : paper.loads) {
    data row;
    row.set("mass", fmt("%g", l.mass_kg));
    row.set("pressure_kPa", table_number(l.pressure_Pa / 1e3));
    row.set("points", std::to_string(l.points.size()));
    row.set("dropped", std::to_string(l.dropped));
    row.set("alpha", with_sigma(l.alpha));
    row.set("beta", with_sigma(l.beta));
    row.set("gamma_a", with_sigma(l.gamma_a));
    row.set("gamma_b", with_sigma(l.gamma_b));
    row.set("dHc", with_sigma(l.dHc_mm));
    row.set("included", l.excluded ? "no (excluded)" : "yes");
    load_rows << row;
  }
  view.set("load_rows", load_rows);
  view.set("covariance_note",
           paper.statistics.covariance_scaling.empty()
               ? "covariance from ceres::Covariance"
               : "covariance from ceres::Covariance, " + paper.statistics.covariance_scaling);

  data plaw_rows{data::type::list};
  for (const fit::MethodResult& m : d.fit.methods) {
    for (const fit::PressureLaw& law : m.plaws) {
      data row;
      row.set("method", m.name);
      row.set("parameter", law.parameter);
      // The slopes are per mm; the intercepts have no unit (docs/model.md §1.3).
      row.set("unit", law.parameter == "alpha" || law.parameter == "beta" ? "1/mm" : "1");
      for (int a = 0; a < 3; ++a) {
        const std::string cell =
            law.covariance_P
                ? with_uncertainty(law.coefficients_P[a], std::sqrt((*law.covariance_P)[a][a]))
                : table_number(law.coefficients_P[a]);
        row.set("c" + std::to_string(a), cell);
      }
      std::string loads;
      for (double mkg : law.masses_kg) loads += (loads.empty() ? "" : ", ") + fmt("%g", mkg);
      row.set("loads", loads + " kg");
      plaw_rows << row;
    }
  }
  view.set("plaw_rows", plaw_rows);
}

void set_vehicle_table(const Facts& d, data& view) {
  const fit::MethodResult& paper = paper_method(d);
  view.set("vehicle_pressure_Pa", fmt("%.1f", paper.vehicle.pressure_Pa));
  data vehicle_methods{data::type::list};
  for (const fit::MethodResult& m : d.fit.methods) {
    data item;
    item.set("name", m.name);
    vehicle_methods << item;
  }
  view.set("vehicle_methods", vehicle_methods);
  data vehicle_rows{data::type::list};
  for (int k = 0; k < 5; ++k) {
    data row;
    row.set("parameter", kVehicleParams[k]);
    row.set("table1", table_number(report::table1(k)));
    const bool truth = d.fit.truth.has_value();
    row.set("truth", truth ? table_number(truth_of(d.fit.truth->vehicle, k)) : "—");
    data cells{data::type::list};
    for (const fit::MethodResult& m : d.fit.methods) {
      const fit::Estimate& e = param_of(m.vehicle, k);
      data cell;
      const RoundedPair rounded = round_to_uncertainty(e.value, e.sigma ? *e.sigma : std::nan(""));
      const std::string power = rounded.exponent == 0 ? "" : "e" + std::to_string(rounded.exponent);
      cell.set("value", rounded.value + power);
      cell.set("sigma", rounded.sigma == "n/a" ? "n/a" : rounded.sigma + power);
      cell.set("mc_sigma", m.monte_carlo ? uncertainty(m.monte_carlo->sigma[k]) : "—");
      cell.set("distance",
               truth && e.sigma && *e.sigma > 0
                   ? fmt("%.2f", std::fabs(e.value - truth_of(d.fit.truth->vehicle, k)) / *e.sigma)
                   : "—");
      cells << cell;
    }
    row.set("cells", cells);
    vehicle_rows << row;
  }
  view.set("vehicle_rows", vehicle_rows);
  view.set("vehicle_note", vehicle_table_note(d));
  // Columns for the truth and the Monte-Carlo spread only where there are any.
  view.set("has_truth", d.fit.truth.has_value());
  view.set("has_monte_carlo", any_monte_carlo(d));
}

void set_statistics(const Facts& d, data& view) {
  data stat_rows{data::type::list};
  data correlations{data::type::list};
  bool any_correlation = false;
  auto add_stats = [&](const std::string& name, const fit::FitStatistics& s) {
    data row;
    row.set("name", name);
    row.set("status", s.status);
    row.set("points", std::to_string(s.points));
    row.set("parameters", std::to_string(s.parameters));
    row.set("chi2", table_number(s.chi2));
    row.set("reduced_chi2", table_number(s.reduced_chi2));
    row.set("aic", table_number(s.aic));
    row.set("bic", table_number(s.bic));
    stat_rows << row;
    for (std::size_t i = 0; i < s.correlation.size(); ++i) {
      for (std::size_t j = i + 1; j < s.correlation[i].size(); ++j) {
        if (std::fabs(s.correlation[i][j]) >= 0.9 && i < s.parameter_names.size() &&
            j < s.parameter_names.size()) {
          data c;
          c.set("text", name + ": " + s.parameter_names[i] + " and " + s.parameter_names[j] +
                            ", r = " + fmt("%.3f", s.correlation[i][j]));
          correlations << c;
          any_correlation = true;
        }
      }
    }
  };
  for (const fit::MethodResult& m : d.fit.methods) {
    fit::FitStatistics shown = m.statistics;
    if (!m.failure.empty()) shown.status = "failed: " + m.failure;
    add_stats(m.name, shown);
    // A P-law fitted on its own (paper) has its own statistics; one fitted with the others
    // in a single fit (global-ode) shares the method's, already listed.
    for (const fit::PressureLaw& law : m.plaws) {
      if (law.statistics.points != m.statistics.points ||
          law.statistics.chi2 != m.statistics.chi2) {
        add_stats(m.name + " P-law " + law.parameter, law.statistics);
      }
    }
  }
  view.set("stat_rows", stat_rows);
  view.set("correlations", correlations);
  view.set("correlations_any", any_correlation);
}

void set_run_tables(const Facts& d, data& view) {
  data case_rows{data::type::list};
  for (const auto* list : {&d.cases, &d.cases_quasi, &d.cases_fitted}) {
    for (const CaseRun& run : *list) {
      data row;
      row.set("name", run.name);
      row.set("wavelength", fmt("%g", run.c.wavelength_m));
      row.set("damping", fmt("%g", run.c.damping_kg_s));
      row.set("law", run.law);
      row.set("solver", sim::to_string(run.solver.method));
      row.set("status", run.outcome.failed ? "failed: " + run.outcome.message : "ok");
      const bool ran = !run.outcome.failed;
      row.set("phase", ran ? sim::to_string(run.result.phase) : "—");
      row.set("ratio", ran ? table_number(run.result.growth_ratio) : "—");
      row.set("steps", ran ? std::to_string(run.result.stats.steps) : "—");
      row.set(
          "wall",
          ran ? fmt("%.3f", run.result.stats.wall_s) + (run.from_cache ? " (cached)" : "") : "—");
      case_rows << row;
    }
  }
  view.set("case_rows", case_rows);

  data linear_rows{data::type::list};
  for (const LinearCheck& r : d.linear) {
    data row;
    row.set("wavelength", table_number(r.wavelength_m));
    row.set("damping", fmt("%g", r.damping_kg_s));
    row.set("analytic", table_number(r.analytic_per_s));
    row.set("maccormack", table_number(r.maccormack_per_s));
    auto error = [&](const char* format, double rate) -> std::string {
      if (!std::isfinite(rate)) return "—";
      return fmt(format, 100 * std::fabs(rate / r.analytic_per_s - 1)) + " %";
    };
    row.set("maccormack_error", error("%.2f", r.maccormack_per_s));
    row.set("quasi_static", table_number(r.quasi_static_per_s));
    row.set("quasi_static_error", error("%.3f", r.quasi_static_per_s));
    row.set("status", r.outcome.failed ? "failed: " + r.outcome.message : "ok");
    linear_rows << row;
  }
  view.set("linear_rows", linear_rows);
}

void set_map_checks(const Facts& d, data& view) {
  data rows{data::type::list};
  for (const PhaseMap* s : {&d.sweep_height, &d.sweep_settlement}) {
    if (s->result.cells.empty()) continue;
    const char* reading = s == &d.sweep_height ? "height" : "settlement";
    for (const MapCheck* check : {&s->refined, &s->solvers}) {
      data row;
      row.set("reading", reading);
      row.set("check", check->what);
      const MapCheckSummary m = summarize(*check, s->result);
      const bool ran = !check->outcome.failed && m.checked > 0;
      row.set("cells", check->outcome.failed ? "failed: " + check->outcome.message
                                             : std::to_string(m.checked));
      row.set("changed", ran ? std::to_string(m.changed) : "—");
      row.set("largest", ran ? fmt("%.2g", 100 * m.largest_change) + " %" : "—");
      row.set("where", ran ? cell_description(*s, m.largest_at) : "—");
      rows << row;
    }
    data row;
    row.set("reading", reading);
    row.set("check", "the paper's grid (" + std::to_string(d.settings.solver.cells) +
                         " cells per wavelength), whole map");
    const long long paper = paper_grid_changes(*s);
    row.set("cells", paper >= 0                     ? std::to_string(s->result.cells.size())
                     : s->paper_grid_outcome.failed ? "failed: " + s->paper_grid_outcome.message
                                                    : "not run (the map uses it)");
    row.set("changed", paper >= 0 ? std::to_string(paper) : "—");
    row.set("largest", "—");
    row.set("where", "—");
    rows << row;
  }
  view.set("map_grid", grid_description(d.settings));
  view.set("map_check_rows", rows);
}

void set_traffic_table(const Facts& d, data& view) {
  const MixedTraffic& t = d.traffic;
  view.set("has_traffic", t.ran);
  if (!t.ran) return;
  std::string laws;
  for (const TrafficMethod& m : t.methods) {
    if (m.outcome.failed) continue;
    laws += (laws.empty() ? "" : "; ") + m.method +
            ": α = " + table_number(m.heavy_law.alpha_per_mm) +
            " /mm, β = " + table_number(m.heavy_law.beta_per_mm) +
            " /mm, γ_a = " + table_number(m.heavy_law.gamma_a) +
            ", γ_b = " + table_number(m.heavy_law.gamma_b);
  }
  view.set(
      "traffic_intro",
      "The configured vehicle with a share of the road's loading time under a " + t.heavy_name +
          " (docs/model.md §2.9), each class with its own vertical state "
          "at its own speed and its own softness law, the fit's P-laws evaluated at its "
          "pressure: " +
          fmt("%.0f", t.heavy_pressure_Pa) + " Pa for the " + t.heavy_name + ", " +
          fitted_load_phrase(t) +
          (t.extrapolated ? ""
                          : " (the paper's own extrapolation, its vehicle over its "
                            "largest load, is " +
                                fmt("%.3g", t.paper_factor) + " times)") +
          "." + far_extrapolation_sentence(t) + " The " + t.heavy_name + "'s laws: " + laws + ".");
  data rows{data::type::list};
  for (const TrafficMethod& m : t.methods) {
    for (std::size_t i = 0; i < t.case_names.size() && !m.outcome.failed; ++i) {
      for (const TrafficRun& r : m.cases[i]) {
        data row;
        row.set("method", m.method);
        row.set("name", t.case_names[i]);
        row.set("share", fmt("%g", r.share));
        row.set("status", r.outcome.failed ? "failed: " + r.outcome.message : "ok");
        row.set("phase", r.outcome.failed ? "—" : sim::to_string(r.phase));
        row.set("ratio", r.outcome.failed ? "—" : table_number(r.growth_ratio));
        rows << row;
      }
    }
  }
  view.set("traffic_rows", rows);
}

void set_wavelength_table(const Facts& d, data& view) {
  const WavelengthSelection& w = d.wavelength;
  view.set("has_wavelength", w.ran);
  view.set("checks_number", w.ran ? "4" : "3");
  if (!w.ran) return;
  view.set("wavelength_intro",
           "What a rough road does, and which wavelength dominates it (docs/model.md §2.8): a " +
               fmt("%g", w.road.length_m) + " m loop from ISO 8608 class " + w.iso_class +
               " roughness (wavelengths " + fmt("%g", 1 / w.road.n_max_cycles_per_m) + "–" +
               fmt("%g", 1 / w.road.n_min_cycles_per_m) + " m, seed " +
               std::to_string(w.road.roughness.seed) +
               "), run quasi-static with the report's vehicle law, first at the configured "
               "speed and then at each speed below, beside the linear theory's fastest-growing "
               "wavelength λ* (docs/model.md §2.6); then the same road scaled from 0.01 to 10 mm "
               "rms, whether it grows or flattens.");
  data rows{data::type::list};
  for (const WavelengthRun& r : w.speeds) {
    const double l = r.selected_m();
    data row;
    row.set("speed", fmt("%g", r.speed_m_s));
    row.set("lambda_star", table_number(r.lambda_star_m));
    row.set("selected", std::isfinite(l) ? table_number(l) : "—");
    row.set("ratio", std::isfinite(l) ? fmt("%.3f", l / r.lambda_star_m) : "—");
    row.set("frequency", std::isfinite(l) ? table_number(r.speed_m_s / l) : "—");
    row.set("status", r.run.outcome.failed ? "failed: " + r.run.outcome.message : "ok");
    rows << row;
  }
  view.set("wavelength_rows", rows);
  data measured{data::type::list};
  for (const MeasuredProfile& m : w.measured) {
    const WavelengthRun* model = w.at(m.speed_m_s);
    const double l = model ? model->selected_m() : std::nan("");
    data row;
    row.set("file", m.name);
    row.set("speed", fmt("%g", m.speed_m_s));
    row.set("length", table_number(m.length_m));
    row.set("rms", table_number(1e3 * m.rms_m));
    row.set("dominant",
            std::isfinite(m.dominant_m) ? table_number(m.dominant_m) : "— (" + m.reason + ")");
    row.set("model", std::isfinite(l) ? table_number(l) : "—");
    row.set("iso", m.iso_class.empty() ? "—" : m.iso_class);
    measured << row;
  }
  view.set("has_measured", !w.measured.empty());
  view.set("measured_rows", measured);
}

// "1.28 (1.24–1.32)": a stripe's most flattened row and the rows it spans.
std::string stripe_cell(const StripeMap& m, const Stripe& st) {
  const auto& l = m.wavelengths_m;
  return table_number(l[st.row]) + (st.first == st.last ? ""
                                                        : " (" + table_number(l[st.first]) + "–" +
                                                              table_number(l[st.last]) + ")");
}

// One row per map and harmonic n: the stripes nearest n and the row nearest n lambda_r.
void set_stripes_table(const Facts& d, data& view) {
  const Stripes& s = d.stripes;
  view.set("has_stripes", s.ran && !s.maps.empty());
  if (!s.ran) return;
  data rows{data::type::list};
  for (const StripeMap& m : s.maps) {
    const std::vector<Stripe> stripes =
        m.outcome.failed ? std::vector<Stripe>{} : locate_stripes(m, s.step);
    for (int n = 1; n <= s.harmonics; ++n) {
      data row;
      row.set("speed", fmt("%g", m.speed_m_s));
      row.set("omega0", fmt("%g", m.omega0_rad_s));
      row.set("resonance", table_number(m.resonance_m));
      row.set("n", std::to_string(n));
      row.set("harmonic", table_number(n * m.resonance_m));
      if (m.outcome.failed) {
        row.set("stripe", "failed: " + m.outcome.message);
        for (const char* k : {"offset", "follows", "row", "flattened", "below", "above", "stands"})
          row.set(k, "—");
        rows << row;
        continue;
      }
      std::vector<std::string> where, offset, follows;
      for (const Stripe& st : stripes) {
        if (st.n != n) continue;
        where.push_back(stripe_cell(m, st));
        offset.push_back(fmt("%+.2f", st.offset_steps));
        follows.push_back(st.follows() ? "yes" : "no");
      }
      const HarmonicRow h = harmonic_row(m, n);
      row.set("stripe",
              where.empty() ? (h.in_band ? "— (decaying band)" : "none") : joined(where, "; "));
      row.set("offset", where.empty() ? "—" : joined(offset, "; "));
      row.set("follows", where.empty() ? "—" : joined(follows, "; "));
      row.set("row", h.in_scan ? table_number(m.wavelengths_m[h.row]) : "outside the scan");
      row.set("flattened",
              std::to_string(h.flattened) + " of " + std::to_string(m.dampings_kg_s.size()));
      row.set("below", h.below < 0 ? "—" : std::to_string(h.below));
      row.set("above", h.above < 0 ? "—" : std::to_string(h.above));
      row.set("stands", h.stands_out() ? "yes" : "no");
      rows << row;
    }
  }
  view.set("stripe_rows", rows);
  std::vector<std::string> dampings;
  if (!s.maps.empty())
    for (double b : s.maps.front().dampings_kg_s) dampings.push_back(prose_number(b));
  view.set("stripes_intro",
           "Quasi-static maps at each speed and ω0 over the wavelength, λ = " +
               fmt("%g", 1 + s.step) + "^k m from 0.8 to " + fmt("%g", s.harmonics + 0.4) +
               " times the resonance wavelength 2πv/ω0, at b = " + joined(dampings, ", ") +
               " kg/s, height reading (docs/model.md §3.3). A stripe is a run of rows with "
               "flattened cells above the band where every row has some; its row is its most "
               "flattened (the middle one where several tie), assigned to the nearest harmonic n, "
               "its offset the signed distance from n·2πv/ω0 in grid steps.");
}

// One row per reading, case and amplitude, a column per road time.
void set_sensitivity_table(const Facts& d, data& view) {
  const Sensitivity& s = d.sensitivity;
  view.set("has_sensitivity", s.ran && !s.cells.empty());
  if (!s.ran) return;
  data times{data::type::list};
  for (double T : s.durations_s) {
    data t;
    t.set("time", duration_text(T));
    times << t;
  }
  view.set("sensitivity_times", times);
  data rows{data::type::list};
  for (std::size_t i = 0; i < s.cells.size(); i += s.durations_s.size()) {
    const SensitivityCell& first = s.cells[i];
    data row;
    row.set("reading", reading_name(first.reading));
    row.set("name", first.name);
    row.set("damping", fmt("%g", first.damping_kg_s));
    row.set("stated", sim::to_string(first.stated));
    row.set("amplitude", fmt("%g", 1e3 * first.amplitude_m));
    data cells{data::type::list};
    for (std::size_t k = i; k < i + s.durations_s.size() && k < s.cells.size(); ++k) {
      const SensitivityCell& c = s.cells[k];
      data cell;
      cell.set("value", c.outcome.failed ? "failed: " + c.outcome.message
                                         : std::string(sim::to_string(c.phase)) + " (" +
                                               table_number(c.growth_ratio) + ")");
      cells << cell;
    }
    row.set("cells", cells);
    rows << row;
  }
  view.set("sensitivity_rows", rows);
}

// "When the road needs grading" (report/grading.h): a row per reading, case, speed and
// trigger; days per volume, or "not within the run" with G(T) across the days' columns.
void set_grading_table(const Facts& d, const FigureWriter& figures, data& view) {
  const Grading& g = d.grading;
  view.set("has_grading", g.ran);
  if (!g.ran) return;
  view.set("grading_intro", grading_intro(d));
  view.set("figures_grading", figures.group("grading"));
  // Numbers as a list of {key: value} for the template.
  const auto numbers = [](const std::vector<double>& values, const char* key, const char* format) {
    data list{data::type::list};
    for (double x : values) {
      data item;
      item.set(key, fmt(format, x));
      list << item;
    }
    return list;
  };
  view.set("grading_volumes", numbers(g.volumes, "volume", "%g"));
  view.set("grading_span", std::to_string(g.volumes.size() + 1));  // passes and days
  view.set("has_grading_p", d.uncertainty.ran);
  data rows{data::type::list};
  for (const GradingRow& r : grading_rows(d)) {
    data row;
    row.set("reading", reading_name(r.run->reading));
    row.set("name", r.run->name);
    row.set("speed", fmt("%g", r.run->speed_m_s));
    row.set("trigger", trigger_label(r));
    row.set("reached", r.time.reached);
    row.set("loading", !r.time.reached ? "not within the run"
                       : early(r)      ? "≤ " + fmt("%g", r.run->t_s[1]) + " (" +
                                        table_number(r.time.loading_s) + ")"
                                  : table_number(r.time.loading_s));
    row.set("passes", r.time.reached ? fmt("%.3g", r.passes) : "");
    row.set("final", not_reached_text(r.time));
    row.set("days", numbers(r.days, "value", "%.3g"));
    row.set("p", r.p_corrugated.empty() ? "—" : r.p_corrugated);
    rows << row;
  }
  view.set("grading_rows", rows);
}

void set_provenance(const Facts& d, data& view) {
  const Provenance& p = d.provenance;
  view.set(
      "provenance",
      text_list({{"program", "washboard " + p.program_version},
                 {"git commit", p.git_commit + (p.git_dirty ? " (tree dirty)" : " (clean)")},
                 {"Ceres Solver", p.ceres_version},
                 {"GL renderer", p.mesa_renderer + " (" + p.gl_version + ", " + p.gl_backend + ")"},
                 {"FreeType", p.freetype_version},
                 {"machine", p.machine},
                 {"configuration SHA-256", d.settings.sha256},
                 {"data", d.data_name + " (SHA-256 " + d.data_sha256 + ")"},
                 {"built (UTC)", p.built_utc}},
                "key", "value"));
  std::vector<std::pair<std::string, std::string>> timing_rows;
  for (const auto& [stage, s] : d.timings) timing_rows.emplace_back(stage, fmt("%.3f", s));
  view.set("timings", text_list(timing_rows, "stage", "seconds"));
  view.set("config_text", d.settings.effective_toml);
}

// The onset speed's section (docs/model.md §3.5): one row per damping, each reading's v_c.
void set_onset_section(const Facts& d, const FigureWriter& figures, data& view) {
  const Onset& o = d.onset;
  view.set("has_onset", o.ran);
  if (!o.ran) return;
  view.set("figures_onset", figures.group("onset"));
  std::vector<std::vector<RowOnset>> rows;
  data readings{data::type::list};
  for (const OnsetMap& m : o.maps) {
    rows.push_back(map_onsets(o, m));
    data item;
    item.set("reading", std::string(reading_name(m.reading)));
    readings << item;
  }
  view.set("onset_readings", readings);
  data list{data::type::list};
  for (std::size_t row = 0; row < o.dampings_kg_s.size(); ++row) {
    data r;
    r.set("zeta", fmt("%.3g", damping_ratio(o.dampings_kg_s[row], d.settings.vehicle)));
    r.set("damping", table_number(o.dampings_kg_s[row]));
    data cells{data::type::list};
    for (const std::vector<RowOnset>& map : rows) {
      data cell;
      if (row >= map.size()) {
        cell.set("value", "failed");
      } else {
        const RowOnset& x = map[row];
        cell.set("value", x.corrugated ? table_number(x.onset_m_s) + " (" + x.verdict() + ")"
                                       : std::string(x.verdict()));
      }
      cells << cell;
    }
    r.set("cells", cells);
    list << r;
  }
  view.set("onset_rows", list);
  view.set("onset_intro",
           "The paper's λ = " + fmt("%g", o.wavelength_m) +
               " m sine over the damping and the "
               "speed v = " +
               fmt("%g", o.speeds_m_s.front()) + "–" + fmt("%g", o.speeds_m_s.back()) +
               " m/s, quasi-static, both readings: per damping the lowest speed at which the road "
               "corrugates, v_c [m/s], and whether the label crosses once along the speed "
               "(docs/model.md §3.5).");
}

// Tyres that leave the road (docs/model.md §2.12): a row per case or column cell, each
// contact's label, G(T)/G(0) and time-averaged fraction off the road.
void set_contact_section(const Facts& d, const FigureWriter& figures, data& view) {
  const ContactComparison& o = d.contact;
  view.set("has_contact", o.ran);
  if (!o.ran) return;
  view.set("figures_contact", figures.group("contact"));
  view.set("contact_intro", contact_intro(d));
  data list{data::type::list};
  const auto add = [&](const ContactRun& row, bool column) {
    data r;
    r.set("what", column ? std::string("the map's column") : row.name);
    r.set("wavelength", table_number(row.wavelength_m));
    r.set("damping", table_number(row.damping_kg_s));
    r.set("speed", table_number(row.speed_m_s));
    r.set("reference", column ? std::string("map: ") + sim::to_string(row.map_phase)
                              : std::string("paper: ") + sim::to_string(row.stated));
    const ContactPair p = contact_pair(row);
    const std::string failed = "failed";
    r.set("bi_phase", p.ok ? sim::to_string(p.bilateral) : failed);
    r.set("bi_ratio", p.ok ? table_number(p.bilateral_ratio) : failed);
    r.set("bi_lifted", p.ok ? table_number(p.bilateral_lifted) : failed);
    r.set("uni_phase",
          p.ok ? std::string(sim::to_string(p.unilateral)) + (p.changed() ? " (changed)" : "")
               : failed);
    r.set("uni_ratio", p.ok ? table_number(p.unilateral_ratio) : failed);
    r.set("uni_airborne", p.ok ? table_number(p.unilateral_airborne) : failed);
    r.set("uni_final", p.ok ? table_number(p.unilateral_final_airborne) : failed);
    list << r;
  };
  for (const ContactRun& row : o.cases) add(row, false);
  for (const ContactRun& row : o.column) add(row, true);
  view.set("contact_rows", list);
}

std::string index_html(const Facts& d, const FigureWriter& figures) {
  data view;
  set_header(d, figures, view);
  set_fit_tables(d, view);
  set_vehicle_table(d, view);
  set_statistics(d, view);
  set_run_tables(d, view);
  set_map_checks(d, view);
  set_wavelength_table(d, view);
  set_stripes_table(d, view);
  set_sensitivity_table(d, view);
  set_onset_section(d, figures, view);
  set_traffic_table(d, view);
  set_grading_table(d, figures, view);
  set_contact_section(d, figures, view);
  set_provenance(d, view);
  kainjow::mustache::mustache page{std::string(templates::index_html)};
  if (!page.is_valid()) throw std::logic_error("report template: " + page.error_message());
  const std::string html = page.render(view);
  if (!page.is_valid()) throw std::logic_error("report template: " + page.error_message());
  return html;
}

// data/: fit.json, each configured case, the two phase maps, the effective configuration.
void write_data_files(const Facts& d, const fs::path& data_dir) {
  fs::create_directories(data_dir / "cases");
  core::write_file_atomic((data_dir / "fit.json").string(), d.fit_json);
  for (const CaseRun& run : d.cases) {
    nlohmann::json json = sim::case_to_json(d.settings.vehicle, d.settings.road, run.softness,
                                            run.solver, run.c, run.result);
    json["calendar"] = sim::calendar_to_json(sim::case_calendar(
        d.settings.traffic, {{"", d.settings.vehicle, run.c.damping_kg_s, 1.0, run.softness}},
        run.result.t_s, run.result.amplitude_m,
        sim::grading_triggers(d.settings.trigger_depth_m, run.result.amplitude_m.front())));
    core::write_file_atomic((data_dir / "cases" / (run.name + ".json")).string(),
                            json.dump(1) + "\n");
  }
  core::write_file_atomic((data_dir / "phase.csv").string(), d.sweep_height.csv);
  core::write_file_atomic((data_dir / "phase.json").string(), d.sweep_height.json);
  core::write_file_atomic((data_dir / "phase_settlement.csv").string(), d.sweep_settlement.csv);
  if (d.uncertainty.ran) {
    core::write_file_atomic((data_dir / "phase_uncertainty.csv").string(),
                            uncertainty_csv(d.uncertainty));
    core::write_file_atomic((data_dir / "phase_uncertainty.json").string(),
                            uncertainty_json(d.uncertainty));
  }
  if (d.grading.ran) core::write_file_atomic((data_dir / "grading.json").string(), grading_json(d));
  if (d.contact.ran)
    core::write_file_atomic((data_dir / "contact.json").string(), contact_data_json(d));
  core::write_file_atomic((data_dir / "config.toml").string(), d.settings.effective_toml + "\n");
}

}  // namespace

namespace {

// What the paper leaves unsaid about Table 1 and the program infers (docs/model.md §1.3): the
// log's base and c's unit, with the rate that makes them the plausible reading.
std::string table1_reading(double vehicle_pressure_Pa) {
  const double gamma_a = report::table1(2);
  const double rate_m_s = std::pow(10.0, gamma_a) * vehicle_pressure_Pa;
  return "Table 1's log is read as base 10 and c in m/(Pa s), which the paper does not state: then "
         "virgin soil under P_v settles at 10^γ_a P_v = " +
         prose_number(1000 * rate_m_s, "%.2g") +
         " mm/s, a primary stage of minutes as in the consolidation test (c in mm/(Pa s) would "
         "give " +
         prose_number(rate_m_s, "%.2g") + " mm/s, a natural log " +
         prose_number(std::exp(gamma_a) * vehicle_pressure_Pa, "%.2g") +
         " m/s); its δH_c is where its two lines cross, " + table_number(report::table1(4)) +
         " mm (printed −9.23). ";
}

}  // namespace

std::string vehicle_table_note(const Facts& d) {
  std::string note =
      table1_reading(paper_method(d).vehicle.pressure_Pa) +
      "Table 1 is the paper's estimate from its (unpublished) measurements; " +
      std::string(d.fit.truth ? "the synthetic truth is the law the shipped data were generated "
                                "from; "
                              : "") +
      "each method's estimate comes from " + (d.fit.truth ? "those data" : d.data_name) +
      ". σ (delta) is propagated from the fit covariances";
  if (any_monte_carlo(d)) {
    note += "; σ (Monte Carlo) is the spread over re-fits of " +
            fit::count_noun(d.settings.fit.monte_carlo_realisations, "noise realisation") +
            " of the synthetic recipe";
  }
  return note + ".";
}

void write_report_files(Facts& d, const PageOptions& options, const std::string& dir,
                        double elapsed_s) {
  const std::vector<FigureSpec> specs = report_figures(d);
  FigureWriter figures(dir, options.single_file);
  figures.add_all(specs, options.jobs);
  write_data_files(d, fs::path(dir) / "data");
  d.timings.emplace_back("total", elapsed_s);
  core::write_file_atomic((fs::path(dir) / "summary.json").string(),
                          summary_json(d, figures.drawn()));
  core::write_file_atomic((fs::path(dir) / "index.html").string(), index_html(d, figures));
}

}  // namespace washboard::report
