#include "report/figure_data.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/figures.h"
#include "report/detail/drawn_by.h"
#include "report/contact.h"
#include "report/grading.h"
#include "report/number_format.h"
#include "report/onset.h"
#include "sim/linear_theory.h"
#include "sim/run_plan.h"

namespace washboard::report {
namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

std::string minutes_label(double t_s) {
  if (t_s == 0) return "t = 0";
  if (t_s < 60) return "t = " + fmt("%g", t_s) + " s";
  if (t_s < 3600 || std::fmod(t_s, 3600) != 0) return "t = " + fmt("%g", t_s / 60) + " min";
  return "t = " + fmt("%g", t_s / 3600) + " h";
}

std::string mass_label(double m) {
  return "M = " + fmt("%g", m) + " kg";
}

using detail::drawn_by;

void consolidation_figures(const Facts& d, std::vector<FigureSpec>& out) {
  const fit::MethodResult& paper = paper_method(d);
  render::ConsolidationData curves;
  curves.x_label = "Elapsed time t [min]";  // minutes, as the road figures' times
  curves.y_label = "Settlement \\delta H [mm]";
  for (const fit::LoadResult& load : paper.loads) {
    render::XYSeries s{mass_label(load.mass_kg), {}, {}};
    for (const fit::Reading& r : load.readings) {
      s.x.push_back(r.time_s / 60);
      s.y.push_back(r.settlement_mm);
    }
    curves.loads.push_back(std::move(s));
  }
  out.push_back(
      {"3", "fig3", "figures/fig03_consolidation.png",
       "Consolidation curves: settlement δH [mm] of the " +
           fmt("%g", 1e3 * d.fit.specimen_height_m) +
           " mm specimen against elapsed time t [min] (log scale), one curve per load on the " +
           fmt("%g", 1e3 * d.fit.specimen_diameter_m) + " mm specimen (" + d.data_name +
           "). As paper Fig. 3.",
       "Settlement against log time for each load", "consolidation",
       drawn_by(render::consolidation_figure, std::move(curves), {1200, 900})});

  render::SoftnessData soft;
  soft.x_label = "\\delta H [mm]";
  soft.y_label = "c [m Pa^{-1} s^{-1}]";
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
  out.push_back(
      {"5", "fig5", "figures/fig05_softness.png",
       "Softness coefficient c = −(1/P) dH/dt [m Pa⁻¹ s⁻¹] against settlement δH [mm], log "
       "scale, one point per reading interval." +
           heaviest_note +
           " Dashed: the vehicle asymptotes at P_v = " + fmt("%.0f", v.pressure_Pa) +
           " Pa from the paper method's quadratic P-laws. As paper "
           "Fig. 5.",
       "Softness coefficient against settlement, with asymptotes", "consolidation",
       drawn_by(render::softness_figure, std::move(soft), {1200, 900})});

  render::PLawData laws;
  laws.vehicle_label = "vehicle";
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
        const fit::Estimate at = fit::evaluate(law, P);
        panel.fit_p.push_back(P / 1e3);
        panel.fit_value.push_back(at.value);
        if (at.sigma) {
          panel.fit_lo.push_back(at.value - *at.sigma);
          panel.fit_hi.push_back(at.value + *at.sigma);
        }
      }
    }
    const fit::Estimate& e = param_of(v, k);
    panel.vehicle_p = v.pressure_Pa / 1e3;
    panel.vehicle_value = e.value;
    panel.vehicle_sigma = e.sigma.value_or(0.0);
    laws.panels.push_back(std::move(panel));
  }
  std::string excluded;
  for (double m : d.settings.fit.exclude_masses_kg)
    excluded += (excluded.empty() ? "" : ", ") + fmt("%g", m) + " kg";
  out.push_back(
      {"6", "fig6", "figures/fig06_plaws.png",
       "Pressure dependence of the asymptote parameters (a) α [1/mm], (b) β [1/mm], (c) γ_a, "
       "(d) γ_b against P [kPa], paper method: per-load estimates ± 1σ, the quadratic fit "
       "weighted by those σ with its ±1σ band" +
           (excluded.empty() ? "" : ", the excluded load (" + excluded + ") open") +
           ", and the value at the vehicle pressure P_v = " + fmt("%.1f", v.pressure_Pa / 1e3) +
           " kPa with its delta-method σ. As paper Fig. 6.",
       "Four panels of fitted parameters against pressure with quadratic fits", "consolidation",
       drawn_by(render::plaw_figure, std::move(laws), {1400, 1050})});
}

bool sweep_is_lambda_b(const PhaseMap& s) {
  return s.parameters.size() == 2 && s.parameters[0] == "wavelength_m" &&
         s.parameters[1] == "damping_kg_s";
}

int phase_index(sim::Phase p) {
  return static_cast<int>(p);
}  // corrugated, flattened, ...

// "λ = 0.4–2 m" with " (log)" when the axis is log-spaced.
std::string axis_range(const PhaseMap& s, int axis, const char* symbol, const char* unit) {
  const std::vector<double>& v = s.axis_values[axis];
  const bool log = axis < static_cast<int>(s.spacing.size()) && s.spacing[axis] == "log";
  return std::string(symbol) + " = " + fmt("%g", v.front()) + "–" + fmt("%g", v.back()) + " " +
         unit + (log ? " (log)" : "");
}

// The map's labels with its checks applied (facts.h), else its runs' phases.
std::vector<int> label_categories(const PhaseMap& s) {
  std::vector<int> out;
  if (s.labels.size() == s.result.cells.size()) {
    for (sim::Phase p : s.labels) out.push_back(phase_index(p));
  } else {
    for (const sim::SweepCell& cell : s.result.cells) out.push_back(phase_index(cell.phase));
  }
  return out;
}

