// The report's findings: what its runs and checks showed, as sentences. A pure function of
// the facts (facts.h): every number, solver name, grid and verdict in a sentence is read off
// what this run computed, so a different run says something different.
#pragma once

#include <string>
#include <vector>

#include "report/facts.h"
#include "report/paper_cases.h"

namespace washboard::report {

// `text` leads with the result in one sentence (at most about 40 words); the numbers that
// support it follow in `details`, one list item each.
struct Finding {
  std::string heading, text;
  std::string measured;  // a measured time or speed-up: differs from run to run
  std::vector<std::string> details;
};

// The Monte-Carlo spread of a vehicle parameter above this many times its delta-method σ:
// the delta method is called overconfident.
inline constexpr double kOverconfidentFactor = 2.0;
// The delta-method σ above this many times the Monte-Carlo spread: the two are said to
// differ, and why.
inline constexpr double kDeltaAboveSpreadFactor = 1.25;
// Linear-theory rows with |k − 1| up to this are "next to the resonance".
inline constexpr double kResonanceBand = 0.2;

// Where the mixed-traffic example's heavy class presses against the loads the P-laws were
// fitted to: "3.21 times the largest fitted load", "… the smallest …" or "within the
// fitted loads", with ": an extrapolation beyond the paper's own 2.76 times" when it is.
std::string fitted_load_phrase(const MixedTraffic& t);
// " The van's law is the fit's P-laws 11 times beyond ...": a sentence (with its leading
// space) when the heavy class's law is extrapolated beyond t.far_limit; else "".
std::string far_extrapolation_sentence(const MixedTraffic& t);

// Every run or check of the report's own that failed, one "what: why" each: the page's
// "Runs and checks that failed", and the reason `washboard report` exits 1 though written.
std::vector<std::string> report_failures(const Facts& d);

// The findings, in the page's order. Needs the paper fit method in d.fit.
std::vector<Finding> report_findings(const Facts& d);

}  // namespace washboard::report
