#include "report/report_page.h"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/sweep_command.h"
#include "core/atomic_file.h"
#include "core/sha256.h"
#include "render/figures.h"
#include "report/number_format.h"
#include "sim/case_json.h"

namespace washboard::report {

namespace templates {
extern const char* const index_html;
}

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The data set's name as the page shows it: the file's name, or what the built-in one is.
std::string data_name(const ReportData& d) {
  return d.data_file.empty() ? std::string(kBuiltinDataName)
                             : fs::path(d.data_file).filename().string();
}

std::string fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string with_sigma(const fit::Estimate& e) {
  return with_uncertainty(e.value, e.sigma ? *e.sigma : std::nan(""));
}

std::string minutes_label(double t_s) {
  if (t_s == 0) return "t = 0";
  if (t_s < 60) return "t = " + fmt("%g", t_s) + " s";
  if (t_s < 3600 || std::fmod(t_s, 3600) != 0) return "t = " + fmt("%g", t_s / 60) + " min";
  return "t = " + fmt("%g", t_s / 3600) + " h";
}

// One figure of the report.
struct FigureEntry {
  std::string number, id, file, caption, alt, group;
  int width = 0, height = 0;
  std::string sha256;
};

class FigureWriter {
 public:
  FigureWriter(std::string dir, bool embed) : dir_(std::move(dir)), embed_(embed) {
    fs::create_directories(fs::path(dir_) / "figures");
  }

  void add(render::Figure fig, FigureEntry entry) { add_image(fig.render(), std::move(entry)); }

  void add_image(const render::Image& image, FigureEntry entry) {
    throw_if_interrupted();  // a figure takes tens of milliseconds: a stop is seen at once
    const std::string path = (fs::path(dir_) / entry.file).string();
    image.write_png(path, "washboard figure " + entry.number + ": " + entry.alt);
    entry.width = image.width;
    entry.height = image.height;
    entry.sha256 = image.pixel_sha256();
    entries_.push_back(std::move(entry));
  }

  const std::vector<FigureEntry>& entries() const { return entries_; }