// The percentile of |log10| of the trend maps' ratio the colour scale ends at: the scale
// follows the map's own values (a flattening of two decades and a growth of 2 % need
// different scales), and the few most extreme cells do not set it alone.
constexpr double kTrendPercentile = 98;

// The trend maps' colour range: the kTrendPercentile-th percentile of the finite |values|
// (nearest rank), rounded up to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten so that
// the bar ends at a round number; 1 when no value is finite and non-zero.
double trend_limit(const std::vector<double>& values) {
  std::vector<double> a;
  for (double v : values)
    if (std::isfinite(v) && v != 0) a.push_back(std::abs(v));
  if (a.empty()) return 1;
  std::sort(a.begin(), a.end());
  const std::size_t rank =
      static_cast<std::size_t>(std::ceil(kTrendPercentile / 100 * static_cast<double>(a.size())));
  const double q = a[std::clamp<std::size_t>(rank, 1, a.size()) - 1];
  const double decade = std::pow(10.0, std::floor(std::log10(q)));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * decade >= q * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

struct Diagram {
  const PhaseMap* sweep;
  const char *number, *id, *file;
  const char *trend_number, *trend_id, *trend_file;
  const char* reading;
  const char* title;  // over the panel: which reading of c's argument
};

void phase_figure(const Facts& d, const Diagram& diagram, std::vector<FigureSpec>& out) {
  const PhaseMap& s = *diagram.sweep;
  render::PhaseData phase;
  phase.category_labels = {"corrugated", "flattened", "marginal"};  // phase_index's order
  phase.x_label = "Damping b [kg s^{-1}]";
  phase.y_label = "Wavelength \\lambda [m]";
  phase.y_centres = s.axis_values[0];
  phase.x_centres = s.axis_values[1];
  phase.category = label_categories(s);
  const bool undetermined = std::count(phase.category.begin(), phase.category.end(), 3) > 0;
  if (undetermined) phase.category_labels.push_back("undetermined");
  for (const CaseRun& run : d.cases) {
    phase.marks.push_back({run.c.damping_kg_s, run.c.wavelength_m, run.name});
  }
  phase.title = diagram.title;
  const std::vector<std::size_t> outside = outside_quasi_static_domain(s, d.settings.vehicle);
  const double domain_b =
      s.quasi_static_min_gamma * 2 * d.settings.vehicle.mass_kg * d.settings.vehicle.omega0_rad_s;
  std::string domain;
  if (!outside.empty()) {
    phase.vlines.push_back({domain_b, "Γ = " + fmt("%.2g", s.quasi_static_min_gamma)});
    phase.vlines_label = "quasi-static trusted to its right";
    domain = ". Dotted: Γ = " + fmt("%.2g", s.quasi_static_min_gamma) +
             " (b = " + fmt("%.3g", domain_b) + " kg/s); the " + std::to_string(outside.size()) +
             " of " + std::to_string(s.result.cells.size()) +
             " cells left of it lie below the Γ under which the quasi-static solver and "
             "MacCormack can part by more than the phase rule's tolerance (docs/model.md "
             "§2.4 c), " +
             std::to_string(checked_among(s.solvers, outside)) + " of them checked with " +
             s.solvers.what;
  }
  out.push_back(
      {diagram.number, diagram.id, diagram.file,
       std::string("Phase diagram in the λ–b plane with c's argument read as the ") +
           diagram.reading + ": " + std::to_string(s.axis_values[0].size()) + " × " +
           std::to_string(s.axis_values[1].size()) + " runs of " +
           fmt("%g", d.settings.solver.duration_s) + " s (" +
           sim::to_string(d.settings.sweep_method) + ", " + grid_description(d.settings) + "), " +
           axis_range(s, 0, "λ", "m") + ", " + axis_range(s, 1, "b", "kg/s") +
           ". Each cell is corrugated (G(t) never falls, beyond the rule's tolerance), "
           "flattened (never rises) or marginal, by the rule of docs/model.md §2.4 d" +
           (undetermined ? "; undetermined where the grid refined by 2 or the other solver "
                           "gives another label"
                         : "") +
           "; phase.csv has each cell's growth ratio G(T)/G(0). Marked: the report's cases" +
           domain + ". As paper Fig. 8.",
       std::string("Phase diagram, wavelength against damping, ") + diagram.reading, "phase",
       drawn_by(render::phase_figure, std::move(phase), {1000, 900})});
}

// The continuous companion: log10 of the change the phase rule looks at, G(T)/G(0) under the
// paper's rule (from t = 0) and G(T)/G(t_1) under after_first_minute, over the map; the
// labels' boundaries over it, and the resonance harmonics lambda = n 2 pi v / omega0.
void trend_figure(const Facts& d, const Diagram& diagram, std::vector<FigureSpec>& out) {
  const PhaseMap& s = *diagram.sweep;
  const bool from_zero = d.settings.solver.phase_rule.start == sim::PhaseStart::kPaper;
  const std::string ratio = from_zero ? "G(T)/G(0)" : "G(T)/G(t_1)";
  render::PhaseData trend;
  trend.x_label = "Damping b [kg s^{-1}]";
  trend.y_label = "Wavelength \\lambda [m]";
  trend.y_centres = s.axis_values[0];
  trend.x_centres = s.axis_values[1];
  trend.category = label_categories(s);
  for (const sim::SweepCell& cell : s.result.cells) {
    const double r = from_zero ? cell.growth_ratio : cell.trend_ratio;
    trend.shade.push_back(r > 0 ? std::log10(r) : std::numeric_limits<double>::quiet_NaN());
  }
  trend.shade_label = "log_{10} " + ratio;
  trend.shade_limit = trend_limit(trend.shade);
  std::size_t beyond = 0, finite = 0, pale = 0;
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (double v : trend.shade) {
    if (!std::isfinite(v)) continue;
    ++finite;
    beyond += std::abs(v) > trend.shade_limit;
    pale += std::abs(v) < 0.1 * trend.shade_limit;  // within the palest tenth of each side
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
  }
  trend.title = diagram.title;
  trend.boundary_label = "phase boundaries (Fig. " + std::string(diagram.number) + ")";
  trend.lines_label = "resonance harmonics";
  const double resonance = sim::resonance_wavelength_m(d.settings.vehicle);
  for (int n = 1; n <= 3; ++n) {
    trend.lines.push_back({n * resonance, "n = " + std::to_string(n)});
  }
  const std::string limit = fmt("%g", trend.shade_limit);
  // What the scale hides: a growth of a per cent is white beside a flattening of decades.
  const std::string span =
      finite == 0
          ? std::string()
          : "The cells span log10 " + ratio + " = " + fmt("%.3g", lowest) + " to " +
                fmt("%+.3g", highest) + " (" + ratio + " = " + fmt("%.3g", std::pow(10.0, lowest)) +
                " to " + fmt("%.4g", std::pow(10.0, highest)) + "); " + std::to_string(pale) +
                " of them change by less than a tenth of the scale (|log10| < " +
                fmt("%g", 0.1 * trend.shade_limit) +
                ") and are drawn near white, whatever their label. ";
  out.push_back(
      {diagram.trend_number, diagram.trend_id, diagram.trend_file,
       std::string("The phase diagram with c's argument read as the ") + diagram.reading +
           ", as a continuous quantity: log10 of " + ratio + ", the change the " +
           (from_zero ? "paper's phase rule (from t = 0)" : "after_first_minute phase rule") +
           " looks at, as the labels do (blue: the road flattened, red: it grew, white: no "
           "change), the phase "
           "boundaries of Fig. " +
           diagram.number + " drawn over it. The colour scale spans ±" + limit + " (a factor " +
           fmt("%.3g", std::pow(10.0, trend.shade_limit)) + "): the " +
           fmt("%g", kTrendPercentile) + "th percentile of the cells' |log10 " + ratio +
           "| rounded up to a round number; " + std::to_string(beyond) + " of " +
           std::to_string(finite) + " cells lie beyond it and take the end colours. " + span +
           "Dashed: the resonance harmonics "
           "λ = n·2πv/ω0 (n = 1, 2, 3; 2πv/ω0 = " +
           fmt("%.3g", resonance) + " m), where the road's n-th harmonic meets the resonance.",
       "Growth " + ratio + " over the phase diagram, " + diagram.reading, "trend",
       drawn_by(render::phase_figure, std::move(trend), {1000, 900})});
}

void phase_figures(const Facts& d, std::vector<FigureSpec>& out) {
  const Diagram diagrams[] = {
      {&d.sweep_height, "8a", "fig8a", "figures/fig08a_phase_height.png", "8c", "fig8c",
       "figures/fig08c_trend_height.png", "height H (the appendix's μ(H_j, P))",
       "c read at the height H"},
      {&d.sweep_settlement, "8b", "fig8b", "figures/fig08b_phase_settlement.png", "8d", "fig8d",
       "figures/fig08d_trend_settlement.png", "settlement H − H0 (the main text's c(δH, P))",
       "c read at the settlement H \xE2\x88\x92 H_0"}};
  for (const Diagram& diagram : diagrams) {
    if (sweep_is_lambda_b(*diagram.sweep)) phase_figure(d, diagram, out);
  }
  for (const Diagram& diagram : diagrams) {
    if (sweep_is_lambda_b(*diagram.sweep)) trend_figure(d, diagram, out);
  }
}

// The fit's doubt over the λ–b plane (docs/model.md §3.2): P(corrugated) over the sampled
// vehicle laws of each fit method, the estimate's phase boundaries drawn over it.
void uncertainty_figures(const Facts& d, std::vector<FigureSpec>& out) {
  const Uncertainty& u = d.uncertainty;
  if (!u.ran) return;
  const char* letters = "efgh";
  int index = 0;
  for (const UncertaintyMethod& m : u.methods) {
    if (m.outcome.failed || index >= 4) continue;
    render::PhaseData map;
    map.x_label = "Damping b [kg s^{-1}]";
    map.y_label = "Wavelength \\lambda [m]";
    map.y_centres = u.axis_values[0];
    map.x_centres = u.axis_values[1];
    int uncertain = 0;
    for (std::size_t k = 0; k < m.point.size(); ++k) {
      map.category.push_back(phase_index(m.point[k]));
      const Probability p = probability(m.cells[k][0], m.samples - m.failed[k]);
      map.shade.push_back(p.p);
      uncertain += p.p > 0 && p.p < 1;
    }
    map.shade_label = "P(corrugated)";
    map.title = m.method + " fit";
    map.boundary_label = "the estimate's phase boundaries";
    map.shade_limit = 1;
    map.sequential = true;
    for (const CaseRun& run : d.cases) {
      map.marks.push_back({run.c.damping_kg_s, run.c.wavelength_m, run.name});
    }
    const std::string number = std::string("8") + letters[index++];
    const std::string source =
        u.source == "monte-carlo" ? "its first " + std::to_string(m.samples) + " Monte-Carlo refits"
                                  : std::to_string(m.samples) +
                                        " draws from the normal of its estimate and delta-method "
                                        "covariance (seed " +
                                        std::to_string(u.seed) + ")";
    out.push_back(
        {number, "fig" + number, "figures/fig0" + number + "_uncertainty_" + m.method + ".png",
         "How sure the phase map is of each cell under the " + m.method +
             " fit's uncertainty: the fraction of sampled vehicle laws (" + source +
             ") for which the cell is corrugated, on " + std::to_string(u.axis_values[0].size()) +
             " × " + std::to_string(u.axis_values[1].size()) + " cells (" +
             sim::to_string(u.method) + ", c's argument read as the " + reading_name(u.reading) +
             "); lines: the boundaries of the phases the estimate itself gives. " +
             std::to_string(uncertain) + " of " + std::to_string(m.point.size()) +
             " cells are neither always nor never corrugated. data/phase_uncertainty.csv has "
             "each cell's probabilities with their binomial standard errors.",
         "Probability of corrugation over the phase diagram, " + m.method + " fit", "phase",
         drawn_by(render::phase_figure, std::move(map), {1000, 900})});
  }
}

// The mixed-traffic example: G(T)/G(0) of each case against the heavy class's share, one
// line per case and fit method.
void traffic_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const MixedTraffic& t = d.traffic;
  if (!t.ran) return;
  render::LinesPanel panel;
  panel.log_y = true;
  panel.x_label = "Share of the " + t.heavy_name + " in the loading time";
  panel.y_label = "G(T)/G(0)";
  for (const TrafficMethod& m : t.methods) {
    if (m.outcome.failed) continue;
    for (std::size_t i = 0; i < t.case_names.size(); ++i) {
      render::XYSeries line;
      line.label = t.case_names[i] + ", " + m.method + " fit";
      for (const TrafficRun& r : m.cases[i]) {
        if (r.outcome.failed || !(r.growth_ratio > 0)) continue;
        line.x.push_back(r.share);
        line.y.push_back(r.growth_ratio);
      }
      if (!line.x.empty()) panel.lines.push_back(std::move(line));
    }
  }
  if (panel.lines.empty()) return;
  const std::string n = std::to_string(next_number++);
  out.push_back({n, "fig" + n, "figures/fig" + n + "_mixed_traffic.png",
                 "Mixed traffic: G(T)/G(0) after " + fmt("%g", d.settings.solver.duration_s) +
                     " s against the share of the loading time under a " + t.heavy_name + " (" +
                     fmt("%g", t.heavy.mass_kg) + " kg on " + fmt("%g", t.heavy.contact_area_m2) +
                     " m², " + fmt("%g", t.heavy.speed_m_s) +
                     " m/s, ω0 = " + fmt("%g", t.heavy.omega0_rad_s) +
                     " rad/s, b = " + prose_number(t.heavy_damping_kg_s) +
                     " kg/s), the rest the configured vehicle at the case's damping; each class's "
                     "softness law that fit's P-laws at its own pressure (" +
                     fmt("%.0f", t.car_pressure_Pa) + " and " + fmt("%.0f", t.heavy_pressure_Pa) +
                     " Pa); " + sim::to_string(t.method) + " (docs/model.md §2.9).",
                 "Growth of the corrugation against the share of heavier vehicles", "traffic",
                 drawn_by(render::panels_figure, std::vector<render::LinesPanel>{std::move(panel)},
                          {1200, 900})});
}

