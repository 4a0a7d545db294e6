#include "report/findings.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "report/contact.h"
#include "report/figure_data.h"
#include "report/grading.h"
#include "report/number_format.h"
#include "report/onset.h"
#include "report/roughness_finding.h"
#include "report/stripes.h"

namespace washboard::report {
namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

std::string with_sigma(const fit::Estimate& e) {
  return with_uncertainty(e.value, e.sigma ? *e.sigma : std::nan(""));
}

// "<lead>0.9991 to 0.9985" as printed, or "0.9991<alike>" (" throughout", " in each") when both
// ends print alike: "0.9991 to 0.9991" would claim a spread that the printed digits do not show.
std::string printed_range(double from, double to, const char* alike, const char* lead = "") {
  const std::string a = table_number(from), b = table_number(to);
  return a == b ? a + alike : lead + a + " to " + b;
}

const CaseRun* find_run(const std::vector<CaseRun>& runs, const std::string& name) {
  for (const CaseRun& r : runs) {
    if (r.name == name) return &r;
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

// G(T) − G(0) of a map's cell [m].
double growth_m(const sim::SweepCell& c) {
  return c.growth_ratio > 0 ? c.final_amplitude_m - c.final_amplitude_m / c.growth_ratio : 0.0;
}

// A finding's paragraph is its one-sentence result: a longer text keeps its first sentence
// there and gives every further sentence a list item of its own (Finding's contract). A
// sentence ends at ". " before a capital or a quote, not after an abbreviation ("Fig.").
constexpr int kParagraphWords = 60;

int words_in(const std::string& text) {
  int n = 0;
  bool in_word = false;
  for (char c : text) {
    const bool space = c == ' ' || c == '\n';
    n += !space && !in_word;
    in_word = !space;
  }
  return n;
}

std::vector<std::string> sentences(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t i = 0; i + 2 < text.size(); ++i) {
    if (text[i] != '.' && text[i] != '!' && text[i] != '?') continue;
    const unsigned char next = static_cast<unsigned char>(text[i + 2]);
    if (text[i + 1] != ' ' || !(std::isupper(next) || next == '"')) continue;
    bool abbreviation = false;
    for (const std::string a : {"Fig", "Figs", "e.g", "i.e", "cf", "Eq", "al"})
      abbreviation |= i >= a.size() && text.compare(i - a.size(), a.size(), a) == 0;
    if (abbreviation) continue;
    out.push_back(text.substr(begin, i + 1 - begin));
    begin = i + 2;
  }
  out.push_back(text.substr(begin));
  return out;
}

void lead_then_list(Finding& f) {
  if (!f.measured.empty() || words_in(f.text) <= kParagraphWords) return;
  std::vector<std::string> parts = sentences(f.text);
  if (parts.size() < 2) return;
  f.text = parts.front();
  f.details.insert(f.details.begin(), parts.begin() + 1, parts.end());
}

void failures_finding(const Facts& d, std::vector<Finding>& out) {
  const std::vector<std::string> failed = report_failures(d);
  if (failed.empty()) return;
  out.push_back(
      {"Runs and checks that failed",
       fit::count_noun(static_cast<long>(failed.size()), "run or check", "runs or checks") +
           " of the report's own failed; the rest of the report stands without them:",
       "", failed});
}

// "b = 2.0·10⁴ kg/s corrugated and b = 1.0·10⁵ kg/s flattened at λ = 1.0 m"
std::string paper_statement() {
  std::vector<std::string> parts;
  for (const PaperCase& c : paper_cases()) {
    parts.push_back("b = " + prose_number(c.damping_kg_s, "%.1f") + " kg/s " +
                    sim::to_string(c.stated));
  }
  return joined(parts, " and ") + " at λ = " + fmt("%.1f", paper_cases().front().wavelength_m) +
         " m";
}

void cases_finding(const Facts& d, std::vector<Finding>& out) {
  if (d.cases.empty()) return;
  std::vector<std::string> cases, phases;
  for (const CaseRun& run : d.cases) {
    cases.push_back("\"" + run.name + "\" (λ = " + fmt("%g", run.c.wavelength_m) +
                    " m, b = " + fmt("%g", run.c.damping_kg_s) + " kg/s) is " +
                    sim::to_string(run.result.phase) +
                    ", G(T)/G(0) = " + table_number(run.result.growth_ratio));
    phases.push_back("\"" + run.name + "\" is " + sim::to_string(run.result.phase));
  }
  out.push_back({"The paper's cases",
                 "With " + d.cases.front().law + " softness, " + joined(phases, ", ") + " (" +
                     sim::to_string(d.settings.solver.method) + ", " +
                     fmt("%g", d.settings.solver.duration_s) +
                     " s of road time); the paper reports " + paper_statement() + ".",
                 "", cases});
}

// Whether every run of the paper's cases with `reading` gave the phase the paper states.
bool reproduces(const Facts& d, sim::SoftnessArgument reading) {
  bool any = false;
  for (const ReadingRun& r : d.readings) {
    if (r.reading != reading) continue;
    any = true;
    if (r.run.outcome.failed || r.run.result.phase != r.stated) return false;
  }
  return any;
}

// "b = 2·10⁴ kg/s corrugated, b = 10⁵ kg/s marginal"
std::string reading_outcomes(const Facts& d, sim::SoftnessArgument reading) {
  std::vector<std::string> parts;
  for (const ReadingRun& r : d.readings) {
    if (r.reading != reading) continue;
    parts.push_back("b = " + prose_number(r.run.c.damping_kg_s) + " kg/s " +
                    (r.run.outcome.failed
                         ? std::string("failed")
                         : std::string(sim::to_string(r.run.result.phase)) +
                               " (G(T)/G(0) = " + table_number(r.run.result.growth_ratio) + ")"));
  }
  return joined(parts, ", ");
}

std::string readings_verdict(const Facts& d) {
  const bool height = reproduces(d, sim::SoftnessArgument::kHeight);
  const bool settlement = reproduces(d, sim::SoftnessArgument::kSettlement);
  if (height && settlement) return "Both readings reproduce";
  if (height) return "Only the height reading reproduces";
  if (settlement) return "Only the settlement reading reproduces";
  return "Neither reading reproduces";
}

// log10 c at softness argument `a_mm` on the line of paper eq. (2) that holds there, as the road
// model takes it (docs/model.md §2.3): the primary line above δH_c, the secondary below.
// The initial state of the height reading: the sine's crest and trough are c's argument, so at
// t = 0 they are not virgin soil (c(0) = 10^γ_a), which the settlement reading's start is.
struct InitialSoftness {
  double h0_mm, dHc_mm, crest, trough;  // crest, trough: c / c(0)
};
InitialSoftness initial_softness(const Facts& d, const sim::SoftnessLaw& law) {
  const double h0 = 1000 * d.settings.road.initial_amplitude_m;
  const double virgin = law.log10_c(0);
  return {h0, law.crossover_mm(), std::pow(10.0, law.log10_c(h0) - virgin),
          std::pow(10.0, law.log10_c(-h0) - virgin)};
}

// The reading verdict's lead: the contradiction said where the reading that reproduces the paper
// is not the one whose start the paper states ("uniformly non-consolidated").
std::string readings_lead(const Facts& d, const InitialSoftness& s) {
  const bool height = reproduces(d, sim::SoftnessArgument::kHeight);
  const bool settlement = reproduces(d, sim::SoftnessArgument::kSettlement);
  const std::string start = "c " + prose_number(s.crest, "%.2g") +
                            " times virgin soil's at the "
                            "crests and " +
                            prose_number(s.trough, "%.2g") + " times at the troughs";
  if (height && !settlement) {
    return "Only the height reading reproduces the paper's stated outcome, and it contradicts the "
           "paper's uniformly non-consolidated start: at t = 0 it has " +
           start + ".";
  }
  return readings_verdict(d) + " the paper's stated outcome; at t = 0 the height reading has " +
         start + ", the settlement reading virgin soil throughout.";
}

void readings_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                      std::vector<Finding>& out) {
  auto figure = [&](const char* file_part) {
    const std::string n = figure_number(figures, file_part);
    return n == "?" ? std::string() : " (Fig. " + n + ")";
  };
  std::string text;
  if (!d.readings.empty()) {
    const CaseRun& first = d.readings.front().run;
    const InitialSoftness s = initial_softness(d, first.softness);
    text = readings_lead(d, s) +
           " The paper's main text writes c(δH, P) with δH = H − H0, its "
           "appendix μ(H_j, P) (docs/model.md §2.4 a). At t = 0, h0 = " +
           fmt("%g", s.h0_mm) + " mm, with the " + first.law +
           " law (δH_c = " + fmt("%.4g", s.dHc_mm) +
           " mm): the height reading puts the crests at a = +" + fmt("%g", s.h0_mm) +
           " mm, on the primary line extrapolated above δH = 0, and the troughs at a = −" +
           fmt("%g", s.h0_mm) + " mm, " + (-s.h0_mm < s.dHc_mm ? "past" : "short of") +
           " δH_c; the settlement reading starts every cell at a = 0, as the paper assumes. The "
           "paper's cases at λ = " +
           fmt("%g", first.c.wavelength_m) + " m, run with " + sim::to_string(first.solver.method) +
           " for " + fmt("%g", first.solver.duration_s) + " s: with the height reading " +
           reading_outcomes(d, sim::SoftnessArgument::kHeight) + "; with the settlement reading " +
           reading_outcomes(d, sim::SoftnessArgument::kSettlement) +
           " (the paper: " + paper_statement() + ").";
  }
  text += std::string(text.empty() ? "" : " ") + "With the height reading the phase diagram" +
          figure("phase_height") + " has " + phase_counts(d.sweep_height) +
          " cells; with the settlement reading" + figure("phase_settlement") + " " +
          phase_counts(d.sweep_settlement) + ". The report's configuration uses \"" +
          std::string(reading_name(d.settings.road.softness_argument)) + "\".";
  out.push_back({"Two readings of c's argument", text});
}

// The row of a λ–b map nearest to wavelength `lambda`, with its flattened cells and those of
// the rows beside it.
std::string harmonic_row(const PhaseMap& s, int n, double lambda) {
  const std::vector<double>& rows = s.axis_values[0];
  const std::size_t nb = s.axis_values[1].size();
  std::size_t best = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::fabs(rows[i] - lambda) < std::fabs(rows[best] - lambda)) best = i;
  }
  auto flattened = [&](std::size_t row) {
    std::size_t count = 0;
    for (std::size_t j = 0; j < nb; ++j) count += s.labels[row * nb + j] == sim::Phase::kFlattened;
    return std::to_string(count);
  };
  std::vector<std::string> beside;
  if (best > 0) beside.push_back(flattened(best - 1) + " at " + fmt("%.3g", rows[best - 1]) + " m");
  if (best + 1 < rows.size())
    beside.push_back(flattened(best + 1) + " at " + fmt("%.3g", rows[best + 1]) + " m");
  return "n = " + std::to_string(n) + " (" + fmt("%.3g", lambda) +
         " m; row λ = " + fmt("%.3g", rows[best]) + " m): " + flattened(best) + " of " +
         std::to_string(nb) + " flattened, the rows beside it " + joined(beside, " and ");
}