  // The figures of one group as the template lists them.
  kainjow::mustache::data group(const std::string& name) const {
    kainjow::mustache::data list{kainjow::mustache::data::type::list};
    for (const FigureEntry& e : entries_) {
      if (e.group != name) continue;
      kainjow::mustache::data item;
      item.set("number", e.number);
      item.set("id", e.id);
      item.set("src", embed_ ? data_uri(e.file) : e.file);
      item.set("alt", e.alt);
      item.set("caption", e.caption);
      item.set("width", std::to_string(e.width));
      item.set("height", std::to_string(e.height));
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
  std::vector<FigureEntry> entries_;
};

const fit::MethodResult& paper_method(const ReportData& d) {
  return d.fit.method(fit::kMethodPaper);
}

std::string mass_label(double m) {
  return "M = " + fmt("%g", m) + " kg";
}

void consolidation_figures(const ReportData& d, FigureWriter& out) {
  const fit::MethodResult& paper = paper_method(d);
  render::ConsolidationData curves;
  for (const fit::LoadResult& load : paper.loads) {
    render::XYSeries s{mass_label(load.mass_kg), {}, {}};
    for (const fit::Reading& r : load.readings) {
      s.x.push_back(r.time_s);
      s.y.push_back(r.settlement_mm);
    }
    curves.loads.push_back(std::move(s));
  }
  out.add(
      render::consolidation_figure(curves, {1200, 900}),
      {"3", "fig3", "figures/fig03_consolidation.png",
       "Consolidation curves: settlement δH [mm] of the 20 mm specimen against elapsed time t [s] "
       "(log scale), one curve per load on the 60 mm specimen (" +
           data_name(d) + "). As paper Fig. 3.",
       "Settlement against log time for each load", "consolidation"});

  render::SoftnessData soft;
  for (const fit::LoadResult& load : paper.loads) {
    render::XYSeries s{mass_label(load.mass_kg), {}, {}};
    for (const fit::SoftnessPoint& p : load.points) {
      s.x.push_back(p.dH_mid_mm);
      s.y.push_back(p.c_m_per_Pa_s);
    }
    soft.loads.push_back(std::move(s));
  }
  // The heaviest load's two asymptotes (dotted), as the paper draws them.
  const fit::LoadResult* heaviest = nullptr;
  for (const fit::LoadResult& load : paper.loads) {
    if (!heaviest || load.mass_kg > heaviest->mass_kg) heaviest = &load;
  }
  std::string heaviest_note;
  if (heaviest && std::isfinite(heaviest->right.slope) && std::isfinite(heaviest->left.slope)) {
    const double dHc = heaviest->dHc_mm.value;
    soft.fitted.push_back({"asymptotes, " + mass_label(heaviest->mass_kg), heaviest->right.slope,
                           heaviest->right.intercept,
                           std::isfinite(dHc) ? dHc : heaviest->right.dH_min_mm, 0.0});
    soft.fitted.push_back({"", heaviest->left.slope, heaviest->left.intercept,
                           heaviest->left.dH_min_mm - 0.3,
                           std::isfinite(dHc) ? dHc : heaviest->left.dH_max_mm});
    heaviest_note = " Dotted: the two asymptotes of the " + fmt("%g", heaviest->mass_kg) +
                    " kg data, crossing at δH_c = " + table_number(dHc) + " mm.";
  }
  const fit::VehicleEstimate& v = paper.vehicle;
  if (std::isfinite(v.dHc_mm.value)) {
    soft.vehicle.push_back(
        {"vehicle (paper method)", v.alpha.value, v.gamma_a.value, v.dHc_mm.value, 0.0});
    soft.vehicle.push_back(
        {"", v.beta.value, v.gamma_b.value, v.dHc_mm.value - 1.0, v.dHc_mm.value});
  }
  out.add(render::softness_figure(soft, {1200, 900}),
          {"5", "fig5", "figures/fig05_softness.png",
           "Softness coefficient c = −(1/P) dH/dt [m Pa⁻¹ s⁻¹] against settlement δH [mm], log "
           "scale, one "
           "point per reading interval." +
               heaviest_note +
               " Dashed: the vehicle asymptotes at P_v = " + fmt("%.0f", v.pressure_Pa) +
               " Pa from the paper method's quadratic P-laws. As paper Fig. 5.",
           "Softness coefficient against settlement, with asymptotes", "consolidation"});

  render::PLawData laws;
  laws.x_label = "P [kPa]";
  const char* labels[4] = {"\\alpha [mm^{-1}]", "\\beta [mm^{-1}]", "\\gamma_a", "\\gamma_b"};
  const double p_max = 1.1 * v.pressure_Pa;
  for (int k = 0; k < 4; ++k) {
    render::PLawPanel panel;
    panel.y_label = labels[k];
    for (const fit::LoadResult& load : paper.loads) {
      const fit::Estimate& e = k == 0   ? load.alpha
                               : k == 1 ? load.beta
                               : k == 2 ? load.gamma_a
                                        : load.gamma_b;
      panel.p.push_back(load.pressure_Pa / 1e3);
      panel.value.push_back(e.value);
      panel.sigma.push_back(e.sigma.value_or(0.0));
      panel.excluded.push_back(load.excluded);
    }
    if (k < static_cast<int>(paper.plaws.size())) {
      const fit::PressureLaw& law = paper.plaws[k];
      for (int i = 0; i <= 100; ++i) {
        const double P = p_max * i / 100.0;
        const double g[3] = {1.0, P, P * P};
        double value = 0, var = 0;
        for (int a = 0; a < 3; ++a) {
          value += law.coefficients_P[a] * g[a];
          if (law.covariance_P) {
            for (int b = 0; b < 3; ++b) var += g[a] * (*law.covariance_P)[a][b] * g[b];
          }
        }
        panel.fit_p.push_back(P / 1e3);
        panel.fit_value.push_back(value);
        if (law.covariance_P) {
          panel.fit_lo.push_back(value - std::sqrt(std::max(0.0, var)));
          panel.fit_hi.push_back(value + std::sqrt(std::max(0.0, var)));
        }
      }
    }
    const fit::Estimate& e = k == 0 ? v.alpha : k == 1 ? v.beta : k == 2 ? v.gamma_a : v.gamma_b;
    panel.vehicle_p = v.pressure_Pa / 1e3;
    panel.vehicle_value = e.value;
    panel.vehicle_sigma = e.sigma.value_or(0.0);
    laws.panels.push_back(std::move(panel));
  }
  std::string excluded;
  for (double m : d.config.fit.options.exclude_masses_kg)
    excluded += (excluded.empty() ? "" : ", ") + fmt("%g", m) + " kg";
  out.add(
      render::plaw_figure(laws, {1400, 1050}),
      {"6", "fig6", "figures/fig06_plaws.png",
       "Pressure dependence of the asymptote parameters (a) α [1/mm], (b) β [1/mm], (c) γ_a, "
       "(d) γ_b against P [kPa], paper method: per-load estimates ± 1σ, the quadratic fit weighted "
       "by "
       "those σ with its ±1σ band" +
           (excluded.empty() ? "" : ", the excluded load (" + excluded + ") open") +
           ", and the value at the vehicle pressure P_v = " + fmt("%.1f", v.pressure_Pa / 1e3) +
           " kPa with its delta-method σ. As paper Fig. 6.",
       "Four panels of fitted parameters against pressure with quadratic fits", "consolidation"});
}

bool sweep_is_lambda_b(const SweepOutcome& s) {
  return s.parameters.size() == 2 && s.parameters[0] == "wavelength_m" &&
         s.parameters[1] == "damping_kg_s";
}

int phase_index(sim::Phase p) {
  return p == sim::Phase::kCorrugated ? 0 : p == sim::Phase::kFlattened ? 1 : 2;
}

void phase_figures(const ReportData& d, FigureWriter& out) {
  const struct {
    const SweepOutcome* sweep;
    const char* number;
    const char* id;
    const char* file;
    const char* reading;
  } diagrams[] = {{&d.sweep_height, "8a", "fig8a", "figures/fig08a_phase_height.png",
                   "height H (the appendix's μ(H_j, P))"},
                  {&d.sweep_settlement, "8b", "fig8b", "figures/fig08b_phase_settlement.png",
                   "settlement H − H0 (the main text's c(δH, P))"}};
  for (const auto& diagram : diagrams) {
    const SweepOutcome& s = *diagram.sweep;
    if (!sweep_is_lambda_b(s)) continue;
    render::PhaseData phase;
    phase.category_labels = {"corrugated", "flattened", "marginal"};  // phase_index's order
    phase.x_label = "Damping b [kg s^{-1}]";
    phase.y_label = "Wavelength \\lambda [m]";
    phase.y_centres = s.axis_values[0];
    phase.x_centres = s.axis_values[1];
    for (const sim::SweepCell& cell : s.result.cells) {
      phase.category.push_back(phase_index(cell.phase));
    }
    for (const CaseRun& run : d.cases) {
      phase.marks.push_back({run.c.damping_kg_s, run.c.wavelength_m, run.name});
    }
    const auto& lam = s.axis_values[0];
    const auto& b = s.axis_values[1];
    out.add(
        render::phase_figure(phase, {1000, 900}),
        {diagram.number, diagram.id, diagram.file,
         std::string("Phase diagram in the λ–b plane with c's argument read as the ") +
             diagram.reading + ": " + std::to_string(lam.size()) + " × " +
             std::to_string(b.size()) + " runs of " + fmt("%g", d.config.solver.duration_s) +
             " s (" + sim::to_string(d.config.sweep.method) + "), λ = " + fmt("%g", lam.front()) +
             "–" + fmt("%g", lam.back()) + " m, b = " + fmt("%g", b.front()) + "–" +
             fmt("%g", b.back()) +
             " kg/s (log). Each cell is corrugated (G(t) never decreases), flattened (never "
             "increases) or "
             "marginal, by the rule of docs/model.md §2.4 d; phase.csv has each cell's growth "
             "ratio G(T)/G(0). "
             "Marked: the report's cases. As paper Fig. 8.",
         std::string("Phase diagram, wavelength against damping, ") + diagram.reading, "phase"});
  }
}

void profile_figures(const ReportData& d, FigureWriter& out, int& next_number) {
  for (const CaseRun& run : d.cases) {
    if (run.result.snapshots.empty()) continue;
    render::ProfileData profile;
    for (const sim::Snapshot& s : run.result.snapshots) {
      render::ProfileSnapshot p;
      p.title = minutes_label(s.t_s);
      p.x = s.x_m;
      for (double h : s.H_m) p.h.push_back(h * 1e3);
      for (double z : s.Z_m) p.z.push_back(z * 1e3);
      profile.snapshots.push_back(std::move(p));
    }
    // The paper's two cases keep the paper's numbers; others follow ours.
    const int number = run.name == "fig9" ? 9 : run.name == "fig10" ? 10 : next_number++;
    const std::string n = std::to_string(number);
    out.add(
        render::profile_figure(profile, {1400, 1050}),
        {n, "fig" + n,
         "figures/fig" + std::string(number < 10 ? "0" : "") + n + "_profiles_" + run.name + ".png",
         "Case \"" + run.name +
             "\": road surface H(x) (solid) and the vehicle's trajectory Z(x) (dashed) [mm] "
             "over one wavelength λ = " +
             fmt("%g", run.c.wavelength_m) + " m at the times shown; b = " +
             fmt("%g", run.c.damping_kg_s) + " kg/s, " + run.law + " softness, " +
             sim::to_string(run.solver.method) + ", " + std::to_string(run.solver.cells) +
             " cells. Phase: " + sim::to_string(run.result.phase) +
             " (G(T)/G(0) = " + table_number(run.result.growth_ratio) + ")." +
             (run.name == "fig9"    ? " As paper Fig. 9."
              : run.name == "fig10" ? " As paper Fig. 10."
                                    : ""),
         "Road and vehicle profiles at several times for case " + run.name, "profiles"});
  }
}

void check_figures(const ReportData& d, FigureWriter& out, int& next_number) {
  render::AmplitudeData amplitude;
  amplitude.y_label = "G(t) [mm]";
  for (const auto* list : {&d.cases, &d.cases_quasi}) {
    for (const CaseRun& run : *list) {
      if (run.outcome.failed) continue;
      render::XYSeries s{
          run.name + " (" + sim::to_string(run.solver.method) + ")", run.result.t_s, {}};
      for (double g : run.result.amplitude_m) s.y.push_back(g * 1e3);
      amplitude.series.push_back(std::move(s));
    }
  }
  std::string n = std::to_string(next_number++);
  out.add(render::amplitude_figure(amplitude, {1200, 900}),
          {n, "fig" + n, "figures/fig" + n + "_amplitude.png",
           "Corrugation amplitude G(t) = max H − min H [mm] (log scale) against road time t [s] "
           "for each case, "
           "with the configured solver (" +
               std::string(sim::to_string(d.config.solver.method)) + ") and with quasi-static.",
           "Amplitude against time for each case and solver", "checks"});

  if (!d.cases.empty() && !d.cases_quasi.empty() && !d.cases_quasi.front().outcome.failed) {
    const CaseRun& a = d.cases.front();
    const CaseRun& b = d.cases_quasi.front();
    render::SolverComparisonData cmp;
    cmp.x = a.result.t_s;
    for (double g : a.result.amplitude_m) cmp.a.push_back(g * 1e3);
    for (double g : b.result.amplitude_m) cmp.b.push_back(g * 1e3);
    cmp.a_label = sim::to_string(a.solver.method);
    cmp.b_label = sim::to_string(b.solver.method);
    cmp.x_label = "t [s]";
    cmp.y_label = "G(t) [mm]";
    n = std::to_string(next_number++);
    out.add(
        render::solver_comparison_figure(cmp, {1200, 1000}),
        {n, "fig" + n, "figures/fig" + n + "_solver_comparison.png",
         "Solver comparison on case \"" + a.name + "\" (λ = " + fmt("%g", a.c.wavelength_m) +
             " m, b = " + fmt("%g", a.c.damping_kg_s) + " kg/s): G(t) [mm] from " + cmp.a_label +
             " and " + cmp.b_label + ", and their difference relative to the largest G.",
         "Amplitude from two solvers and their relative difference", "checks"});
  }

  render::ComparisonData lin;
  lin.measured.label = "maccormack, 64 cells";
  lin.analytic.label = "linear theory σ(k)";
  for (const LinearCheck& row : d.linear) {
    if (!std::isfinite(row.maccormack_per_s)) continue;
    lin.measured.x.push_back(row.wavenumber);
    lin.measured.y.push_back(row.maccormack_per_s);
  }
  if (!d.linear.empty()) {
    // sigma(k) at the rows' softness and damping: sigma is mu times a shape in k, so the
    // first row's rate fixes mu.
    const LinearCheck& r0 = d.linear.front();
    const double g =
        r0.damping_kg_s / (2 * d.config.vehicle.mass_kg * d.config.vehicle.omega0_rad_s);
    auto shape = [g](double k) {
      const double k2 = k * k;
      return k2 * (1 - k2) / ((1 - k2) * (1 - k2) + 4 * g * g * k2);
    };
    for (int i = 0; i <= 200; ++i) {
      const double k = 0.3 + 1.4 * i / 200.0;
      lin.analytic.x.push_back(k);
      lin.analytic.y.push_back(r0.analytic_per_s / shape(r0.wavenumber) * shape(k));
    }
  }
  lin.x_label = "wavenumber k = 2\\pi v / (\\lambda \\omega_0)";
  lin.y_label = "growth rate \\sigma [s^{-1}]";
  n = std::to_string(next_number++);
  out.add(render::comparison_figure(lin, {1200, 900}),
          {n, "fig" + n, "figures/fig" + n + "_linear_theory.png",
           "Linear theory check: growth rate of G [1/s] with constant softness (α = β = 0, μ = "
           "2·10⁻³) and "
           "h0 = 10 μm, measured from runs of the full MacCormack scheme (points), against the "
           "analytic "
           "σ(k) of docs/model.md §2.6 (line), at b = " +
               fmt("%g", d.linear.empty() ? 0.0 : d.linear.front().damping_kg_s) +
               " kg/s. k < 1 (λ > 2πv/ω0 = " +
               fmt("%.3f", 2 * std::numbers::pi * d.config.vehicle.speed_m_s /
                               d.config.vehicle.omega0_rad_s) +
               " m) grows, k > 1 decays.",
           "Measured growth rates against linear theory", "checks"});

  out.add_image(render::spring_mass_sketch({1000, 750}),
                {"7", "fig7", "figures/fig07_spring_mass.png",
                 "The effective spring model: a vehicle of mass M on a spring of eigenfrequency ω0 "
                 "with damping "
                 "b, travelling at v over the road surface H(x, t); Z is the height of the mass. "
                 "As paper Fig. 7(b).",
                 "Sketch of the spring-mass model of the vehicle", "road"});
}

// ---------------------------------------------------------------- the page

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

const fit::Estimate& param_of(const fit::VehicleEstimate& v, int k) {
  return k == 0 ? v.alpha : k == 1 ? v.beta : k == 2 ? v.gamma_a : k == 3 ? v.gamma_b : v.dHc_mm;
}

double truth_of(const fit::TruthParameters& t, int k) {
  return k == 0   ? t.alpha_per_mm
         : k == 1 ? t.beta_per_mm
         : k == 2 ? t.gamma_a
         : k == 3 ? t.gamma_b
                  : t.dHc_mm;
}

// Table 1 of the paper, from the one place it is written (sim's default law); its δH_c is
// where the two lines cross (the paper prints it rounded, -9.23 mm).
double table1(int k) {
  const sim::SoftnessLaw t;
  const double values[5] = {t.alpha_per_mm, t.beta_per_mm, t.gamma_a, t.gamma_b,
                            (t.gamma_b - t.gamma_a) / (t.alpha_per_mm - t.beta_per_mm)};
  return values[k];
}
const char* const kVehicleParams[5] = {"α [1/mm]", "β [1/mm]", "γ_a", "γ_b", "δH_c [mm]"};
const char* const kVehicleKeys[5] = {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"};

std::string phase_counts(const SweepOutcome& s) {
  int n[3] = {0, 0, 0};
  for (const auto& c : s.result.cells) ++n[phase_index(c.phase)];
  return std::to_string(n[0]) + " corrugated, " + std::to_string(n[1]) + " flattened, " +
         std::to_string(n[2]) + " marginal";
}

const CaseRun* find_run(const std::vector<CaseRun>& runs, const std::string& name,
                        const std::string& law = "") {
  for (const CaseRun& r : runs) {
    if (r.name == name && (law.empty() || r.law == law)) return &r;
  }
  return nullptr;
}

double max_relative_difference(const sim::CaseResult& a, const sim::CaseResult& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.amplitude_m.size() && i < b.amplitude_m.size(); ++i) {
    worst = std::max(worst, std::fabs(b.amplitude_m[i] / a.amplitude_m[i] - 1));
  }
  return worst;
}

std::string figure_number(const std::vector<FigureEntry>& figures, const std::string& file_part) {
  for (const FigureEntry& e : figures) {
    if (e.file.find(file_part) != std::string::npos) return e.number;
  }
  return "?";
}

struct Finding {
  std::string heading, text;
  std::string measured;  // a measured time or speed-up: differs from run to run
};

// Every run or check of the report's own that failed, one "what: why" each.
std::vector<std::string> failures(const ReportData& d) {
  std::vector<std::string> out;
  for (const fit::MethodResult& m : d.fit.methods) {
    if (!m.failure.empty()) out.push_back("fit method " + m.name + ": " + m.failure);
  }
  for (const auto* list : {&d.cases_quasi, &d.cases_fitted}) {
    for (const CaseRun& run : *list) {
      if (run.outcome.failed) {
        out.push_back("case \"" + run.name + "\" (" + sim::to_string(run.solver.method) + ", " +
                      run.law + "): " + run.outcome.message);
      }
    }
  }
  for (const LinearCheck& r : d.linear) {
    if (r.outcome.failed) {
      out.push_back("linear-theory check at λ = " + table_number(r.wavelength_m) +
                    " m: " + r.outcome.message);
    }
  }
  if (d.heun.outcome.failed) out.push_back("heun-central check: " + d.heun.outcome.message);
  return out;
}

std::vector<Finding> findings(const ReportData& d, const std::vector<FigureEntry>& figures) {
  std::vector<Finding> out;
  const std::vector<std::string> failed = failures(d);
  if (!failed.empty()) {
    std::string text;
    for (const std::string& f : failed) text += (text.empty() ? "" : "; ") + f;
    out.push_back(
        {"Runs and checks that failed",
         fit::count_noun(static_cast<long>(failed.size()), "run or check", "runs or checks") +
             " of the report's own failed; the rest of the report stands without "
             "them: " +
             text + "."});
  }
  // The paper's cases.
  std::string cases;
  for (const CaseRun& run : d.cases) {
    cases += (cases.empty() ? "" : "; ") + std::string("\"") + run.name +
             "\" (λ = " + fmt("%g", run.c.wavelength_m) +
             " m, b = " + fmt("%g", run.c.damping_kg_s) + " kg/s) is " +
             sim::to_string(run.result.phase) +
             ", G(T)/G(0) = " + table_number(run.result.growth_ratio);
  }
  out.push_back({"The paper's cases", "With " + d.cases.front().law + " softness, " +
                                          sim::to_string(d.config.solver.method) + ", " +
                                          fmt("%g", d.config.solver.duration_s) +
                                          " s of road time: " + cases +
                                          ". The paper reports b = 2.0·10⁴ kg/s corrugated and b = "
                                          "1.0·10⁵ kg/s flattened at λ = 1.0 m."});
  out.push_back({"Two readings of c's argument",
                 "The paper's main text writes c(δH, P) with δH = H − H0, its appendix μ(H_j, P). "
                 "With the height "
                 "reading the phase diagram (Fig. 8a) has " +
                     phase_counts(d.sweep_height) +
                     " cells; with the settlement reading (Fig. 8b) " +
                     phase_counts(d.sweep_settlement) +
                     ". Only the height reading reproduces the paper's stated outcome at λ = 1 m, "
                     "b = 1.0·10⁵ kg/s "
                     "(see docs/model.md §2.4 a); the report's configuration uses \"" +
                     std::string(d.config.road.softness_argument == sim::SoftnessArgument::kHeight
                                     ? "height"
                                     : "settlement") +
                     "\"."});
  // Appendix scheme.
  out.push_back(
      {"The appendix's scheme",
       d.heun.blew_up
           ? "Heun's method with central differences (appendix B, as printed) is unstable for "
             "advection: run on case \"" +
                 d.cases.front().name + "\", " + d.heun.message +
                 ". The report's runs use MacCormack, as the paper's text says."
       : d.heun.outcome.failed
           ? "The heun-central check could not be run: " + d.heun.outcome.message
           : "heun-central did not blow up within " + fmt("%g", d.heun.duration_s) +
                 " s: " + d.heun.message});
  // Solver agreement.
  std::string agree, speed;
  for (const CaseRun& run : d.cases) {
    const CaseRun* q = find_run(d.cases_quasi, run.name);
    if (q && q->outcome.failed) {
      agree += (agree.empty() ? "" : "; ") + std::string("\"") + run.name +
               "\": the quasi-static run failed (" + q->outcome.message + ")";
    } else if (q) {
      agree += (agree.empty() ? "" : "; ") + std::string("\"") + run.name +
               "\": largest relative difference in G " +
               fmt("%.2g", 100 * max_relative_difference(run.result, q->result)) + " %";
      const double ratio =
          q->result.stats.wall_s > 0 ? run.result.stats.wall_s / q->result.stats.wall_s : 0;
      speed += (speed.empty() ? "" : ", ") + fmt("%.0f", ratio) + "×";
    }
  }
  out.push_back({"The fast solver",
                 "quasi-static (Z as the exact periodic response to H, H by adaptive "
                 "Dormand–Prince) against " +
                     std::string(sim::to_string(d.config.solver.method)) +
                     " over the whole run: " + agree + ". Measured speed-up in wall time: ",
                 speed + "."});
  // Linear theory.
  double worst_mac = 0, worst_quasi = 0;
  for (const LinearCheck& r : d.linear) {
    if (r.outcome.failed) continue;
    worst_mac = std::max(worst_mac, std::fabs(r.maccormack_per_s / r.analytic_per_s - 1));
    worst_quasi = std::max(worst_quasi, std::fabs(r.quasi_static_per_s / r.analytic_per_s - 1));
  }
  out.push_back({"Linear theory",
                 "With constant softness and a 10 μm amplitude, the measured growth rate of G "
                 "matches the analytic σ "
                 "to within " +
                     fmt("%.2g", 100 * worst_mac) + " % (MacCormack, 64 cells) and " +
                     fmt("%.2g", 100 * worst_quasi) + " % (quasi-static) over " +
                     std::to_string(d.linear.size()) + " wavelengths, growing and decaying (Fig. " +
                     figure_number(figures, "linear_theory") +
                     "). MacCormack's largest errors lie next to the resonance k = 1, where σ "
                     "changes fastest with k and the scheme's dispersion at 64 cells matters most; "
                     "away from it they are about 1 %."});
  // Fitted laws.
  std::string fitted;
  for (const CaseRun& run : d.cases_fitted) {
    fitted += (fitted.empty() ? "" : "; ") + std::string("\"") + run.name + "\" with " + run.law +
              ": " +
              (run.outcome.failed ? "the run failed (" + run.outcome.message + ")"
                                  : sim::to_string(run.result.phase) + std::string(" (") +
                                        table_number(run.result.growth_ratio) + ")");
  }
  if (!fitted.empty()) {
    out.push_back({"The fitted vehicle laws in the road model",
                   "The cases run again (quasi-static) with each fit method's vehicle law instead "
                   "of Table 1: " +
                       fitted + "."});
  }
  // Extrapolation.
  const fit::MethodResult& paper = paper_method(d);
  if (paper.vehicle.beta.sigma) {
    std::string other;
    for (const fit::MethodResult& m : d.fit.methods) {
      if (m.name != fit::kMethodPaper && m.vehicle.beta.sigma) {
        other = " The " + m.name + " fit gives β = " + with_sigma(m.vehicle.beta) +
                " /mm and γ_b = " + with_sigma(m.vehicle.gamma_b) + ".";
      }
    }
    out.push_back({"How sure the vehicle law is",
                   "The paper's recipe extrapolates a quadratic in P to P_v, about three times the "
                   "largest load: β = " +
                       with_sigma(paper.vehicle.beta) + " /mm and γ_b = " +
                       with_sigma(paper.vehicle.gamma_b) + " (delta method)." + other +
                       (paper.monte_carlo && paper.vehicle.dHc_mm.sigma
                            ? " For δH_c at P_v the delta method gives ±" +
                                  uncertainty(*paper.vehicle.dHc_mm.sigma) +
                                  " mm, but the Monte-Carlo spread is " +
                                  uncertainty(paper.monte_carlo->sigma[4]) + " mm (robust " +
                                  uncertainty(paper.monte_carlo->sigma_robust[4]) +
                                  " mm): δH_c = (γ_b − γ_a)/(α − β) is far from linear where β is "
                                  "this uncertain, so its "
                                  "delta-method σ is overconfident for the paper method."
                            : std::string()) +
                       " The delta-method σ and the Monte-Carlo spread differ for a reason: the "
                       "residual scatter also "
                       "holds the misfit of straight lines to curved data, which noise alone does "
                       "not, and adjacent "
                       "softness points share a reading."});
  }
  return out;
}

json estimate_json(const fit::Estimate& e) {
  return {{"value", e.value}, {"sigma", e.sigma ? json(*e.sigma) : json(nullptr)}};
}

}  // namespace

std::string table_number(double value) {
  if (!std::isfinite(value)) return "n/a";
  return fmt("%.4g", value);
}

void write_report_files(ReportData& d, const ReportOptions& options, const std::string& dir,
                        double elapsed_s) {
  FigureWriter figures(dir, options.single_file);
  consolidation_figures(d, figures);
  phase_figures(d, figures);
  int next_number = 11;
  profile_figures(d, figures, next_number);
  check_figures(d, figures, next_number);

  // data/
  const fs::path data_dir = fs::path(dir) / "data";
  fs::create_directories(data_dir / "cases");
  write_file_atomic((data_dir / "fit.json").string(), d.fit_json);
  for (const CaseRun& run : d.cases) {
    write_file_atomic((data_dir / "cases" / (run.name + ".json")).string(),
                      sim::case_to_json(d.config.vehicle, d.config.road, run.softness, run.solver,
                                        run.c, run.result)
                              .dump(1) +
                          "\n");
  }
  // Each map is labelled with the reading it was computed with, whatever the configuration's.
  Config height = d.config, settlement = d.config;
  height.road.softness_argument = sim::SoftnessArgument::kHeight;
  settlement.road.softness_argument = sim::SoftnessArgument::kSettlement;
  write_file_atomic((data_dir / "phase.csv").string(), phase_csv(height, d.sweep_height));
  write_file_atomic((data_dir / "phase.json").string(), phase_json(height, d.sweep_height));
  write_file_atomic((data_dir / "phase_settlement.csv").string(),
                    phase_csv(settlement, d.sweep_settlement));
  write_file_atomic((data_dir / "config.toml").string(), d.config.effective_toml + "\n");

  d.timings.emplace_back("total", elapsed_s);

  // summary.json
  json summary;
  const Provenance& p = d.provenance;
  summary["versions"] = {{"program", p.program_version},     {"git_commit", p.git_commit},
                         {"git_dirty", p.git_dirty},         {"ceres", p.ceres_version},
                         {"mesa_renderer", p.mesa_renderer}, {"gl_version", p.gl_version},
                         {"freetype", p.freetype_version},   {"gl_backend", p.gl_backend}};
  summary["built_utc"] = p.built_utc;
  summary["config_sha256"] = d.config.sha256;
  json timings = json::object();
  for (const auto& [stage, s] : d.timings) timings[stage] = s;
  summary["timings"] = timings;
  json figs = json::array();
  for (const FigureEntry& e : figures.entries()) {
    figs.push_back({{"file", e.file},
                    {"number", e.number},
                    {"caption", e.caption},
                    {"pixel_sha256", e.sha256},
                    {"width", e.width},
                    {"height", e.height}});
  }
  summary["figures"] = figs;
  json cases = json::array();
  for (const auto* list : {&d.cases, &d.cases_quasi, &d.cases_fitted}) {
    for (const CaseRun& run : *list) {
      json entry = {{"name", run.name},
                    {"solver", sim::to_string(run.solver.method)},
                    {"softness", run.law},
                    {"status", run.outcome.status()}};
      if (run.outcome.failed) {
        entry["message"] = run.outcome.message;
        entry["phase"] = nullptr;
        entry["growth_ratio"] = nullptr;
      } else {
        entry["phase"] = sim::to_string(run.result.phase);
        entry["growth_ratio"] = run.result.growth_ratio;
      }
      cases.push_back(entry);
    }
  }
  summary["cases"] = cases;
  json vehicle;
  vehicle["pressure_Pa"] = paper_method(d).vehicle.pressure_Pa;
  json table1 = json::object();
  for (int k = 0; k < 5; ++k) table1[kVehicleKeys[k]] = report::table1(k);
  vehicle["table1"] = table1;
  if (d.fit.truth) {
    json truth = json::object();
    for (int k = 0; k < 5; ++k) truth[kVehicleKeys[k]] = truth_of(d.fit.truth->vehicle, k);
    vehicle["truth"] = truth;
  }
  json methods = json::object();
  for (const fit::MethodResult& m : d.fit.methods) {
    json entry = {{"status", m.failure.empty() ? "ok" : "failed"}, {"fit_status", m.status}};
    if (!m.failure.empty()) entry["message"] = m.failure;
    for (int k = 0; k < 5; ++k) {
      json e = estimate_json(param_of(m.vehicle, k));
      if (m.monte_carlo) e["monte_carlo_sigma"] = m.monte_carlo->sigma[k];
      entry[kVehicleKeys[k]] = e;
    }
    methods[m.name] = entry;
  }
  vehicle["methods"] = methods;
  summary["vehicle"] = vehicle;
  json phases = json::object();
  phases["height"] = phase_counts(d.sweep_height);
  phases["settlement"] = phase_counts(d.sweep_settlement);
  summary["phase_diagrams"] = phases;
  summary["heun_central"] = {{"status", d.heun.outcome.status()},
                             {"blew_up", d.heun.blew_up},
                             {"message", d.heun.message}};
  json linear = json::array();
  for (const LinearCheck& r : d.linear) {
    auto rate = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json entry = {{"wavelength_m", r.wavelength_m},
                  {"damping_kg_s", r.damping_kg_s},
                  {"status", r.outcome.status()},
                  {"analytic_per_s", r.analytic_per_s},
                  {"maccormack_per_s", rate(r.maccormack_per_s)},
                  {"quasi_static_per_s", rate(r.quasi_static_per_s)}};
    if (r.outcome.failed) entry["message"] = r.outcome.message;
    linear.push_back(entry);
  }
  summary["linear_theory"] = linear;

  // index.html
  using kainjow::mustache::data;
  data view;
  view.set("title",
           "Corrugation of an unpaved road surface under vehicle weight — regenerated and checked");
  view.set("subtitle",
           "The figures of Matsuyama, Tanaka, Sato and Shima, computed anew by washboard, with the "
           "checks the paper could not make.");
  view.set("version", p.program_version);
  view.set("built", p.built_utc);
  view.set("config_name", d.config.source_file.empty()
                              ? "built-in defaults"
                              : fs::path(d.config.source_file).filename().string());
  view.set("config_sha256_short", d.config.sha256.substr(0, 16));
  view.set("data_description",
           d.fit.synthetic
               ? "synthetic (" + data_name(d) +
                     ", generated by washboard synth from the recipe of docs/model.md §4: the "
                     "paper's measurements are not published)"
               : "measurements from " + data_name(d));
  data finding_list{data::type::list};
  for (const Finding& f : findings(d, figures.entries())) {
    data item;
    item.set("heading", f.heading);
    item.set("text", f.text);
    item.set("measured", f.measured);
    finding_list << item;
  }
  view.set("findings", finding_list);
  view.set("figures_consolidation", figures.group("consolidation"));
  view.set("figures_road", figures.group("road"));
  view.set("figures_phase", figures.group("phase"));
  view.set("figures_profiles", figures.group("profiles"));
  view.set("figures_checks", figures.group("checks"));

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
  view.set("vehicle_note",
           "Table 1 is the paper's estimate from its (unpublished) measurements; the synthetic "
           "truth is the law "
           "the shipped data were generated from; each method's estimate comes from those data. σ "
           "(delta) is "
           "propagated from the fit covariances; σ (Monte Carlo) is the spread over re-fits of " +
               fit::count_noun(d.config.fit.options.monte_carlo_realisations, "noise realisation") +
               " of the synthetic recipe.");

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

  view.set(
      "provenance",
      text_list({{"program", "washboard " + p.program_version},
                 {"git commit", p.git_commit + (p.git_dirty ? " (tree dirty)" : " (clean)")},
                 {"Ceres Solver", p.ceres_version},
                 {"GL renderer", p.mesa_renderer + " (" + p.gl_version + ", " + p.gl_backend + ")"},
                 {"FreeType", p.freetype_version},
                 {"machine", p.machine},
                 {"configuration SHA-256", d.config.sha256},
                 {"data", data_name(d) + " (SHA-256 " + d.data_sha256 + ")"},
                 {"built (UTC)", p.built_utc}},
                "key", "value"));
  std::vector<std::pair<std::string, std::string>> timing_rows;
  for (const auto& [stage, s] : d.timings) timing_rows.emplace_back(stage, fmt("%.3f", s));
  view.set("timings", text_list(timing_rows, "stage", "seconds"));
  view.set("config_text", d.config.effective_toml);

  kainjow::mustache::mustache page{std::string(templates::index_html)};
  if (!page.is_valid()) throw std::logic_error("report template: " + page.error_message());
  const std::string html = page.render(view);
  if (!page.is_valid()) throw std::logic_error("report template: " + page.error_message());
  write_file_atomic((fs::path(dir) / "index.html").string(), html);
  write_file_atomic((fs::path(dir) / "summary.json").string(), summary.dump(1) + "\n");
}

}  // namespace washboard::report