void profile_figures(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  for (const CaseRun& run : d.cases) {
    if (run.result.snapshots.empty()) continue;
    render::ProfileData profile;
    profile.x_label = "x [m]";
    profile.y_label = "Height [mm]";
    profile.h_label = "H (road)";
    profile.z_label = "Z (vehicle)";
    for (const sim::Snapshot& s : run.result.snapshots) {
      render::ProfileSnapshot p;
      p.title = minutes_label(s.t_s);
      p.x = s.x_m;
      for (double h : s.H_m) p.h.push_back(h * 1e3);
      for (double z : s.Z_m) p.z.push_back(z * 1e3);
      profile.snapshots.push_back(std::move(p));
      profile.snapshot_times.push_back(s.t_s);
    }
    // G(t) beside the snapshots: log t, so that the first minute, where most of the change
    // happens, is as wide as the last half hour.
    profile.amplitude.label = "G = max H \xE2\x88\x92 min H";
    for (std::size_t k = 0; k < run.result.t_s.size() && k < run.result.amplitude_m.size(); ++k) {
      if (!(run.result.t_s[k] > 0 && run.result.amplitude_m[k] > 0)) continue;
      profile.amplitude.x.push_back(run.result.t_s[k]);
      profile.amplitude.y.push_back(run.result.amplitude_m[k] * 1e3);
    }
    // A log G axis only for a G that changes by a decade or more: a few per cent of growth
    // on a log axis would show one tick.
    const auto [g_lo, g_hi] =
        std::minmax_element(profile.amplitude.y.begin(), profile.amplitude.y.end());
    profile.amplitude_log_y = g_lo != g_hi && *g_hi >= 10 * *g_lo;
    profile.times_label = "the snapshots' times";
    profile.amplitude_x_label = "t [s]";
    profile.amplitude_y_label = "G(t) [mm]";
    const std::string evolution_tag(1, char('a' + profile.snapshots.size()));
    // The paper's two cases keep the paper's numbers; others follow ours.
    const int number = run.name == "fig9" ? 9 : run.name == "fig10" ? 10 : next_number++;
    const std::string n = std::to_string(number);
    const int waves = sim::road_wavelengths(d.settings.road, run.c.wavelength_m);
    const std::string span = waves == 1
                                 ? "over one wavelength λ = " + fmt("%g", run.c.wavelength_m) + " m"
                                 : "over the road of " + std::to_string(waves) +
                                       " wavelengths λ = " + fmt("%g", run.c.wavelength_m) + " m";
    out.push_back(
        {n, "fig" + n,
         "figures/fig" + std::string(number < 10 ? "0" : "") + n + "_profiles_" + run.name + ".png",
         "Case \"" + run.name +
             "\": road surface H(x) (solid) and the vehicle's trajectory Z(x) (dashed) [mm] " +
             span + " at the times shown, and (" + evolution_tag +
             ") the amplitude G(t) = max H − min H [mm] against t [s] (log" +
             (profile.amplitude_log_y ? "-log" : " t") +
             "), the snapshots' times dotted; b = " + fmt("%g", run.c.damping_kg_s) + " kg/s, " +
             run.law + " softness, " + sim::to_string(run.solver.method) + ", " +
             std::to_string(
                 sim::plan_run(d.settings.vehicle, d.settings.road, run.solver, run.c).cells) +
             " cells. Phase: " + sim::to_string(run.result.phase) +
             " (G(T)/G(0) = " + table_number(run.result.growth_ratio) + ")." +
             (run.name == "fig9"    ? " As paper Fig. 9."
              : run.name == "fig10" ? " As paper Fig. 10."
                                    : ""),
         "Road and vehicle profiles at several times for case " + run.name, "profiles",
         drawn_by(render::profile_figure, std::move(profile), {1400, 1050})});
  }
}

