#include "report/facts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "law/softness_law.h"
#include "report/number_format.h"

namespace washboard::report {

const fit::MethodResult& paper_method(const Facts& d) {
  return d.fit.method(fit::kMethodPaper);
}

const char* reading_name(sim::SoftnessArgument a) {
  return a == sim::SoftnessArgument::kHeight ? "height" : "settlement";
}

const fit::Estimate& param_of(const fit::VehicleEstimate& v, int k) {
  return k == 0 ? v.alpha : k == 1 ? v.beta : k == 2 ? v.gamma_a : k == 3 ? v.gamma_b : v.dHc_mm;
}

double truth_of(const law::SoftnessLaw& t, int k) {
  return k < 4 ? t.parameters()[k] : t.crossover_mm();
}

// Table 1 of the paper, from the one place it is written (the law's default); its δH_c is
// where the two lines cross (the paper prints it rounded, -9.23 mm).
double table1(int k) {
  return truth_of(law::SoftnessLaw{}, k);
}

const char* const kVehicleParams[5] = {"α [1/mm]", "β [1/mm]", "γ_a", "γ_b", "δH_c [mm]"};
const char* const kVehicleKeys[5] = {"alpha", "beta", "gamma_a", "gamma_b", "dHc_mm"};

std::string phase_counts(const PhaseMap& s) {
  std::size_t n[4] = {0, 0, 0, 0};
  if (!s.labels.empty()) {
    for (sim::Phase p : s.labels) ++n[static_cast<int>(p)];
  } else {
    for (const auto& c : s.result.cells) ++n[static_cast<int>(c.phase)];
  }
  std::string text = std::to_string(n[0]) + " corrugated, " + std::to_string(n[1]) +
                     " flattened, " + std::to_string(n[2]) + " marginal";
  if (n[3] > 0) text += ", " + std::to_string(n[3]) + " undetermined";
  return text;
}

std::string grid_description(const Settings& settings) {
  const sim::SolverOptions& s = settings.solver;
  if (s.grid == sim::Grid::kPerWavelength) return std::to_string(s.cells) + " cells per wavelength";
  const std::string resonance = formatted("%.3g", sim::resonance_wavelength_m(settings.vehicle));
  return "at least " + std::to_string(s.cells) + " cells per wavelength and " +
         std::to_string(s.resonance_cells) + " per resonance wavelength 2πv/ω0 (" + resonance +
         " m for the configured vehicle)";
}

std::string cell_description(const PhaseMap& s, std::size_t index) {
  std::vector<std::string> parts(s.axis_values.size());
  std::size_t rest = index;
  for (std::size_t a = s.axis_values.size(); a-- > 0;) {
    const double v = s.axis_values[a][rest % s.axis_values[a].size()];
    rest /= s.axis_values[a].size();
    const std::string& name = s.parameters[a];
    parts[a] = name == "wavelength_m"   ? "λ = " + formatted("%.3g", v) + " m"
               : name == "damping_kg_s" ? "b = " + prose_number(v, "%.3g") + " kg/s"
               : name == "speed_m_s"    ? "v = " + formatted("%.4g", v) + " m/s"
               : name == "omega0_rad_s" ? "ω0 = " + formatted("%.4g", v) + " rad/s"
               : name == "mass_kg"      ? "M = " + formatted("%.4g", v) + " kg"
                                        : name + " = " + formatted("%.4g", v);
  }
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

long long paper_grid_changes(const PhaseMap& s) {
  if (s.paper_grid.size() != s.result.cells.size()) return -1;
  long long changed = 0;
  for (std::size_t i = 0; i < s.paper_grid.size(); ++i) {
    changed += s.paper_grid[i] != s.result.cells[i].phase;
  }
  return changed;
}

std::size_t rule_changes(const PhaseMap& s) {
  std::size_t n = 0;
  for (const sim::SweepCell& c : s.result.cells) n += c.phase != c.other_rule_phase;
  return n;
}

std::vector<std::size_t> outside_quasi_static_domain(const PhaseMap& s,
                                                     const sim::Vehicle& vehicle) {
  std::vector<std::size_t> out;
  const auto axis = std::find(s.parameters.begin(), s.parameters.end(), "damping_kg_s");
  if (!(s.quasi_static_min_gamma > 0) || axis == s.parameters.end()) return out;
  const std::size_t a = static_cast<std::size_t>(axis - s.parameters.begin());
  const double below = s.quasi_static_min_gamma * 2 * vehicle.mass_kg * vehicle.omega0_rad_s;
  for (std::size_t i = 0; i < s.result.cells.size(); ++i) {
    const std::vector<double>& v = s.result.cells[i].values;
    if (a < v.size() && v[a] < below) out.push_back(i);
  }
  return out;
}

std::size_t checked_among(const MapCheck& check, const std::vector<std::size_t>& cells) {
  std::size_t n = 0;
  for (std::size_t c : check.cells) n += std::find(cells.begin(), cells.end(), c) != cells.end();
  return n;
}

MapCheckSummary summarize(const MapCheck& check, const sim::SweepResult& map) {
  MapCheckSummary out;
  for (std::size_t i = 0; i < check.runs.size() && i < check.cells.size(); ++i) {
    const sim::SweepCell& a = map.cells[check.cells[i]];
    const sim::SweepCell& b = check.runs[i];
    ++out.checked;
    out.changed += a.phase != b.phase;
    const double change = a.growth_ratio > 0 ? std::fabs(b.growth_ratio / a.growth_ratio - 1) : 0;
    if (change > out.largest_change || out.checked == 1) {
      out.largest_change = change;
      out.largest_at = check.cells[i];
    }
  }
  return out;
}

double WavelengthRun::selected_m() const {
  const std::vector<double>& d = run.result.spectra.dominant_wavelength_m;
  if (run.outcome.failed || d.empty()) return std::nan("");
  return d.back();
}

namespace {
double rms_ratio_of(const CaseRun& run) {
  const std::vector<double>& rms = run.result.spectra.rms_m;
  if (run.outcome.failed || rms.size() < 2 || !(rms.front() > 0)) return std::nan("");
  return rms.back() / rms.front();
}
}  // namespace

double WavelengthRun::rms_ratio() const {
  return rms_ratio_of(run);
}

double RoughnessRun::rms_ratio() const {
  return refused.empty() ? rms_ratio_of(run) : std::nan("");
}

const WavelengthRun* WavelengthSelection::at(double speed_m_s) const {
  for (const WavelengthRun& r : speeds)
    if (r.speed_m_s == speed_m_s) return &r;
  return nullptr;
}

Probability probability(int k, int n) {
  if (n <= 0) return {std::nan(""), std::nan("")};
  const double p = static_cast<double>(k) / n;
  return {p, std::sqrt(p * (1 - p) / n)};
}

}  // namespace washboard::report