std::string harmonics_sentence(const Facts& d, const PhaseMap& s, const std::string& figure) {
  const double resonance = sim::resonance_wavelength_m(d.settings.vehicle);
  const std::vector<double>& rows = s.axis_values[0];
  std::vector<std::string> parts;
  for (int n = 1; n <= 3; ++n) {
    const double lambda = n * resonance;
    if (lambda >= rows.front() && lambda <= rows.back())
      parts.push_back(harmonic_row(s, n, lambda));
  }
  if (parts.empty()) return "";
  const std::size_t all = std::count(s.labels.begin(), s.labels.end(), sim::Phase::kFlattened);
  return " At the resonance harmonics λ = n·2πv/ω0" +
         (figure == "?" ? std::string() : " (dashed in Fig. " + figure + ")") + ": " +
         joined(parts, "; ") + "; over the whole map " + std::to_string(all) + " of " +
         std::to_string(s.labels.size()) + " cells are flattened" +
         (d.stripes.ran ? " (whether the stripes follow the harmonics: \"The flattened stripes, "
                          "tested\")."
                        : ".");
}

// "1.2", "17", "100": a percentage to two digits, never in exponent form.
std::string percent(std::size_t k, std::size_t n) {
  const double p = 100.0 * static_cast<double>(k) / static_cast<double>(n);
  return fmt(p >= 10 ? "%.0f" : "%.2g", p);
}

// "1 of 81 checked cells, 1.2 %"
std::string rate(std::size_t k, std::size_t n, const char* of) {
  return std::to_string(k) + " of " + std::to_string(n) + " " + of +
         (n > 0 ? ", " + percent(k, n) + " %" : std::string());
}

// The other solver's check, per cell: where, G(T) − G(0) by each solver, and each label.
std::string solver_cells(const PhaseMap& s, const MapCheck& check, const char* map_solver) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < check.cells.size() && i < check.runs.size(); ++i) {
    const sim::SweepCell& a = s.result.cells[check.cells[i]];
    const sim::SweepCell& b = check.runs[i];
    parts.push_back(cell_description(s, check.cells[i]) + ": G(T) − G(0) = " +
                    table_number(1e3 * growth_m(a)) + " mm " + sim::to_string(a.phase) + " (" +
                    map_solver + ") against " + table_number(1e3 * growth_m(b)) + " mm " +
                    sim::to_string(b.phase) + " (" + check.what + ")");
  }
  return joined(parts);
}

std::string refined_item(const PhaseMap& s) {
  const MapCheck& check = s.refined;
  if (check.outcome.failed)
    return check.what + ": could not be run (" + check.outcome.message + ")";
  const MapCheckSummary m = summarize(check, s.result);
  return check.what + ": " + rate(m.changed, m.checked, "checked cells") +
         " change label; the largest change of G(T)/G(0) is " +
         fmt("%.2g", 100 * m.largest_change) + " % (" + cell_description(s, m.largest_at) + ")";
}

std::string solver_item(const Facts& d, const PhaseMap& s) {
  const MapCheck& check = s.solvers;
  if (check.outcome.failed)
    return check.what + ": could not be run (" + check.outcome.message + ")";
  const MapCheckSummary m = summarize(check, s.result);
  return check.what + ": " + rate(m.changed, m.checked, "checked cells") + " change label; " +
         solver_cells(s, check, sim::to_string(d.settings.sweep_method));
}

// The cells below the quasi-static solver's damping domain (docs/model.md §2.4 c), with how
// many of them the other solver checked.
std::string domain_item(const Facts& d, const PhaseMap& s) {
  const double below =
      s.quasi_static_min_gamma * 2 * d.settings.vehicle.mass_kg * d.settings.vehicle.omega0_rad_s;
  const std::vector<std::size_t> outside = outside_quasi_static_domain(s, d.settings.vehicle);
  const std::size_t checked = checked_among(s.solvers, outside);
  return "outside the quasi-static solver's domain (b < " + prose_number(below, "%.2g") +
         " kg/s, Γ < " + fmt("%.2g", s.quasi_static_min_gamma) +
         "): " + rate(outside.size(), s.result.cells.size(), "cells") + "; " +
         std::to_string(checked) + " of them checked with " + s.solvers.what;
}

