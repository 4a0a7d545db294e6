// The report's findings: what its runs and checks showed, as sentences. A pure function of
// the facts (facts.h): every number, solver name, grid and verdict in a sentence is read off
// what this run computed, so a different run says something different.
#pragma once

#include <string>
#include <vector>

#include "report/facts.h"

namespace washboard::report {

struct Finding {
  std::string heading, text;
  std::string measured;  // a measured time or speed-up: differs from run to run
};

// The findings, in the page's order. Needs the paper fit method in d.fit.
std::vector<Finding> report_findings(const ReportData& d);

}  // namespace washboard::report