// The rms of H about its mean over x [m].
double rms_about_mean(const std::vector<double>& H_m) {
  double mean = 0, square = 0;
  for (double h : H_m) mean += h;
  mean /= static_cast<double>(H_m.size());
  for (double h : H_m) square += (h - mean) * (h - mean);
  return std::sqrt(square / static_cast<double>(H_m.size()));
}

// "the rms, 1.2 mm at t = 0, is 15 μm at t = 10 min (80 times smaller)": what the
// normalisation of the space-time figure hides.
std::string rms_change(const std::vector<sim::Snapshot>& snaps) {
  const double first = rms_about_mean(snaps.front().H_m), last = rms_about_mean(snaps.back().H_m);
  auto mm = [](double v) { return table_number(v * 1e3) + " mm"; };
  std::string change;
  if (first > 0 && last > 0)
    change = last < first ? ", " + fmt("%.3g", first / last) + " times smaller"
                          : ", " + fmt("%.3g", last / first) + " times larger";
  return "the rms itself, " + mm(first) + " at " + minutes_label(snaps.front().t_s) + ", is " +
         mm(last) + " at " + minutes_label(snaps.back().t_s) + change;
}

// The correlation over x of two snapshots' H less their means (1: the same pattern, whatever
// the two rms); NaN when either is flat.
double pattern_correlation(const sim::Snapshot& a, const sim::Snapshot& b) {
  const std::size_t n = a.H_m.size();
  if (n == 0 || b.H_m.size() != n) return std::nan("");
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += a.H_m[i], mb += b.H_m[i];
  ma /= static_cast<double>(n), mb /= static_cast<double>(n);
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double da = a.H_m[i] - ma, db = b.H_m[i] - mb;
    ab += da * db, aa += da * da, bb += db * db;
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : std::nan("");
}