std::vector<std::string> map_items(const Facts& d, const std::vector<FigureSpec>& figures,
                                   const PhaseMap& s, bool height) {
  const std::string name = height ? "Height map: " : "Settlement map: ";
  std::vector<std::string> items;
  items.push_back(name + phase_counts(s) + " with the checks applied; the " +
                  sim::to_string(other_phase_rule(d.settings.solver.phase_rule).start) +
                  " rule labels " + rate(rule_changes(s), s.result.cells.size(), "cells") +
                  " otherwise");
  items.push_back(name + refined_item(s));
  items.push_back(name + solver_item(d, s));
  if (s.quasi_static_min_gamma > 0) items.push_back(name + domain_item(d, s));
  const long long paper = paper_grid_changes(s);
  if (paper >= 0) {
    items.push_back(name + "on the paper's grid (" + std::to_string(d.settings.solver.cells) +
                    " cells per wavelength) " +
                    rate(static_cast<std::size_t>(paper), s.result.cells.size(), "labels") +
                    " differ");
  } else if (s.paper_grid_outcome.failed) {
    items.push_back(name + "the paper's grid could not be run (" + s.paper_grid_outcome.message +
                    ")");
  }
  const bool lambda_b = s.parameters.size() == 2 && s.parameters[0] == "wavelength_m" &&
                        s.parameters[1] == "damping_kg_s";
  if (height && lambda_b) {
    const std::string h = harmonics_sentence(d, s, figure_number(figures, "trend_height"));
    if (!h.empty()) items.push_back(name + h.substr(1));
  }
  return items;
}

// "the paper's (from t = 0, tolerance 7·10⁻⁴ G(0))"
std::string rule_description(const sim::PhaseRule& rule) {
  const bool paper = rule.start == sim::PhaseStart::kPaper;
  return std::string(paper ? "the paper's (from t = 0" : "after_first_minute (from t_1") +
         ", tolerance " + prose_number(rule.ripple, "%.2g") + (paper ? " G(0))" : " G(t_1))");
}

void phase_map_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                       std::vector<Finding>& out) {
  std::vector<std::string> leads;
  Finding f{"The phase map, checked", "", "", {}};
  for (const PhaseMap* s : {&d.sweep_height, &d.sweep_settlement}) {
    if (s->labels.size() != s->result.cells.size() || s->result.cells.empty()) continue;
    const bool height = s == &d.sweep_height;
    const std::size_t undetermined =
        std::count(s->labels.begin(), s->labels.end(), sim::Phase::kUndetermined);
    const std::size_t n = s->labels.size();
    leads.push_back(std::to_string(undetermined) + " of " + std::to_string(n) +
                    (height ? " height-map" : " settlement-map") + " labels (" +
                    percent(undetermined, n) + " %)");
    for (std::string& item : map_items(d, figures, *s, height)) f.details.push_back(item);
  }
  if (leads.empty()) return;
  f.text = "The checks leave " + joined(leads, " and ") +
           " undetermined; the other labels agree with the finer grid and the other solver "
           "wherever those ran.";
  f.details.insert(f.details.begin(), "Rule: " + rule_description(d.settings.solver.phase_rule) +
                                          "; runs on " + grid_description(d.settings) +
                                          " (docs/model.md §2.4 d, f)");
  out.push_back(std::move(f));
}

bool in_field(const WavelengthSelection& w, double lambda_m) {
  return lambda_m >= w.field_min_m && lambda_m <= w.field_max_m;
}

// What the road did, as its first words: "flattened: its rms fell to 0.0127 of its initial"
// or "grew: its rms rose to 3.1 times its initial".
std::string road_did(double rms_ratio) {
  return rms_ratio < 1 ? "flattened: its rms fell to " + table_number(rms_ratio) + " of its initial"
                       : "grew: its rms rose to " + table_number(rms_ratio) + " times its initial";
}

// The dominant wavelength named for what it is.
const char* dominant_name(double rms_ratio) {
  return rms_ratio < 1 ? "the wavelength that decays least" : "the wavelength that grows fastest";
}

std::string wavelength_at_speed(const Facts& d, const std::vector<FigureSpec>& figures) {
  const WavelengthSelection& w = d.wavelength;
  const WavelengthRun& r = w.at_speed;
  const double l = r.selected_m(), ratio = r.rms_ratio();
  const std::string road = " on a " + fmt("%g", w.road.length_m) + " m loop from ISO 8608 class " +
                           w.iso_class + " roughness";
  const std::string at = "At v = " + fmt("%g", r.speed_m_s) + " m/s";
  if (!std::isfinite(l) || !std::isfinite(ratio)) return at + road + " the run gave no spectrum.";
  const sim::RoadSpectra& s = r.run.result.spectra;
  std::string name = dominant_name(ratio);
  name[0] = 'T';
  return at + " the road " + road_did(ratio) + " (" + table_number(1e3 * s.rms_m.front()) + " to " +
         table_number(1e3 * s.rms_m.back()) + " mm after " +
         fmt("%g", r.run.result.t_s.back() / 60) + " min)" + road + ". " + name + " is " +
         table_number(l) + " m, " + fmt("%.2f", l / r.lambda_star_m) +
         " times the linear theory's λ* = " + table_number(r.lambda_star_m) +
         " m (b = " + prose_number(r.run.c.damping_kg_s) + " kg/s, " +
         reading_name(w.road.softness_argument) + " reading; Figs. " +
         figure_number(figures, "wavelength_space_time") + ", " +
         figure_number(figures, "wavelength_spectra") + ").";
}

// The runs over speed that grew and that fell, with the range of rms(T)/rms(0) of each.
struct SpeedOutcomes {
  long grew = 0, fell = 0;
  double grew_lo = HUGE_VAL, grew_hi = -HUGE_VAL, fell_lo = HUGE_VAL, fell_hi = -HUGE_VAL;
  void add(double ratio) {
    if (ratio < 1) {
      ++fell, fell_lo = std::min(fell_lo, ratio), fell_hi = std::max(fell_hi, ratio);
    } else {
      ++grew, grew_lo = std::min(grew_lo, ratio), grew_hi = std::max(grew_hi, ratio);
    }
  }
  // "the rms fell at all 9 speeds (rms(T)/rms(0) 0.01 to 0.02)", or grew at some and fell at
  // the others.
  std::string text(long n) const {
    const auto range = [](double lo, double hi) {
      return " (rms(T)/rms(0) " + printed_range(lo, hi, "", "") + ")";
    };
    const std::string all = " at all " + std::to_string(n) + " speeds";
    if (grew == 0) return "the rms fell" + all + range(fell_lo, fell_hi);
    if (fell == 0) return "the rms grew" + all + range(grew_lo, grew_hi);
    return "the rms grew at " + std::to_string(grew) + range(grew_lo, grew_hi) + " and fell at " +
           std::to_string(fell) + range(fell_lo, fell_hi) + " of the " + std::to_string(n) +
           " speeds";
  }
};

std::string wavelength_by_speed(const Facts& d, const std::vector<FigureSpec>& figures) {
  const WavelengthSelection& w = d.wavelength;
  double lo = HUGE_VAL, hi = -HUGE_VAL, ratio_lo = HUGE_VAL, ratio_hi = -HUGE_VAL;
  double f_lo = HUGE_VAL, f_hi = -HUGE_VAL;
  long inside = 0, n = 0;
  SpeedOutcomes outcomes;
  for (const WavelengthRun& r : w.speeds) {
    const double l = r.selected_m();
    if (!std::isfinite(l) || !std::isfinite(r.rms_ratio())) continue;
    ++n;
    outcomes.add(r.rms_ratio());
    inside += in_field(w, l);
    lo = std::min(lo, l), hi = std::max(hi, l);
    ratio_lo = std::min(ratio_lo, l / r.lambda_star_m);
    ratio_hi = std::max(ratio_hi, l / r.lambda_star_m);
    f_lo = std::min(f_lo, r.speed_m_s / l), f_hi = std::max(f_hi, r.speed_m_s / l);
  }
  if (n == 0) return " No speed of the sweep gave a spectrum.";
  const char* name = outcomes.grew == 0   ? "the wavelength that decays least"
                     : outcomes.fell == 0 ? "the wavelength that grows fastest"
                                          : "the dominant wavelength";
  return " Over v = " + fmt("%g", w.speeds.front().speed_m_s) + "–" +
         fmt("%g", w.speeds.back().speed_m_s) + " m/s " + outcomes.text(n) + "; " + name +
         " spans " + table_number(lo) + "–" + table_number(hi) + " m (" + fmt("%.2f", ratio_lo) +
         "–" + fmt("%.2f", ratio_hi) + " times λ*), " + std::to_string(inside) + " of " +
         std::to_string(n) + " in the field washboards' " + fmt("%g", w.field_min_m) + "–" +
         fmt("%g", w.field_max_m) +
         " m (Mays & Faybishenko 2000), and the excitation frequency v/λ stays within " +
         fmt("%.3g", f_lo) + "–" + fmt("%.3g", f_hi) + " Hz (Fig. " +
         figure_number(figures, "wavelength_speed") + ").";
}

