// A case result as the case JSON of docs/architecture.md §6.2.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/parameters.h"
#include "sim/solver.h"
#include "sim/traffic_clock.h"

namespace washboard::sim {

// Keys: case, solver, parameters (SI, unit-suffixed names), t_s, amplitude_m, mean_height_m,
// phase, growth_ratio, snapshots[] {t_s, x_m, H_m, Z_m}, stats {steps, cell_updates, wall_s}.
// Throws SolverError if any number is not finite: JSON has no NaN, and a result with one is
// a failed computation, not a result.
nlohmann::json case_to_json(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                            const SolverOptions& options, const Case& c, const CaseResult& result);

// A mixed traffic's case (sim::run_traffic): parameters as above with the first class's
// vehicle, the traffic's grid, and `traffic`, one entry per class (name, vehicle, damping,
// share, its pressure M g / S and softness law) instead of one damping and law. One class
// is case_to_json's file exactly (its damping as the case's).
nlohmann::json case_to_json(const std::vector<VehicleClass>& traffic, const Road& road,
                            const SolverOptions& options, const Case& c, const CaseResult& result);

// The traffic clock's reading of a result (the case JSON's `calendar`; docs/model.md §2.10):
// the clock's inputs, L_day, every output's tyre passes and days (beside t_s), and for each
// trigger amplitude (name, metres) when G first reached it, in loading seconds, passes and
// days, or −1 for each (not reached) with G(T) and the trend over the last tenth of the run;
// with mixed traffic each class's vehicles a day (`class_vehicles_per_day`).
nlohmann::json calendar_to_json(const CaseCalendar& calendar);

// The inverse of case_to_json, for results kept in a cache: exact, since nlohmann::json
// writes doubles so that they read back bit for bit. Throws std::runtime_error if malformed.
CaseResult case_from_json(const nlohmann::json& json);

}  // namespace washboard::sim
