// The fit's doubt over the phase map as data: data/phase_uncertainty.csv and .json
// (docs/architecture.md §6.6), written by the report and by `washboard sweep`, and the
// document summary.json takes its summary from. Pure functions of the typed facts: no stage
// hands another this JSON as text.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "report/facts.h"

namespace washboard::report {

std::string uncertainty_csv(const Uncertainty& u);
nlohmann::json uncertainty_document(const Uncertainty& u);
std::string uncertainty_json(const Uncertainty& u);  // the document, as the file holds it

}  // namespace washboard::report