// The paper's own field range and how it entered the model: by construction.
std::string paper_field_sentence(const WavelengthSelection& w) {
  long n = 0, inside = 0;
  for (const WavelengthRun& r : w.speeds) {
    const double l = r.selected_m();
    if (r.speed_m_s < w.paper_speed_min_m_s || r.speed_m_s > w.paper_speed_max_m_s ||
        !std::isfinite(l))
      continue;
    ++n;
    inside += l >= w.paper_field_min_m && l <= w.paper_field_max_m;
  }
  return " The paper's §5 takes λ = " + fmt("%g", w.paper_field_min_m) + "–" +
         fmt("%g", w.paper_field_max_m) + " m at v = " + fmt("%g", w.paper_speed_min_m_s) + "–" +
         fmt("%g", w.paper_speed_max_m_s) +
         " m/s from field observations and chose ω0 from it (λ ≈ 2πv/ω0), so agreement with "
         "that range is by construction: " +
         std::to_string(inside) + " of the " + std::to_string(n) + " speeds run in it lie inside.";
}

// "The measured profile a.csv (v = 8 m/s): dominant wavelength 0.52 m, 0.93 times the
// model's 0.5632 m at that speed, inside the field range."
std::string measured_sentence(const WavelengthSelection& w, const MeasuredProfile& m) {
  const std::string head = " The measured profile " + m.name + " (v = " + fmt("%g", m.speed_m_s) +
                           " m/s, " + table_number(m.length_m) + " m)";
  if (!std::isfinite(m.dominant_m)) return head + " has no dominant wavelength: " + m.reason + ".";
  const WavelengthRun* model = w.at(m.speed_m_s);
  const double l = model ? model->selected_m() : std::nan("");
  return head + ": dominant wavelength " + table_number(m.dominant_m) + " m, " +
         (std::isfinite(l) ? fmt("%.2f", m.dominant_m / l) + " times the model's " +
                                 table_number(l) + " m at that speed, "
                           : std::string("the model's run at that speed gave none, ")) +
         (in_field(w, m.dominant_m) ? "inside" : "outside") + " the field range.";
}

void wavelength_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                        std::vector<Finding>& out) {
  if (!d.wavelength.ran) return;
  std::string text = wavelength_at_speed(d, figures) + wavelength_by_speed(d, figures) +
                     paper_field_sentence(d.wavelength);
  for (const MeasuredProfile& m : d.wavelength.measured) text += measured_sentence(d.wavelength, m);
  const double ratio = d.wavelength.at_speed.rms_ratio();
  out.push_back(
      {std::isfinite(ratio) && ratio >= 1 ? "The rough road grows" : "The rough road flattens",
       text});
}

// "fig9 (λ = 1 m, b = 20000 kg/s; the estimate: corrugated) is corrugated in 31, flattened in
// 0 and marginal in 1 of 32 sampled vehicle laws"
std::string uncertain_case_sentence(const UncertainCase& c) {
  const int ran = static_cast<int>(c.growth_ratios.size());
  std::string text = "\"" + c.name + "\" (λ = " + fmt("%g", c.wavelength_m) +
                     " m, b = " + prose_number(c.damping_kg_s) +
                     " kg/s; the estimate: " + sim::to_string(c.point_phase) +
                     ") is corrugated in " + std::to_string(c.counts[0]) + ", flattened in " +
                     std::to_string(c.counts[1]) + " and marginal in " +
                     std::to_string(c.counts[2]) + " of " + std::to_string(ran) +
                     " sampled vehicle laws";
  if (ran > 1) {
    std::vector<double> g = c.growth_ratios;
    std::sort(g.begin(), g.end());
    text += ", G(T)/G(0) " + printed_range(g.front(), g.back(), " in each", "from ");
  }
  if (c.failed > 0) {
    text += " (" + std::to_string(c.failed) + " more failed: " + c.first_failure + ")";
  }
  return text;
}

void uncertainty_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                         std::vector<Finding>& out) {
  const Uncertainty& u = d.uncertainty;
  if (!u.ran) return;
  std::vector<std::string> parts, leads;
  for (const UncertaintyMethod& m : u.methods) {
    if (m.outcome.failed) {
      parts.push_back("The " + m.method +
                      " fit's uncertainty could not be sampled: " + m.outcome.message + ".");
      leads.push_back("unknown with the " + m.method + " fit (not sampled)");
      continue;
    }
    for (const UncertainCase& c : m.cases)
      parts.push_back("With the " + m.method + " fit's laws, " + uncertain_case_sentence(c) + ".");
    int uncertain = 0, flips = 0;
    for (std::size_t k = 0; k < m.point.size(); ++k) {
      const int ran = m.samples - m.failed[k];
      const int same = m.cells[k][m.point[k] == sim::Phase::kCorrugated  ? 0
                                  : m.point[k] == sim::Phase::kFlattened ? 1
                                                                         : 2];
      uncertain += m.cells[k][0] > 0 && m.cells[k][0] < ran;
      flips += 2 * same < ran;  // most samples disagree with the estimate
    }
    const std::string how = u.source == "monte-carlo"
                                ? std::to_string(m.samples) + " of its Monte-Carlo refits"
                                : std::to_string(m.samples) +
                                      " laws drawn from its estimate's normal with the full "
                                      "delta-method covariance";
    parts.push_back("The " + m.method + " fit's sampled laws (" + how + ") over the coarse " +
                    std::to_string(u.axis_values[0].size()) + " × " +
                    std::to_string(u.axis_values[1].size()) + " map (Fig. " +
                    figure_number(figures, "uncertainty_" + m.method) +
                    "): " + std::to_string(uncertain) + " of " + std::to_string(m.point.size()) +
                    " cells are corrugated for some sampled laws and not for others; in " +
                    std::to_string(flips) + (flips == 1 ? " cell" : " cells") +
                    " most samples disagree with the estimate's phase.");
    leads.push_back(std::to_string(uncertain) + " of " + std::to_string(m.point.size()) +
                    " with the " + m.method + " fit");
  }
  out.push_back({"How sure the phases are",
                 "Over each fit's sampled uncertainty, the map cells in doubt are " +
                     joined(leads, " and ") + " (" + sim::to_string(u.method) +
                     " runs; probabilities with binomial standard errors in "
                     "data/phase_uncertainty.csv).",
                 "", parts});
}

// "corrugated at 0–0.2 (G(T)/G(0) 1.02 to 1.01), flattened at 0.3–0.5 (G(T)/G(0) 0.41 to
// 0.02)": the runs of one phase along the shares.
std::string traffic_case_sentence(const std::vector<TrafficRun>& runs) {
  std::vector<std::string> parts;
  for (std::size_t a = 0; a < runs.size();) {
    std::size_t b = a;
    const bool failed = runs[a].outcome.failed;
    while (b + 1 < runs.size() && runs[b + 1].outcome.failed == failed &&
           (failed || runs[b + 1].phase == runs[a].phase)) {
      ++b;
    }
    const std::string at = fmt("%g", runs[a].share) + (b > a ? "–" + fmt("%g", runs[b].share) : "");
    parts.push_back(
        failed
            ? "failed at " + at + " (" + runs[a].outcome.message + ")"
            : std::string(sim::to_string(runs[a].phase)) + " at " + at + " (G(T)/G(0) " +
                  (b > a ? printed_range(runs[a].growth_ratio, runs[b].growth_ratio, " throughout")
                         : table_number(runs[a].growth_ratio)) +
                  ")");
    a = b + 1;
  }
  return joined(parts, ", ");
}

