#include "sim/solver.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/detail/characteristics.h"
#include "sim/detail/model.h"

namespace washboard::sim {

CaseResult run_case(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                    const SolverOptions& options, const Case& c, const RunControl& control) {
  return run_traffic({VehicleClass{"", vehicle, c.damping_kg_s, 1.0, law}}, road, options, c,
                     control);
}

CaseResult run_traffic(const std::vector<VehicleClass>& traffic, const Road& road,
                       const SolverOptions& options, const Case& c, const RunControl& control) {
  const auto start = std::chrono::steady_clock::now();
  // make_model refuses inputs sim::invalid_reason refuses (std::invalid_argument).
  const detail::Model model = detail::make_model(traffic, road, options, c);
  detail::Recorder recorder(model, options, c);
  RunStats stats;
  switch (options.method) {
    case Method::kMacCormack:
      detail::run_maccormack(model, options, control, recorder, stats);
      break;
    case Method::kHeunCentral:
      detail::run_heun_central(model, options, control, recorder, stats);
      break;
    case Method::kQuasiStatic:
      detail::run_quasi_static(model, options, control, recorder, stats);
      break;
    case Method::kCharacteristics:
      detail::run_characteristics(model, options, control, recorder, stats);
      break;
  }
  stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return detail::finish_case(recorder, stats, options.phase_rule);
}

CaseResult detail::finish_case(Recorder& recorder, const RunStats& stats, const PhaseRule& rule) {
  CaseResult result = std::move(recorder.result());
  const std::vector<double>& G = result.amplitude_m;
  result.phase = classify(G, rule);
  result.final_amplitude_m = G.back();
  result.growth_ratio = G.front() > 0 ? G.back() / G.front() : 0.0;
  result.trend_ratio = G.size() > 1 && G[1] > 0 ? G.back() / G[1] : 0.0;
  // half_amplitude_time_s: the recorder's, from the states the solver showed it.
  result.stats = stats;
  return result;
}

}  // namespace washboard::sim