// "; from t = 2 min on every row's pattern correlates with the last one's at 0.99 or more":
// when the space-time figure stops changing, since a linear t axis gives the first minutes
// little room. Empty with fewer than three snapshots or when it changes to the end.
std::string pattern_settles(const std::vector<sim::Snapshot>& snaps) {
  if (snaps.size() < 3) return "";
  const double limit = 0.99;
  std::size_t first = snaps.size() - 1;
  while (first > 0 && pattern_correlation(snaps[first - 1], snaps.back()) >= limit) --first;
  const std::string at = fmt("%g", limit) + " or more";
  if (first == 0) return "; every row's pattern correlates with the last one's at " + at;
  if (first + 2 >= snaps.size()) return "";
  return "; from " + minutes_label(snaps[first].t_s) +
         " on, every row's pattern correlates with the last one's at " + at + " (at " +
         minutes_label(snaps[first - 1].t_s) + ": " +
         fmt("%.2f", pattern_correlation(snaps[first - 1], snaps.back())) + ")";
}

// (H - its mean over x) / its rms, over x and t: the road's undulation as it forms, each time
// on its own scale (a road that flattens loses two orders of magnitude of rms, and one colour
// scale would show only its first minutes). Columns are averaged in blocks so that the figure
// has at most ~800 of them.
render::HeatmapData space_time(const WavelengthSelection& w, const CaseRun& run) {
  render::HeatmapData m;
  const std::vector<sim::Snapshot>& snaps = run.result.snapshots;
  const std::size_t cells = snaps.front().H_m.size();
  const std::size_t block = (cells + 799) / 800, columns = cells / block;
  for (std::size_t i = 0; i <= columns; ++i)
    m.x_edges.push_back(w.road.length_m * static_cast<double>(i * block) / cells);
  const double dt = snaps.size() > 1 ? snaps[1].t_s - snaps[0].t_s : 1.0;
  for (std::size_t k = 0; k < snaps.size(); ++k)
    m.y_edges.push_back((snaps[k].t_s - 0.5 * dt) / 60);
  m.y_edges.push_back((snaps.back().t_s + 0.5 * dt) / 60);
  m.y_edges.front() = std::max(m.y_edges.front(), 0.0);
  m.y_edges.back() = snaps.back().t_s / 60;
  for (const sim::Snapshot& s : snaps) {
    double mean = 0, square = 0;
    for (double h : s.H_m) mean += h;
    mean /= static_cast<double>(s.H_m.size());
    for (double h : s.H_m) square += (h - mean) * (h - mean);
    const double rms = std::sqrt(square / static_cast<double>(s.H_m.size()));
    for (std::size_t i = 0; i < columns; ++i) {
      double sum = 0;
      for (std::size_t j = i * block; j < (i + 1) * block; ++j) sum += s.H_m[j] - mean;
      m.values.push_back(rms > 0 ? sum / static_cast<double>(block) / rms : 0.0);
    }
  }
  m.limit = 3;  // three standard deviations
  m.x_label = "x [m]";
  m.y_label = "t [min]";
  m.value_label = "(H − mean_x H) / rms";
  return m;
}