void traffic_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                     std::vector<Finding>& out) {
  const MixedTraffic& t = d.traffic;
  if (!t.ran) return;
  std::vector<std::string> details = {"The " + t.heavy_name + ": " + fmt("%g", t.heavy.mass_kg) +
                                      " kg at " + fmt("%.0f", t.heavy_pressure_Pa) + " Pa, " +
                                      fitted_load_phrase(t) + "."};
  int changed = 0, compared = 0;
  for (const TrafficMethod& m : t.methods) {
    if (m.outcome.failed) {
      details.push_back(m.method + ": " + m.outcome.message + ".");
      continue;
    }
    std::vector<std::string> cases;
    for (std::size_t i = 0; i < t.case_names.size(); ++i) {
      cases.push_back("\"" + t.case_names[i] + "\" " + traffic_case_sentence(m.cases[i]));
      const std::vector<TrafficRun>& runs = m.cases[i];
      if (runs.size() < 2 || runs.front().outcome.failed || runs.back().outcome.failed) continue;
      ++compared;
      changed += runs.front().phase != runs.back().phase;
    }
    details.push_back("With the " + m.method + " fit's laws, " + joined(cases) + ".");
  }
  const std::string share = t.shares.empty() ? "" : fmt("%g", t.shares.back());
  out.push_back({"Mixed traffic",
                 "A share of " + share + " of the loading time under a " + t.heavy_name +
                     " changes the phase of " + std::to_string(changed) + " of " +
                     std::to_string(compared) +
                     " cases and fit methods against the car alone (Fig. " +
                     figure_number(figures, "mixed_traffic") + ", " + sim::to_string(t.method) +
                     ")." + far_extrapolation_sentence(t),
                 "", details});
}

void heun_finding(const Facts& d, std::vector<Finding>& out) {
  const sim::Method configured = d.settings.solver.method;
  const std::string ours = configured == sim::Method::kMacCormack
                               ? "The report's runs use MacCormack, as the paper's text says."
                               : "The report's runs use " +
                                     std::string(sim::to_string(configured)) +
                                     " (the paper's text uses MacCormack).";
  const std::string on_case = d.cases.empty() ? "" : " on case \"" + d.cases.front().name + "\"";
  if (d.heun.blew_up) {
    out.push_back({"The appendix's scheme",
                   "Heun's method with central differences (appendix B, as printed) is unstable "
                   "for advection: it blew up when run" +
                       on_case + ".",
                   "",
                   {d.heun.message + ".", ours}});
    return;
  }
  out.push_back({"The appendix's scheme",
                 d.heun.outcome.failed
                     ? "The heun-central check could not be run: " + d.heun.outcome.message
                     : "heun-central did not blow up within " + fmt("%g", d.heun.duration_s) +
                           " s: " + d.heun.message});
}

void fast_solver_finding(const Facts& d, std::vector<Finding>& out) {
  const std::string configured = sim::to_string(d.settings.solver.method);
  if (d.settings.solver.method == sim::Method::kQuasiStatic) {
    out.push_back({"The fast solver",
                   "The report's cases were run with quasi-static (Z as the exact periodic "
                   "response to H, H by adaptive Dormand–Prince) only: the configured solver is "
                   "quasi-static itself, so there is no second solver to hold it against."});
    return;
  }
  std::vector<std::string> agree, speed;
  double worst = 0;
  int failed = 0;
  for (const CaseRun& run : d.cases) {
    const CaseRun* q = find_run(d.cases_quasi, run.name);
    if (q && q->outcome.failed) {
      ++failed;
      agree.push_back("\"" + run.name + "\": the quasi-static run failed (" + q->outcome.message +
                      ")");
    } else if (q) {
      const double difference = max_relative_difference(run.result, q->result);
      worst = std::max(worst, difference);
      agree.push_back("\"" + run.name + "\": largest relative difference in G " +
                      fmt("%.2g", 100 * difference) + " %");
      const double ratio =
          q->result.stats.wall_s > 0 ? run.result.stats.wall_s / q->result.stats.wall_s : 0;
      speed.push_back(fmt("%.0f", ratio) + "×");
    }
  }
  out.push_back({"The fast solver",
                 "quasi-static (Z as the exact periodic response to H, H by adaptive "
                 "Dormand–Prince) against " +
                     configured + " over the whole run: G differs by at most " +
                     fmt("%.2g", 100 * worst) + " %" +
                     (failed ? " where both ran (" + std::to_string(failed) + " failed)" : "") +
                     ". Measured speed-up in wall time: ",
                 joined(speed, ", ") + ".", agree});
}

void linear_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                    std::vector<Finding>& out) {
  if (d.linear.empty()) return;
  double worst_mac = 0, worst_quasi = 0, worst_k = 0, worst_away = 0;
  bool grows = false, decays = false, any_away = false;
  for (const LinearCheck& r : d.linear) {
    if (r.outcome.failed) continue;
    const double mac = std::fabs(r.maccormack_per_s / r.analytic_per_s - 1);
    if (mac > worst_mac) {
      worst_mac = mac;
      worst_k = r.wavenumber;
    }
    worst_quasi = std::max(worst_quasi, std::fabs(r.quasi_static_per_s / r.analytic_per_s - 1));
    if (std::fabs(r.wavenumber - 1) > kResonanceBand) {
      any_away = true;
      worst_away = std::max(worst_away, mac);
    }
    (r.analytic_per_s > 0 ? grows : decays) = true;
  }
  const LinearDesign& design = d.linear_design;
  const std::string cells = std::to_string(design.cells) + " cells";
  const std::string band = "|k − 1| ≤ " + fmt("%g", kResonanceBand);
  std::string where;
  if (std::fabs(worst_k - 1) <= kResonanceBand) {
    where =
        " MacCormack's largest error (at k = " + fmt("%g", worst_k) +
        ") lies next to the resonance k = 1 (" + band +
        "), where σ changes fastest with k and the scheme's dispersion at " + cells +
        " matters most" +
        (any_away ? "; away from it the errors are at most " + fmt("%.2g", 100 * worst_away) + " %."
                  : ".");
  } else {
    where = " MacCormack's largest error is at k = " + fmt("%g", worst_k) +
            ", away from the resonance k = 1.";
  }
  const std::string kinds = grows && decays ? "growing and decaying"
                            : grows         ? "all growing"
                                            : "all decaying";
  out.push_back({"Linear theory",
                 "The measured growth rate of G matches the analytic σ to within " +
                     fmt("%.2g", 100 * worst_mac) + " % (MacCormack, " + cells + ") and " +
                     fmt("%.2g", 100 * worst_quasi) + " % (quasi-static) over " +
                     std::to_string(d.linear.size()) + " wavelengths, " + kinds + " (Fig. " +
                     figure_number(figures, "linear_theory") + ").",
                 "",
                 {"Constant softness (μ = " + prose_number(design.mu) + ") and a " +
                      fmt("%g", 1e6 * design.initial_amplitude_m) + " μm amplitude.",
                  where.substr(1)}});
}

// G(T)/G(0) to four digits, or to as many as show its distance from 1 when four round it to 1: a
// marginal "1" would hide which way the amplitude went.
std::string growth_ratio_text(double ratio) {
  const double off = std::fabs(ratio - 1);
  if (table_number(ratio) != "1" || !(off > 0)) return table_number(ratio);
  const int digits = std::min(17, static_cast<int>(std::ceil(-std::log10(off))) + 2);
  return formatted(("%." + std::to_string(digits) + "g").c_str(), ratio);
}

// The paper's case a run is (same λ and b), or null when it is none of them.
const PaperCase* paper_case_of(const CaseRun& run) {
  for (const PaperCase& p : paper_cases()) {
    if (p.wavelength_m == run.c.wavelength_m && p.damping_kg_s == run.c.damping_kg_s) return &p;
  }
  return nullptr;
}

