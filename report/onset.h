// The onset speed (docs/model.md §3.5): per damping row of the onset maps, the lowest speed
// from which the road corrugates, how many times the label crosses along the speed, and the
// same on the rows run again on the refined grid; the rough road's rms ratio against speed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/facts.h"
#include "report/figure_data.h"
#include "report/findings.h"

namespace washboard::report {

// ζ = b / (2 M ω0).
double damping_ratio(double damping_kg_s, const sim::Vehicle& vehicle);

// What one row (labels along increasing speed) does, by its runs of corrugated speeds
// ("windows"):
//   none in range          corrugated at no speed of the range
//   corrugated throughout  at every speed: any onset lies below the range
//   onset                  one window, from v_c to the highest speed: one crossing
//   band                   one window from v_c, ending below the highest speed
//   from the lowest speed  one window from the lowest speed, ending below the highest
//   several windows        corrugated speeds in two or more runs
// Always: no corrugation below v_c (onset_m_s) nor above top_m_s.
struct RowOnset {
  std::size_t corrugated = 0;  // speeds of the row that are corrugated
  int crossings = 0;           // label changes to or from corrugated along the speed
  int windows = 0;             // runs of consecutive corrugated speeds
  double onset_m_s = 0;        // v_c: the lowest corrugated speed; NaN when none
  double below_m_s = 0;        // the speed of the grid below it; NaN when none
  double top_m_s = 0;          // the highest corrugated speed; NaN when none
  const char* verdict() const;
  // Not corrugated at the lowest speed and corrugated at some: v_c lies inside the range.
  bool has_onset() const { return corrugated > 0 && below_m_s == below_m_s; }
};
RowOnset row_onset(const std::vector<sim::Phase>& labels, const std::vector<double>& speeds_m_s);

// The row `row` of a map (cells [row * speeds + column]) as labels; empty when it has none.
std::vector<sim::Phase> row_labels(const std::vector<sim::SweepCell>& cells, std::size_t row,
                                   std::size_t speeds);

// The same lowest corrugated speed (or neither row corrugated anywhere).
bool same_onset(const RowOnset& a, const RowOnset& b);

// Every row of the map, in row order; empty when the map failed.
std::vector<RowOnset> map_onsets(const Onset& o, const OnsetMap& m);

// The row whose damping ratio is nearest o.quoted_damping_ratio (log distance).
std::size_t quoted_row(const Onset& o, const sim::Vehicle& vehicle);

// The rough road of the wavelength selection: its speeds that ran, in order, with rms(T)/rms(0).
struct RoughSpeed {
  double speed_m_s = 0, rms_ratio = 0;
};
std::vector<RoughSpeed> rough_speeds(const WavelengthSelection& w);

// The onset figures, numbered from next_number on: each reading's map (ζ against v) and,
// when the wavelength selection ran, its rough road's rms ratio against speed.
void onset_figures(const Facts& d, std::vector<FigureSpec>& out, int& next_number);

// summary.json's "onset": per reading and damping row the verdict and v_c (omitted when there
// is none), the refined rows beside them, the rough road's rms ratios.
nlohmann::json onset_json(const Facts& d);

// Appends the finding when the onset maps ran.
void onset_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                   std::vector<Finding>& out);

}  // namespace washboard::report
