// Tyres that leave the road (docs/model.md §2.12): the paper's cases and a column of the phase
// map with unilateral contact beside bilateral, both on the characteristics solver. Its
// table rows, figure, data file and finding, each a function of the facts
// (Facts::contact).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/facts.h"
#include "report/figure_data.h"
#include "report/findings.h"

namespace washboard::report {

// The time average over [0, T] of the fraction of the loop's cells where 1 + H − Z <= 0
// (CaseResult::lifted_fraction, sampled at t = 0 and every output; the trapezoid between
// samples); NaN for a run without samples.
double airborne_time_mean(const sim::CaseResult& r);

// What one row's two runs say: each contact's label and G(T)/G(0), the airborne time means.
struct ContactPair {
  bool ok = false;  // both runs ran
  sim::Phase bilateral = sim::Phase::kMarginal, unilateral = sim::Phase::kMarginal;
  double bilateral_ratio = 0, unilateral_ratio = 0;      // G(T)/G(0)
  double bilateral_lifted = 0, unilateral_airborne = 0;  // airborne_time_mean
  double unilateral_final_airborne = 0;                  // at T
  // The last output time at which a unilateral tyre is off the road; -1: at none.
  double last_airborne_s = -1;
  bool changed() const { return ok && bilateral != unilateral; }
};
ContactPair contact_pair(const ContactRun& row);

// summary.json's "contact": the design, each row's pair, the counts of changed labels.
nlohmann::json contact_json(const Facts& d);
// data/contact.json: contact_json with every run's G(t) and airborne fraction at each output.
std::string contact_data_json(const Facts& d);

// The figure: G(t)/G(0) and the airborne fraction of the paper's cases, both contacts, and
// the column's G(T)/G(0) along its axis, both contacts.
void contact_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number);

// The section's opening paragraph.
std::string contact_intro(const Facts& d);

// Appends the finding when the stage ran.
void contact_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                     std::vector<Finding>& out);

}  // namespace washboard::report