// "with fit: global-ode" / "not with fit: paper (\"fig9\" marginal, G(T)/G(0) = 1.0000017)": which
// fitted laws give the phases the paper states for its cases.
std::string fitted_laws_lead(const Facts& d) {
  std::vector<std::string> holds, fails;
  std::vector<std::string> laws;
  for (const CaseRun& run : d.cases_fitted) {
    if (std::find(laws.begin(), laws.end(), run.law) == laws.end()) laws.push_back(run.law);
  }
  for (const std::string& law : laws) {
    std::vector<std::string> wrong;
    bool judged = false;
    for (const CaseRun& run : d.cases_fitted) {
      const PaperCase* p = paper_case_of(run);
      if (run.law != law || !p) continue;
      judged = true;
      if (run.outcome.failed) {
        wrong.push_back("\"" + run.name + "\" failed");
      } else if (run.result.phase != p->stated) {
        wrong.push_back("\"" + run.name + "\" " + sim::to_string(run.result.phase) +
                        ", G(T)/G(0) = " + growth_ratio_text(run.result.growth_ratio));
      }
    }
    if (!judged) continue;
    (wrong.empty() ? holds : fails)
        .push_back(law + (wrong.empty() ? "" : " (" + joined(wrong, ", ") + ")"));
  }
  if (holds.empty() && fails.empty()) return "";
  const std::string outcome = "The paper's stated outcome (" + paper_statement() + ")";
  if (fails.empty())
    return outcome + " holds with every fitted vehicle law: " + joined(holds, ", ") + ".";
  if (holds.empty())
    return outcome + " holds with no fitted vehicle law: " + joined(fails, "; ") + ".";
  return outcome + " holds with " + joined(holds, ", ") + " but not with " + joined(fails, "; ") +
         ".";
}

void fitted_laws_finding(const Facts& d, std::vector<Finding>& out) {
  std::vector<std::string> fitted;
  for (const CaseRun& run : d.cases_fitted) {
    fitted.push_back("\"" + run.name + "\" with " + run.law + ": " +
                     (run.outcome.failed ? "the run failed (" + run.outcome.message + ")"
                                         : sim::to_string(run.result.phase) + std::string(" (") +
                                               growth_ratio_text(run.result.growth_ratio) + ")"));
  }
  if (fitted.empty()) return;
  const std::string lead = fitted_laws_lead(d);
  out.push_back({"The fitted vehicle laws in the road model",
                 lead + (lead.empty() ? "" : " ") +
                     "The cases run again (quasi-static) with each fit method's vehicle law "
                     "instead of Table 1: " +
                     joined(fitted) + "."});
}

// P_v against the largest pressure the paper method's laws were fitted to.
std::string extrapolation_reach(const fit::MethodResult& paper) {
  double largest_Pa = 0;
  for (const fit::LoadResult& load : paper.loads) {
    if (!load.excluded) largest_Pa = std::max(largest_Pa, load.pressure_Pa);
  }
  const double P_v = paper.vehicle.pressure_Pa;
  if (!(largest_Pa > 0)) return "to P_v = " + fmt("%.1f", P_v / 1e3) + " kPa";
  const double ratio = P_v / largest_Pa;
  return "to P_v = " + fmt("%.1f", P_v / 1e3) + " kPa, " +
         (ratio > 1
              ? fmt("%.1f", ratio) + " times the largest load's " + fmt("%.1f", largest_Pa / 1e3) +
                    " kPa"
              : "within the loads' pressures (largest " + fmt("%.1f", largest_Pa / 1e3) + " kPa)");
}

// The δH_c sentence: the delta method called overconfident only where the Monte-Carlo
// spread exceeds it by kOverconfidentFactor.
std::string dHc_spread(const fit::MethodResult& paper) {
  if (!paper.monte_carlo || !paper.vehicle.dHc_mm.sigma || !(*paper.vehicle.dHc_mm.sigma > 0))
    return "";
  const double delta = *paper.vehicle.dHc_mm.sigma, mc = paper.monte_carlo->sigma[4];
  const std::string numbers =
      "the delta method gives ±" + uncertainty(delta) + " mm, the Monte-Carlo spread over " +
      fit::count_noun(paper.monte_carlo->realisations, "re-fit") + " " + uncertainty(mc) +
      " mm (robust " + uncertainty(paper.monte_carlo->sigma_robust[4]) + " mm)";
  if (mc > kOverconfidentFactor * delta) {
    return " For δH_c at P_v " + numbers + ", " + fmt("%.0f", mc / delta) +
           " times as much: δH_c = (γ_b − γ_a)/(α − β) is far from linear where β is this "
           "uncertain, so its delta-method σ is overconfident for the paper method.";
  }
  return " For δH_c at P_v " + numbers + ": within a factor " + fmt("%g", kOverconfidentFactor) +
         " of each other.";
}

// Why the delta σ exceeds the Monte-Carlo spread, said only for the parameters where it does
// by more than kDeltaAboveSpreadFactor.
std::string delta_above_spread(const fit::MethodResult& paper) {
  if (!paper.monte_carlo) return "";
  static const char* const names[4] = {"α", "β", "γ_a", "γ_b"};
  std::vector<std::string> which;
  double lo = INFINITY, hi = 0;
  for (int k = 0; k < 4; ++k) {
    const fit::Estimate& e = param_of(paper.vehicle, k);
    const double mc = paper.monte_carlo->sigma[k];
    if (!e.sigma || !(mc > 0)) continue;
    const double ratio = *e.sigma / mc;
    if (ratio > kDeltaAboveSpreadFactor) {
      which.push_back(names[k]);
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
    }
  }
  if (which.empty()) return "";
  const std::string factor = fmt("%.1f", lo) == fmt("%.1f", hi)
                                 ? fmt("%.1f", lo)
                                 : fmt("%.1f", lo) + "–" + fmt("%.1f", hi);
  return " For " + joined(which, ", ") + " the delta-method σ is " + factor +
         " times the Monte-Carlo spread, for a reason: the residual scatter also holds the "
         "misfit of straight lines to curved data, which noise alone does not, and adjacent "
         "softness points share a reading.";
}

void vehicle_law_finding(const Facts& d, std::vector<Finding>& out) {
  const fit::MethodResult& paper = paper_method(d);
  if (!paper.vehicle.beta.sigma) return;
  std::string other;
  for (const fit::MethodResult& m : d.fit.methods) {
    if (m.name != fit::kMethodPaper && m.vehicle.beta.sigma) {
      other = " The " + m.name + " fit gives β = " + with_sigma(m.vehicle.beta) +
              " /mm and γ_b = " + with_sigma(m.vehicle.gamma_b) + ".";
    }
  }
  out.push_back({"How sure the vehicle law is",
                 "The paper's recipe extrapolates a quadratic in P " + extrapolation_reach(paper) +
                     ": β = " + with_sigma(paper.vehicle.beta) +
                     " /mm and γ_b = " + with_sigma(paper.vehicle.gamma_b) + " (delta method)." +
                     other + dHc_spread(paper) + delta_above_spread(paper)});
}

// "8–12 m/s" or "10 m/s": the span of a design's values.
std::string value_span(std::vector<double> values, const char* unit) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.empty()) return "";
  return fmt("%g", values.front()) + (values.size() > 1 ? "–" + fmt("%g", values.back()) : "") +
         " " + unit;
}

// "v = 8 m/s, ω0 = 125 rad/s"
std::string stripe_map_name(const StripeMap& m) {
  return "v = " + fmt("%g", m.speed_m_s) + " m/s, ω0 = " + fmt("%g", m.omega0_rad_s) + " rad/s";
}

