// summary.json: the report's facts in a form a program reads (docs/architecture.md §6.6 lists
// its keys). Full precision; the page rounds, this does not.
#pragma once

#include <string>
#include <vector>

#include "report/facts.h"
#include "report/figure_data.h"

namespace washboard::report {

// The file's text, from the facts and the figures as drawn.
std::string summary_json(const Facts& d, const std::vector<DrawnFigure>& figures);

}  // namespace washboard::report