// The PSD at t = 0, T/4, T/2 and T over the band, log-log, 1/lambda* marked.
render::LinesPanel spectra_panel(const WavelengthSelection& w, const WavelengthRun& r) {
  render::LinesPanel p;
  const sim::RoadSpectra& s = r.run.result.spectra;
  const std::size_t K = s.gd_m3.size() - 1;
  for (std::size_t k : {std::size_t{0}, K / 4, K / 2, K}) {
    render::XYSeries line{minutes_label(r.run.result.t_s[k]), {}, {}};
    for (std::size_t i = 0; i < s.n_cycles_per_m.size(); ++i) {
      const double n = s.n_cycles_per_m[i];
      if (n < w.road.n_min_cycles_per_m || n > w.road.n_max_cycles_per_m || !(s.gd_m3[k][i] > 0))
        continue;
      line.x.push_back(n);
      line.y.push_back(s.gd_m3[k][i]);
    }
    p.lines.push_back(std::move(line));
  }
  p.marks.push_back({1 / r.lambda_star_m, "1/\\lambda* (linear theory)"});
  p.log_x = p.log_y = true;
  p.x_label = "n [cycles/m]";
  p.y_label = "G_d(n) [m^3]";
  return p;
}

// The selected wavelength against speed, and the excitation frequency v / lambda.
std::vector<render::LinesPanel> speed_panels(const WavelengthSelection& w) {
  render::LinesPanel top, bottom;
  render::XYSeries star{"linear theory \\lambda*", {}, {}}, selected{"model, at the end", {}, {}};
  render::XYSeries star_f{"linear theory v/\\lambda*", {}, {}}, selected_f{"model", {}, {}};
  for (const WavelengthRun& r : w.speeds) {
    star.x.push_back(r.speed_m_s);
    star.y.push_back(r.lambda_star_m);
    star_f.x.push_back(r.speed_m_s);
    star_f.y.push_back(r.speed_m_s / r.lambda_star_m);
    const double l = r.selected_m();
    if (!std::isfinite(l)) continue;
    selected.x.push_back(r.speed_m_s);
    selected.y.push_back(l);
    selected_f.x.push_back(r.speed_m_s);
    selected_f.y.push_back(r.speed_m_s / l);
  }
  render::XYSeries measured{"measured profiles", {}, {}}, measured_f{"measured profiles", {}, {}};
  for (const MeasuredProfile& m : w.measured) {
    if (!std::isfinite(m.dominant_m)) continue;
    measured.x.push_back(m.speed_m_s);
    measured.y.push_back(m.dominant_m);
    measured_f.x.push_back(m.speed_m_s);
    measured_f.y.push_back(m.speed_m_s / m.dominant_m);
  }
  top.lines = {star};
  top.points = {selected};
  if (!measured.x.empty()) top.points.push_back(measured);
  // The paper's field observations (§5) where they were made: lambda over its speeds, and
  // the same in v / lambda (from v / lambda_max to v / lambda_min, straight in v).
  const double v0 = w.paper_speed_min_m_s, v1 = w.paper_speed_max_m_s;
  const double l0 = w.paper_field_min_m, l1 = w.paper_field_max_m;
  const std::string field = "field observations (paper §5)";
  top.bands = {{field, {v0, v1}, {l0, l0}, {l1, l1}}};
  top.x_label = "v [m/s]";
  top.y_label = "\\lambda [m]";
  bottom.lines = {star_f};
  bottom.points = {selected_f};
  if (!measured_f.x.empty()) bottom.points.push_back(measured_f);
  bottom.x_label = "v [m/s]";
  bottom.y_label = "v / \\lambda [Hz]";
  bottom.bands = {{field, {v0, v1}, {v0 / l1, v1 / l1}, {v0 / l0, v1 / l0}}};
  return {top, bottom};
}

// How far the spectra after t = 0 that the spectra figure draws (T/2, T) lie from the one
// at T/4: the largest sum |G_d(n) - G_d,T/4(n)| / sum G_d,T/4(n) over the band's bins (a
// share of its power; a bin-wise ratio would be ruled by the deep troughs); NaN when there
// are no such spectra.
double later_spectra_spread(const WavelengthSelection& w, const WavelengthRun& r) {
  const sim::RoadSpectra& s = r.run.result.spectra;
  const std::size_t K = s.gd_m3.size() - 1;
  if (K / 4 == 0) return std::nan("");
  double spread = 0;
  for (std::size_t k : {K / 2, K}) {
    double change = 0, power = 0;
    for (std::size_t i = 0; i < s.n_cycles_per_m.size(); ++i) {
      const double n = s.n_cycles_per_m[i];
      if (n < w.road.n_min_cycles_per_m || n > w.road.n_max_cycles_per_m) continue;
      change += std::abs(s.gd_m3[k][i] - s.gd_m3[K / 4][i]);
      power += s.gd_m3[K / 4][i];
    }
    if (!(power > 0)) return std::nan("");
    spread = std::max(spread, change / power);
  }
  return spread;
}

// "; the spectra at t = 15 min, t = 30 min and t = 1 h differ by at most 0.12 % of the
// band's power", as Σ|ΔG_d| / ΣG_d.
std::string later_spectra_text(const WavelengthSelection& w, const WavelengthRun& r) {
  const double spread = later_spectra_spread(w, r);
  if (!std::isfinite(spread)) return "";
  const std::vector<double>& t = r.run.result.t_s;
  const std::size_t K = t.size() - 1;
  return "; the spectra at " + minutes_label(t[K / 4]) + ", " + minutes_label(t[K / 2]) + " and " +
         minutes_label(t[K]) + " differ by at most " + fmt("%.2g", 100 * spread) +
         " % of the band's power (Σ|ΔG_d| / ΣG_d against the first of them)";
}