std::string stripes_lead(const Stripes& s, const StripeVerdict& v) {
  std::vector<double> speeds, omegas;
  for (const StripeMap& m : s.maps) speeds.push_back(m.speed_m_s), omegas.push_back(m.omega0_rad_s);
  const std::string step = "one grid step (" + fmt("%.3g", 100 * s.step) + " %)";
  const std::string runs = v.failed == 0 ? std::to_string(v.maps) + " runs"
                                         : "the " + std::to_string(v.maps - v.failed) + " of " +
                                               std::to_string(v.maps) + " runs that ran";
  if (v.explained()) {
    return "The flattened stripes follow λ = n·2πv/ω0: in " + runs +
           " (v = " + value_span(speeds, "m/s") + ", ω0 = " + value_span(omegas, "rad/s") +
           ") each of the " + std::to_string(v.stripes) + " stripes lies within " + step +
           " of a harmonic n ≥ 2.";
  }
  int expected = 0;
  for (std::size_t n = 1; n < v.harmonic_rows.size(); ++n) expected += v.harmonic_rows[n];
  return "The stripes do not all follow λ = n·2πv/ω0: in " + runs + ", " +
         std::to_string(v.following) + " of " + std::to_string(v.stripes) + " stripes lie within " +
         step + " of a harmonic, and " + std::to_string(v.missing) + " of " +
         std::to_string(expected) + " harmonics n ≥ 2 have no stripe there.";
}

// The stripes that do not follow a harmonic: "v = 8 m/s, ω0 = 80 rad/s: λ = 1.52 m, 2.4 grid
// steps from n = 2".
std::string stripes_astray(const Stripes& s) {
  std::vector<std::string> parts;
  for (const StripeMap& m : s.maps) {
    if (m.outcome.failed) {
      parts.push_back(stripe_map_name(m) + ": the run failed (" + m.outcome.message + ")");
      continue;
    }
    for (const Stripe& st : locate_stripes(m, s.step)) {
      if (st.follows()) continue;
      parts.push_back(stripe_map_name(m) + ": λ = " + fmt("%.3g", m.wavelengths_m[st.row]) +
                      " m, " + fmt("%.2g", st.offset_steps) +
                      " grid steps from n = " + std::to_string(st.n));
    }
  }
  return parts.empty() ? "" : " Off a harmonic: " + joined(parts) + ".";
}

void stripes_finding(const Facts& d, std::vector<Finding>& out) {
  const Stripes& s = d.stripes;
  if (!s.ran || s.maps.empty()) return;
  const StripeVerdict v = stripe_verdict(s);
  std::string text = stripes_lead(s, v);
  if (v.following > 0) {
    std::vector<double> resonances;
    for (const StripeMap& m : s.maps) resonances.push_back(m.resonance_m);
    const auto [lo, hi] = std::minmax_element(resonances.begin(), resonances.end());
    text += " With 2πv/ω0 from " + table_number(*lo) + " to " + table_number(*hi) +
            " m, a following stripe's most flattened row lies " + fmt("%+.2g", 100 * v.offset_min) +
            " % to " + fmt("%+.2g", 100 * v.offset_max) + " % from n·2πv/ω0" +
            (v.offset_min > 0 ? ", always above it." : ".");
  }
  text += stripes_astray(s);
  if (v.band_max > 0) {
    text += " The harmonic n = 1 is no stripe: below " +
            printed_range(v.band_min, v.band_max, "", "") +
            " times 2πv/ω0 every run has flattened cells at these dampings, the band where the "
            "modes decay.";
  }
  std::vector<std::string> rows;
  for (std::size_t n = 0; n < v.harmonic_rows.size(); ++n) {
    if (v.harmonic_rows[n] == 0) continue;
    rows.push_back(std::to_string(v.standing_out[n]) + " of " + std::to_string(v.harmonic_rows[n]) +
                   " runs for n = " + std::to_string(n + 1));
  }
  if (!rows.empty()) {
    text += " The row nearest n·2πv/ω0 has more flattened cells than the rows beside it in " +
            joined(rows, ", ") + ".";
  }
  std::vector<std::string> dampings;
  if (!s.maps.empty())
    for (double b : s.maps.front().dampings_kg_s) dampings.push_back(prose_number(b));
  text += " (Height reading, quasi-static, b = " + joined(dampings, ", ") +
          " kg/s, λ on one log grid of step " + fmt("%.3g", 100 * s.step) + " % from 0.8 to " +
          fmt("%g", s.harmonics + 0.4) + " times 2πv/ω0; table \"The flattened stripes\".)";
  out.push_back({"The flattened stripes, tested", text});
}

// "1 mm", "1 cm" as the paper writes its amplitudes.
std::string amplitude_text(double h0_m) {
  return h0_m >= 1e-2 ? fmt("%g", 1e2 * h0_m) + " cm" : fmt("%g", 1e3 * h0_m) + " mm";
}

// One case in one reading over the amplitudes and times: "b = 2·10⁴ kg/s corrugated in 6 of 9
// (marginal at h0 = 1 mm, T = 0.5 h, 1 h, 2 h), G(T)/G(0) 1.009 to 5.38"
std::string sensitivity_case(const Sensitivity& s, sim::SoftnessArgument reading,
                             const std::string& name) {
  int held = 0, ran = 0;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  double damping = 0;
  sim::Phase stated = sim::Phase::kMarginal;
  std::vector<std::string> misses;
  for (double h0 : s.amplitudes_m) {
    for (sim::Phase phase : {sim::Phase::kCorrugated, sim::Phase::kFlattened, sim::Phase::kMarginal,
                             sim::Phase::kUndetermined}) {
      std::vector<std::string> times;
      for (const SensitivityCell& c : s.cells) {
        if (c.reading != reading || c.name != name || c.amplitude_m != h0) continue;
        damping = c.damping_kg_s, stated = c.stated;
        if (c.outcome.failed || c.phase != phase) continue;
        if (phase == c.stated) continue;
        times.push_back(duration_text(c.duration_s));
      }
      if (!times.empty())
        misses.push_back(std::string(sim::to_string(phase)) + " at h0 = " + amplitude_text(h0) +
                         ", T = " + joined(times, ", "));
    }
  }
  std::vector<std::string> failed;
  for (const SensitivityCell& c : s.cells) {
    if (c.reading != reading || c.name != name) continue;
    if (c.outcome.failed) {
      failed.push_back("h0 = " + amplitude_text(c.amplitude_m) +
                       ", T = " + duration_text(c.duration_s) + ": " + c.outcome.message);
      continue;
    }
    ++ran;
    held += c.phase == c.stated;
    lo = std::min(lo, c.growth_ratio), hi = std::max(hi, c.growth_ratio);
  }
  std::string text = "b = " + prose_number(damping) + " kg/s " + sim::to_string(stated) + " in " +
                     std::to_string(held) + " of " + std::to_string(ran);
  if (!misses.empty()) text += " (" + joined(misses) + ")";
  if (ran > 0) text += ", G(T)/G(0) " + printed_range(lo, hi, " in each", "");
  if (!failed.empty()) text += " (failed: " + joined(failed) + ")";
  return text;
}

// The (h0, T) at which every paper case in `reading` gave its stated phase, of those run.
std::pair<int, int> sensitivity_held(const Sensitivity& s, sim::SoftnessArgument reading) {
  int held = 0, all = 0;
  for (double h0 : s.amplitudes_m) {
    for (double T : s.durations_s) {
      bool ok = true, any = false;
      for (const SensitivityCell& c : s.cells) {
        if (c.reading != reading || c.amplitude_m != h0 || c.duration_s != T) continue;
        any = true;
        ok = ok && !c.outcome.failed && c.phase == c.stated;
      }
      all += any;
      held += any && ok;
    }
  }
  return {held, all};
}

