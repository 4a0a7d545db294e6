#include "report/findings.h"

#include <algorithm>
#include <cmath>

#include "report/figure_data.h"
#include "report/number_format.h"

namespace washboard::report {
namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

std::string with_sigma(const fit::Estimate& e) {
  return with_uncertainty(e.value, e.sigma ? *e.sigma : std::nan(""));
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

std::vector<Finding> old_findings(const ReportData& d, const std::vector<FigureSpec>& figures) {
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
                                          sim::to_string(d.settings.solver.method) + ", " +
                                          fmt("%g", d.settings.solver.duration_s) +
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
                     std::string(d.settings.road.softness_argument == sim::SoftnessArgument::kHeight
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
                     std::string(sim::to_string(d.settings.solver.method)) +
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

}  // namespace

std::vector<Finding> report_findings(const ReportData& d) {
  return old_findings(d, report_figures(d));
}

}  // namespace washboard::report