void wavelength_figures(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const WavelengthSelection& w = d.wavelength;
  if (!w.ran) return;
  const WavelengthRun& r = w.at_speed;
  const std::string road = fmt("%g", w.road.length_m) + " m loop from ISO 8608 class " +
                           w.iso_class + " roughness (band " +
                           fmt("%g", 1 / w.road.n_max_cycles_per_m) + "–" +
                           fmt("%g", 1 / w.road.n_min_cycles_per_m) + " m, seed " +
                           std::to_string(w.road.roughness.seed) + ")";
  const std::string run_text = ", b = " + fmt("%g", r.run.c.damping_kg_s) + " kg/s, " +
                               reading_name(w.road.softness_argument) + " reading, quasi-static";
  if (!r.run.outcome.failed && !r.run.result.snapshots.empty()) {
    const std::string n = std::to_string(next_number++);
    out.push_back({n, "fig" + n, "figures/fig" + n + "_wavelength_space_time.png",
                   "The road from roughness: H less its mean over x, in units of its rms at "
                   "that time, so that every time shows its pattern: " +
                       rms_change(r.run.result.snapshots) + " (Fig. " +
                       std::to_string(next_number) + " has the spectra), along a " + road +
                       " (x) and in time (t, upwards) at v = " + fmt("%g", r.speed_m_s) + " m/s" +
                       run_text + "; the colour scale ends at ±3 rms" +
                       pattern_settles(r.run.result.snapshots) + ".",
                   "Road height over distance and time from random roughness", "wavelength",
                   drawn_by(render::heatmap_figure, space_time(w, r.run), {1400, 1000})});
    const std::string m = std::to_string(next_number++);
    out.push_back(
        {m, "fig" + m, "figures/fig" + m + "_wavelength_spectra.png",
         "The road's displacement PSD G_d(n) [m³] (ISO 8608 units) at four times, on the " + road +
             " at v = " + fmt("%g", r.speed_m_s) + " m/s" + run_text +
             "; dashed: 1/λ* of the linear theory, λ* = " + table_number(r.lambda_star_m) + " m" +
             later_spectra_text(w, r) + ".",
         "Road spectra at four times with the linear theory's wavelength", "wavelength",
         drawn_by(render::panels_figure, std::vector<render::LinesPanel>{spectra_panel(w, r)},
                  {1200, 900})});
  }
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_wavelength_speed.png",
       "The rough road's dominant wavelength against vehicle speed (the one that decays least "
       "where the rms falls): after " +
           fmt("%g", d.settings.solver.duration_s / 60) + " min (points) on the " + road +
           run_text +
           ", beside the linear theory's λ*(v) (line) and the field observations the paper's "
           "§5 takes, λ = " +
           fmt("%g", w.paper_field_min_m) + "–" + fmt("%g", w.paper_field_max_m) + " m at v = " +
           fmt("%g", w.paper_speed_min_m_s) + "–" + fmt("%g", w.paper_speed_max_m_s) +
           " m/s (shaded, only at those speeds; the finding's other field range, Mays & "
           "Faybishenko 2000's " +
           fmt("%g", w.field_min_m) + "–" + fmt("%g", w.field_max_m) +
           " m, for which the report has no speeds, is not drawn)" +
           (w.measured.empty() ? std::string()
                               : " and the dominant wavelength of each measured profile at its "
                                 "traffic's speed") +
           "; below, the excitation frequency v/λ [Hz].",
       "Selected wavelength and excitation frequency against speed", "wavelength",
       drawn_by(render::panels_figure, speed_panels(w), {1200, 1100})});
}

// rms(T)/rms(0) against the initial rms, one series per speed and reading, beside the line
// where the road neither grows nor flattens.
render::LinesPanel roughness_panel(const RoughnessScan& s) {
  render::LinesPanel p;
  for (double v : s.speeds_m_s) {
    for (sim::SoftnessArgument a : s.readings) {
      render::XYSeries line{"v = " + fmt("%g", v) + " m/s, " + reading_name(a), {}, {}};
      for (const RoughnessRun& r : s.runs) {
        if (r.speed_m_s != v || r.reading != a || !std::isfinite(r.rms_ratio())) continue;
        line.x.push_back(r.rms0_m * 1e3);
        line.y.push_back(r.rms_ratio());
      }
      if (!line.x.empty()) p.lines.push_back(std::move(line));
    }
  }
  p.references.push_back(
      {"rms(T) = rms(0)", {s.rms_levels_m.front() * 1e3, s.rms_levels_m.back() * 1e3}, {1.0, 1.0}});
  p.log_x = p.log_y = true;
  p.x_label = "rms(0) [mm]";
  p.y_label = "rms(T) / rms(0)";
  return p;
}

void roughness_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const RoughnessScan& s = d.roughness;
  if (!s.ran) return;
  const WavelengthSelection& w = d.wavelength;
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_roughness_scan.png",
       "Whether a rough road grows or flattens with its initial roughness: rms(T)/rms(0) after " +
           fmt("%g", d.settings.solver.duration_s / 60) + " min against the initial rms, on the " +
           fmt("%g", w.road.length_m) +
           " m loop of the wavelength selection (its band and seed, "
           "the spectrum scaled to each rms), b = " +
           fmt("%g", w.at_speed.run.c.damping_kg_s) +
           " kg/s, quasi-static; one line per speed and reading (a level the model refuses at "
           "t = 0 is left out); above the dotted line rms(T) = rms(0) the road grows.",
       "Rough road's rms ratio against initial roughness", "wavelength",
       drawn_by(render::panels_figure, std::vector<render::LinesPanel>{roughness_panel(s)},
                {1200, 900})});
}