void sensitivity_finding(const Facts& d, std::vector<Finding>& out) {
  const Sensitivity& s = d.sensitivity;
  if (!s.ran || s.cells.empty()) return;
  const auto height = sensitivity_held(s, sim::SoftnessArgument::kHeight);
  const auto settlement = sensitivity_held(s, sim::SoftnessArgument::kSettlement);
  std::string text = "The paper's two outcomes hold in " + std::to_string(height.first) + " of " +
                     std::to_string(height.second) +
                     " combinations of initial amplitude h0 and road time T with the height "
                     "reading and in " +
                     std::to_string(settlement.first) + " of " + std::to_string(settlement.second) +
                     " with the settlement reading.";
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    std::vector<std::string> cases;
    for (const PaperCase& p : paper_cases()) cases.push_back(sensitivity_case(s, reading, p.name));
    text += std::string(" ") +
            (reading == sim::SoftnessArgument::kHeight ? "Height" : "Settlement") +
            " reading: " + joined(cases) + ".";
  }
  std::vector<std::string> amplitudes, times;
  for (double h0 : s.amplitudes_m) amplitudes.push_back(amplitude_text(h0));
  for (double T : s.durations_s) times.push_back(duration_text(T));
  text += " (h0 = " + joined(amplitudes, ", ") + "; T = " + joined(times, ", ") + "; " +
          paper_statement() +
          " in the paper, its h0 = 1 cm and T = 1 h; quasi-static on the "
          "paper's grid; table \"Sensitivity\".)";
  out.push_back({"Sensitivity to the initial amplitude and the road time", text});
}

}  // namespace

// Every run or check of the report's own that failed, one "what: why" each.
std::vector<std::string> report_failures(const Facts& d) {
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
  for (const ReadingRun& r : d.readings) {
    if (r.run.outcome.failed) {
      out.push_back("the paper's case \"" + r.run.name + "\" with the " + reading_name(r.reading) +
                    " reading (" + sim::to_string(r.run.solver.method) +
                    "): " + r.run.outcome.message);
    }
  }
  for (const LinearCheck& r : d.linear) {
    if (r.outcome.failed) {
      out.push_back("linear-theory check at λ = " + table_number(r.wavelength_m) +
                    " m: " + r.outcome.message);
    }
  }
  if (d.heun.outcome.failed) out.push_back("heun-central check: " + d.heun.outcome.message);
  for (const auto& [reading, map] :
       {std::pair{"height", &d.sweep_height}, std::pair{"settlement", &d.sweep_settlement}}) {
    for (const MapCheck* check : {&map->refined, &map->solvers}) {
      if (check->outcome.failed) {
        out.push_back(std::string("the ") + reading + " map's check with " + check->what + ": " +
                      check->outcome.message);
      }
    }
    if (map->paper_grid_outcome.failed) {
      out.push_back(std::string("the ") + reading +
                    " map on the paper's grid: " + map->paper_grid_outcome.message);
    }
  }
  for (const UncertaintyMethod& m : d.uncertainty.methods) {
    if (m.outcome.failed) out.push_back("uncertainty (" + m.method + "): " + m.outcome.message);
  }
  for (const TrafficMethod& m : d.traffic.methods) {
    if (m.outcome.failed) {
      out.push_back("mixed traffic (" + m.method + "): " + m.outcome.message);
      continue;
    }
    for (std::size_t c = 0; c < m.cases.size(); ++c) {
      for (const TrafficRun& r : m.cases[c]) {
        if (!r.outcome.failed) continue;
        const std::string name = c < d.traffic.case_names.size() ? d.traffic.case_names[c] : "?";
        out.push_back("mixed traffic (" + m.method + ") on case \"" + name + "\" at a share of " +
                      fmt("%g", r.share) + ": " + r.outcome.message);
      }
    }
  }
  for (const StripeMap& m : d.stripes.maps) {
    if (m.outcome.failed) {
      out.push_back("the stripes' map at v = " + fmt("%g", m.speed_m_s) +
                    " m/s, ω0 = " + fmt("%g", m.omega0_rad_s) + " rad/s: " + m.outcome.message);
    }
  }
  for (const SensitivityCell& c : d.sensitivity.cells) {
    if (c.outcome.failed) {
      out.push_back("the sensitivity run of \"" + c.name + "\" with the " +
                    reading_name(c.reading) + " reading at h0 = " + fmt("%g", c.amplitude_m) +
                    " m, T = " + fmt("%g", c.duration_s) + " s: " + c.outcome.message);
    }
  }
  const WavelengthSelection& w = d.wavelength;
  std::vector<const WavelengthRun*> rough = {&w.at_speed};
  for (const WavelengthRun& r : w.speeds)
    if (r.speed_m_s != w.at_speed.speed_m_s) rough.push_back(&r);
  for (const WavelengthRun* r : rough) {
    if (w.ran && r->run.outcome.failed) {
      out.push_back("the rough road at v = " + fmt("%g", r->speed_m_s) +
                    " m/s: " + r->run.outcome.message);
    }
  }
  for (const OnsetMap& m : d.onset.maps) {
    const std::string what =
        std::string("the onset map with the ") + reading_name(m.reading) + " reading";
    if (m.outcome.failed) out.push_back(what + ": " + m.outcome.message);
    if (m.refined_outcome.failed)
      out.push_back(what + ", its rows on the refined grid: " + m.refined_outcome.message);
  }
  for (const auto* list : {&d.contact.cases, &d.contact.column}) {
    for (const ContactRun& r : *list) {
      for (const CaseRun* run : {&r.bilateral, &r.unilateral}) {
        if (!run->outcome.failed) continue;
        out.push_back("the contact comparison's run " +
                      (r.name.empty() ? "at λ = " + fmt("%g", r.wavelength_m) +
                                            " m, b = " + fmt("%g", r.damping_kg_s) +
                                            " kg/s, v = " + fmt("%g", r.speed_m_s) + " m/s"
                                      : "of \"" + r.name + "\"") +
                      " with " + (run == &r.unilateral ? "unilateral" : "bilateral") +
                      " contact (characteristics): " + run->outcome.message);
      }
    }
  }
  for (const RoughnessRun& r : d.roughness.runs) {
    if (!r.run.outcome.failed) continue;
    out.push_back("the roughness scan at rms " + fmt("%g", r.rms0_m * 1e3) +
                  " mm, v = " + fmt("%g", r.speed_m_s) + " m/s, " + reading_name(r.reading) +
                  " reading: " + r.run.outcome.message);
  }
  return out;
}

std::string fitted_load_phrase(const MixedTraffic& t) {
  if (t.fitted.empty()) return "no fit to compare its pressure with";
  const bool below = t.heavy_pressure_Pa < t.fitted.min_Pa;
  std::string text = t.outside_factor == 1 ? std::string("within the fitted loads")
                                           : fmt("%.3g", t.outside_factor) + " times the " +
                                                 (below ? "smallest" : "largest") + " fitted load";
  if (t.extrapolated) {
    text += ": its law is an extrapolation beyond the paper's own " + fmt("%.3g", t.paper_factor) +
            " times";
  }
  return text;
}

std::string far_extrapolation_sentence(const MixedTraffic& t) {
  if (!t.far_extrapolated) return "";
  return " The " + t.heavy_name + "'s law is the fit's P-laws " + fmt("%.3g", t.outside_factor) +
         " times beyond the fitted loads' pressures, more than " + fmt("%.0f", t.far_limit) +
         " times: an extrapolation the data do not support, so its runs show what that law "
         "gives, not what the soil does.";
}

std::vector<Finding> report_findings(const Facts& d) {
  const std::vector<FigureSpec> figures = report_figures(d);
  std::vector<Finding> out;
  failures_finding(d, out);
  cases_finding(d, out);
  readings_finding(d, figures, out);
  phase_map_finding(d, figures, out);
  stripes_finding(d, out);
  sensitivity_finding(d, out);
  wavelength_finding(d, figures, out);
  roughness_finding(d, figures, out);
  onset_finding(d, figures, out);
  uncertainty_finding(d, figures, out);
  traffic_finding(d, figures, out);
  grading_finding(d, figures, out);
  contact_finding(d, figures, out);
  heun_finding(d, out);
  fast_solver_finding(d, out);
  linear_finding(d, figures, out);
  fitted_laws_finding(d, out);
  vehicle_law_finding(d, out);
  for (Finding& f : out) lead_then_list(f);
  return out;
}

}  // namespace washboard::report
