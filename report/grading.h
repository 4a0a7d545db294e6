// The report's section "When the road needs grading" (docs/model.md §2.10): its table rows,
// its figure and its finding, each a function of the facts (Facts::grading), the traffic
// clock applied to the G(t) the report's runs already have.
#pragma once

#include <string>
#include <vector>

#include "report/facts.h"
#include "report/figure_data.h"
#include "report/findings.h"
#include "sim/traffic_clock.h"

namespace washboard::report {

// One row of the table: a run (reading, case, speed) and one trigger.
struct GradingRow {
  const GradingRun* run = nullptr;
  std::string trigger;  // "depth" | "doubling" (sim::grading_triggers)
  sim::TriggerTime time;
  double passes = -1;        // tyre passes to the trigger; -1: not reached
  std::vector<double> days;  // per Grading::volumes; empty when not reached
  // The uncertainty stage's P(corrugated) of this case, per fit method ("paper 0.97 ± 0.03"),
  // where it ran this reading at this speed; "" elsewhere.
  std::string p_corrugated;
};

// The trigger was crossed before the run's first output (t_1): its time, the line between
// G(0) and G(t_1), is known only to lie in (0, t_1].
bool early(const GradingRow& row);

// Every row, in the order of Grading::runs, depth then doubling; none for a failed run.
std::vector<GradingRow> grading_rows(const Facts& d);

// The clock at `vehicles_per_day` for the settings' vehicle at `speed_m_s`.
sim::CalendarTime grading_time(const Facts& d, double loading_s, double speed_m_s,
                               double vehicles_per_day);

// "25 mm" or "2 G(0) = 40 mm".
std::string trigger_label(const GradingRow& row);
// "G(T) = 20.2 mm, growing (+0.051 % over the last tenth)", "… saturated …".
std::string not_reached_text(const sim::TriggerTime& t);

// data/grading.json: the volumes and speeds, each run's G(t) (reading, case, speed, reused)
// and each row (trigger, reached, loading_s, passes, days per volume — -1 when not reached —,
// G(T), the last tenth's change, saturated).
std::string grading_json(const Facts& d);

// The section's opening paragraph: what the table converts, with which clock.
std::string grading_intro(const Facts& d);

// G against calendar days for the paper's cases at the configured speed, both readings, at
// the two figure volumes, with the triggers.
void grading_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number);

// Appends the finding when the section ran.
void grading_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                     std::vector<Finding>& out);

}  // namespace washboard::report