void amplitude_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  render::AmplitudeData amplitude;
  amplitude.x_label = "t [s]";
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
  const std::string n = std::to_string(next_number++);
  out.push_back({n, "fig" + n, "figures/fig" + n + "_amplitude.png",
                 "Corrugation amplitude G(t) = max H − min H [mm] (log scale) against road time "
                 "t [s] for each case, with the configured solver (" +
                     std::string(sim::to_string(d.settings.solver.method)) +
                     ") and with quasi-static.",
                 "Amplitude against time for each case and solver", "checks",
                 drawn_by(render::amplitude_figure, std::move(amplitude), {1200, 900})});
}

void solver_comparison_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  if (d.cases.empty() || d.cases_quasi.empty() || d.cases_quasi.front().outcome.failed) return;
  const CaseRun& a = d.cases.front();
  const CaseRun& b = d.cases_quasi.front();
  render::SolverComparisonData cmp;
  // The difference axis names its two solutions; the legend says which solver is which.
  cmp.difference_label = "(G_b \xE2\x88\x92 G_a) / max G_a";
  cmp.x = a.result.t_s;
  for (double g : a.result.amplitude_m) cmp.a.push_back(g * 1e3);
  for (double g : b.result.amplitude_m) cmp.b.push_back(g * 1e3);
  const std::string a_name = sim::to_string(a.solver.method);
  const std::string b_name = sim::to_string(b.solver.method);
  cmp.a_label = "G_a: " + a_name;
  cmp.b_label = "G_b: " + b_name;
  cmp.x_label = "t [s]";
  cmp.y_label = "G(t) [mm]";
  const std::string n = std::to_string(next_number++);
  const std::string caption =
      "Solver comparison on case \"" + a.name + "\" (λ = " + fmt("%g", a.c.wavelength_m) +
      " m, b = " + fmt("%g", a.c.damping_kg_s) + " kg/s): G(t) [mm] from " + a_name +
      " (G_a) and " + b_name +
      " (G_b), and their difference (G_b − G_a) / max G_a relative to the largest G_a.";
  out.push_back({n, "fig" + n, "figures/fig" + n + "_solver_comparison.png", caption,
                 "Amplitude from two solvers and their relative difference", "checks",
                 drawn_by(render::solver_comparison_figure, std::move(cmp), {1200, 1000})});
}

void linear_theory_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const LinearDesign& design = d.linear_design;
  render::ComparisonData lin;
  lin.measured.label = "maccormack, " + std::to_string(design.cells) + " cells";
  lin.analytic.label = "linear theory σ(k)";
  lin.other.label = "quasi-static";
  for (const LinearCheck& row : d.linear) {
    if (std::isfinite(row.quasi_static_per_s)) {
      lin.other.x.push_back(row.wavenumber);
      lin.other.y.push_back(row.quasi_static_per_s);
    }
    if (!std::isfinite(row.maccormack_per_s)) continue;
    lin.measured.x.push_back(row.wavenumber);
    lin.measured.y.push_back(row.maccormack_per_s);
  }
  const sim::Vehicle& vehicle = d.settings.vehicle;
  const double lambda_k1_m = 2 * std::numbers::pi * vehicle.speed_m_s / vehicle.omega0_rad_s;
  if (!d.linear.empty()) {
    for (int i = 0; i <= 200; ++i) {
      const double k = 0.3 + 1.4 * i / 200.0;
      lin.analytic.x.push_back(k);
      lin.analytic.y.push_back(sim::linear_growth_rate_per_s(vehicle, design.c_m_per_Pa_s,
                                                             lambda_k1_m / k, design.damping_kg_s));
    }
  }
  lin.x_label = "wavenumber k = 2\\pi v / (\\lambda \\omega_0)";
  lin.y_label = "growth rate \\sigma [s^{-1}]";
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_linear_theory.png",
       "Linear theory check: growth rate of G [1/s] with constant softness (α = β = 0, μ = " +
           prose_number(design.mu) + ") and h0 = " + fmt("%g", 1e6 * design.initial_amplitude_m) +
           " μm, measured from runs of the full MacCormack scheme (open circles) and of the "
           "quasi-static solver (filled squares), against the "
           "analytic σ(k) of docs/model.md §2.6 (line), at b = " +
           fmt("%g", design.damping_kg_s) +
           " kg/s. k < 1 (λ > 2πv/ω0 = " + fmt("%.3f", lambda_k1_m) + " m) grows, k > 1 decays.",
       "Measured growth rates against linear theory", "checks",
       drawn_by(render::comparison_figure, std::move(lin), {1200, 900})});
}

}  // namespace

std::vector<FigureSpec> report_figures(const Facts& d) {
  std::vector<FigureSpec> out;
  consolidation_figures(d, out);
  phase_figures(d, out);
  uncertainty_figures(d, out);
  int next_number = 11;
  profile_figures(d, out, next_number);
  wavelength_figures(d, out, next_number);
  roughness_figure(d, out, next_number);
  amplitude_figure(d, out, next_number);
  solver_comparison_figure(d, out, next_number);
  linear_theory_figure(d, out, next_number);
  traffic_figure(d, out, next_number);
  onset_figures(d, out, next_number);
  grading_figure(d, out, next_number);
  contact_figure(d, out, next_number);  // last: the figures before keep their numbers
  out.push_back({"7", "fig7", "figures/fig07_spring_mass.png",
                 "The effective spring model: a vehicle of mass M on a spring of eigenfrequency "
                 "ω0 with damping b, travelling at v over the road surface H(x, t); Z is the "
                 "height of the mass. As paper Fig. 7(b).",
                 "Sketch of the spring-mass model of the vehicle", "road", [] {
                   Drawing out;
                   out.image = render::spring_mass_sketch({1000, 750}, &out.boxes);
                   return out;
                 }});
  return out;
}

std::string figure_number(const std::vector<FigureSpec>& figures, const std::string& file_part) {
  for (const FigureSpec& e : figures) {
    if (e.file.find(file_part) != std::string::npos) return e.number;
  }
  return "?";
}

}  // namespace washboard::report
