#include "report/facts.h"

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

std::string phase_counts(const PhaseMap& s) {
  int n[3] = {0, 0, 0};
  for (const auto& c : s.result.cells) {
    ++n[c.phase == sim::Phase::kCorrugated ? 0 : c.phase == sim::Phase::kFlattened ? 1 : 2];
  }
  return std::to_string(n[0]) + " corrugated, " + std::to_string(n[1]) + " flattened, " +
         std::to_string(n[2]) + " marginal";
}

}  // namespace washboard::report
