#include "report/contact.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "render/figures.h"
#include "report/detail/drawn_by.h"
#include "report/detail/span.h"
#include "report/number_format.h"

namespace washboard::report {

namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

std::string percent(double fraction) {
  return fmt("%.3g", 100 * fraction) + " %";
}

std::string ratio_text(double r) {
  return fmt("%.3g", r);
}

// "b = 2·10⁴ kg/s" or "v = 12 m/s": where a column row lies on its axis.
std::string axis_text(const ContactComparison& o, const ContactRun& row) {
  return o.column_axis == "speed_m_s" ? "v = " + fmt("%.3g", row.speed_m_s) + " m/s"
                                      : "b = " + prose_number(row.damping_kg_s, "%.3g") + " kg/s";
}

double axis_value(const ContactComparison& o, const ContactRun& row) {
  return o.column_axis == "speed_m_s" ? row.speed_m_s : row.damping_kg_s;
}

// ", last off the road at t = 95 s: the mean is of the start's hops and falls with a longer
// run" where the tyres stay on the road before the run's end.
std::string last_airborne_text(const ContactPair& p, double duration_s) {
  if (p.last_airborne_s < 0) return ", never off the road";
  if (p.unilateral_final_airborne > 0) return "";
  return " (last off the road at t = " + fmt("%g", p.last_airborne_s) +
         " s: the mean is of the hops before, and falls with a longer run than " +
         fmt("%g", duration_s) + " s)";
}

std::string design_text(const ContactComparison& o) {
  return "the characteristics solver, " + fmt("%g", o.duration_s) + " s of road time on " +
         std::to_string(o.cells) + " cells per wavelength, " + std::to_string(o.outputs) +
         " outputs, the " + reading_name(o.reading) + " reading";
}

using detail::Span;

nlohmann::json run_json(const CaseRun& run, bool unilateral) {
  nlohmann::json j = {{"status", run.outcome.status()}};
  if (run.outcome.failed) {
    j["message"] = run.outcome.message;
    return j;
  }
  j["phase"] = sim::to_string(run.result.phase);
  j["growth_ratio"] = run.result.growth_ratio;
  const double mean = airborne_time_mean(run.result);
  if (std::isfinite(mean)) j[unilateral ? "airborne_time_mean" : "tensile_time_mean"] = mean;
  if (unilateral && !run.result.lifted_fraction.empty()) {
    j["airborne_final"] = run.result.lifted_fraction.back();
    double last = -1;
    for (std::size_t k = 0; k < run.result.lifted_fraction.size() && k < run.result.t_s.size(); ++k)
      if (run.result.lifted_fraction[k] > 0) last = run.result.t_s[k];
    if (last >= 0) j["last_airborne_s"] = last;
  }
  return j;
}

nlohmann::json row_json(const ContactRun& row, bool column, bool series) {
  nlohmann::json j = {{"wavelength_m", row.wavelength_m},
                      {"damping_kg_s", row.damping_kg_s},
                      {"speed_m_s", row.speed_m_s}};
  if (column) {
    j["map_cell"] = row.map_cell;
    j["map_phase"] = sim::to_string(row.map_phase);
  } else {
    j["name"] = row.name;
    j["stated"] = sim::to_string(row.stated);
  }
  j["bilateral"] = run_json(row.bilateral, false);
  j["unilateral"] = run_json(row.unilateral, true);
  const ContactPair p = contact_pair(row);
  if (p.ok) j["phase_changed"] = p.changed();
  if (series) {
    for (const auto& [key, run] :
         {std::pair<const char*, const CaseRun*>{"bilateral", &row.bilateral},
          {"unilateral", &row.unilateral}}) {
      if (run->outcome.failed) continue;
      j[key]["t_s"] = run->result.t_s;
      j[key]["amplitude_m"] = run->result.amplitude_m;
      j[key]["lifted_fraction"] = run->result.lifted_fraction;
    }
  }
  return j;
}

nlohmann::json comparison_json(const Facts& d, bool series) {
  const ContactComparison& o = d.contact;
  nlohmann::json cases = nlohmann::json::array(), column = nlohmann::json::array();
  std::size_t changed = 0, compared = 0;
  for (const ContactRun& r : o.cases) cases.push_back(row_json(r, false, series));
  for (const ContactRun& r : o.column) {
    column.push_back(row_json(r, true, series));
    const ContactPair p = contact_pair(r);
    compared += p.ok;
    changed += p.changed();
  }
  nlohmann::json out = {{"solver", "characteristics"},
                        {"duration_s", o.duration_s},
                        {"cells_per_wavelength", o.cells},
                        {"outputs", o.outputs},
                        {"reading", reading_name(o.reading)},
                        {"cases", cases},
                        {"column", column},
                        {"column_compared", compared},
                        {"column_phase_changes", changed}};
  if (o.column_wavelength_m > 0) {
    out["column_wavelength_m"] = o.column_wavelength_m;
    out["column_axis"] = o.column_axis;
    out["map_duration_s"] = o.map_duration_s;
  } else {
    out["column_missing"] = o.column_missing;
  }
  return out;
}

}  // namespace

double airborne_time_mean(const sim::CaseResult& r) {
  const std::vector<double>& f = r.lifted_fraction;
  if (f.empty() || f.size() != r.t_s.size()) return std::numeric_limits<double>::quiet_NaN();
  if (f.size() == 1) return f.front();
  const double span = r.t_s.back() - r.t_s.front();
  if (!(span > 0)) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (std::size_t k = 1; k < f.size(); ++k)
    sum += (r.t_s[k] - r.t_s[k - 1]) * (f[k] + f[k - 1]) / 2;
  return sum / span;
}

ContactPair contact_pair(const ContactRun& row) {
  ContactPair p;
  p.ok = !row.bilateral.outcome.failed && !row.unilateral.outcome.failed &&
         !row.bilateral.result.amplitude_m.empty() && !row.unilateral.result.amplitude_m.empty();
  if (!p.ok) return p;
  p.bilateral = row.bilateral.result.phase;
  p.unilateral = row.unilateral.result.phase;
  p.bilateral_ratio = row.bilateral.result.growth_ratio;
  p.unilateral_ratio = row.unilateral.result.growth_ratio;
  p.bilateral_lifted = airborne_time_mean(row.bilateral.result);
  p.unilateral_airborne = airborne_time_mean(row.unilateral.result);
  const sim::CaseResult& u = row.unilateral.result;
  for (std::size_t k = 0; k < u.lifted_fraction.size() && k < u.t_s.size(); ++k)
    if (u.lifted_fraction[k] > 0) p.last_airborne_s = u.t_s[k];
  p.unilateral_final_airborne = row.unilateral.result.lifted_fraction.empty()
                                    ? std::numeric_limits<double>::quiet_NaN()
                                    : row.unilateral.result.lifted_fraction.back();
  return p;
}

nlohmann::json contact_json(const Facts& d) {
  return comparison_json(d, false);
}

std::string contact_data_json(const Facts& d) {
  return comparison_json(d, true).dump(1) + "\n";
}

void contact_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const ContactComparison& o = d.contact;
  if (!o.ran) return;
  std::vector<render::LinesPanel> panels;
  render::LinesPanel growth, airborne;
  for (const ContactRun& row : o.cases) {
    for (const auto& [what, run] :
         {std::pair<const char*, const CaseRun*>{"bilateral", &row.bilateral},
          {"unilateral", &row.unilateral}}) {
      const sim::CaseResult& r = run->result;
      if (run->outcome.failed || r.amplitude_m.empty() || !(r.amplitude_m.front() > 0)) continue;
      render::XYSeries g{row.name + ", " + what, {}, {}}, a = g;
      for (std::size_t k = 0; k < r.t_s.size(); ++k) {
        const double ratio = r.amplitude_m[k] / r.amplitude_m.front();
        if (ratio > 0) {
          g.x.push_back(r.t_s[k]);
          g.y.push_back(ratio);
        }
        if (k < r.lifted_fraction.size()) {
          a.x.push_back(r.t_s[k]);
          a.y.push_back(r.lifted_fraction[k]);
        }
      }
      growth.lines.push_back(std::move(g));
      airborne.lines.push_back(std::move(a));
    }
  }
  if (!growth.lines.empty()) {
    growth.log_y = true;
    growth.x_label = "t [s] (the paper's cases)";
    growth.y_label = "G(t) / G(0)";
    panels.push_back(std::move(growth));
    airborne.x_label = "t [s]";
    airborne.y_label = "fraction with 1 + H − Z ≤ 0";
    panels.push_back(std::move(airborne));
  }
  render::LinesPanel column;
  for (const auto& [what, unilateral] :
       {std::pair<const char*, bool>{"bilateral", false}, {"unilateral", true}}) {
    render::XYSeries s{std::string("column, ") + what, {}, {}};
    for (const ContactRun& row : o.column) {
      const CaseRun& run = unilateral ? row.unilateral : row.bilateral;
      if (run.outcome.failed || !(run.result.growth_ratio > 0)) continue;
      s.x.push_back(axis_value(o, row));
      s.y.push_back(run.result.growth_ratio);
    }
    if (s.x.empty()) continue;
    column.points.push_back(s);
    column.points.back().label = std::string("its runs, ") + what;
    column.lines.push_back(std::move(s));
  }
  const bool has_column = !column.lines.empty();
  if (has_column) {
    const double lo = column.lines.front().x.front(), hi = column.lines.front().x.back();
    column.references.push_back({"G(T) = G(0)", {lo, hi}, {1.0, 1.0}});
    column.log_x = o.column_axis != "speed_m_s";
    column.log_y = true;
    column.x_label =
        o.column_axis == "speed_m_s"
            ? "v [m/s] (the map's column, λ = " + fmt("%.3g", o.column_wavelength_m) + " m)"
            : "b [kg/s] (the map's column, λ = " + fmt("%.3g", o.column_wavelength_m) + " m)";
    column.y_label = "G(T) / G(0)";
    panels.push_back(std::move(column));
  }
  if (panels.empty()) return;
  const std::string n = std::to_string(next_number++);
  std::string caption =
      "Tyres that leave the road: unilateral contact beside the paper's bilateral, both on " +
      design_text(o) + " (short and coarse by design: the map's runs are " +
      fmt("%g", o.map_duration_s) +
      " s). Top: G(t)/G(0) of the paper's cases (log); middle: the fraction of the loop's cells "
      "where the contact force 1 + H − Z is not compressive, at each output (unilateral: the "
      "tyre is off the road; bilateral: the paper's spring pulls the vehicle down)";
  caption +=
      has_column
          ? "; bottom: G(T)/G(0) of " + std::to_string(o.column.size()) +
                " cells of the phase map's column at λ = " + fmt("%.3g", o.column_wavelength_m) +
                " m (open markers: the runs), black dotted G(T) = G(0)."
          : ".";
  const int height = 400 * static_cast<int>(panels.size()) + 200;
  out.push_back({n, "fig" + n, "figures/fig" + n + "_contact.png", caption,
                 "Bilateral and unilateral contact: growth and airborne fraction", "contact",
                 detail::drawn_by(render::panels_figure, std::move(panels), {1200, height})});
}

std::string contact_intro(const Facts& d) {
  const ContactComparison& o = d.contact;
  std::string text = "The paper's two cases";
  if (o.column_wavelength_m > 0)
    text += " and " + std::to_string(o.column.size()) +
            " cells of the phase map's column at λ = " + fmt("%.3g", o.column_wavelength_m) + " m";
  text +=
      ", each run with the paper's bilateral contact and with unilateral contact (the tyre "
      "leaves the road where 1 + H − Z ≤ 0), on " +
      design_text(o) +
      ": the label by the map's phase rule, G(T)/G(0), and the time-averaged fraction of the "
      "loop's cells where the contact force is not compressive (docs/model.md §2.12).";
  if (o.column_wavelength_m <= 0) text += " No column: " + o.column_missing + ".";
  return text;
}

void contact_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                     std::vector<Finding>& out) {
  const ContactComparison& o = d.contact;
  if (!o.ran) return;
  Finding f;
  f.heading = "Tyres that leave the road";
  // The paper's cases.
  std::vector<std::string> uni, bi, air, pulls, items;
  for (const ContactRun& row : o.cases) {
    const ContactPair p = contact_pair(row);
    if (!p.ok) {
      const CaseRun& bad = row.bilateral.outcome.failed ? row.bilateral : row.unilateral;
      items.push_back(row.name + ": a run failed: " + bad.outcome.message);
      continue;
    }
    uni.push_back(ratio_text(p.unilateral_ratio) + " (" + row.name + ", " +
                  sim::to_string(p.unilateral) + ")");
    bi.push_back(ratio_text(p.bilateral_ratio) + " (" + sim::to_string(p.bilateral) + ")");
    air.push_back(percent(p.unilateral_airborne));
    pulls.push_back(percent(p.bilateral_lifted));
    items.push_back(
        row.name + " (λ = " + fmt("%g", row.wavelength_m) +
        " m, b = " + prose_number(row.damping_kg_s, "%.3g") +
        " kg/s; the paper: " + sim::to_string(row.stated) + "): bilateral " +
        sim::to_string(p.bilateral) + ", G(T)/G(0) = " + fmt("%.6g", p.bilateral_ratio) +
        "; unilateral " + sim::to_string(p.unilateral) + ", " + fmt("%.6g", p.unilateral_ratio) +
        (p.changed() ? " (the label changes)" : " (the same label)") + "; off the road " +
        percent(p.unilateral_airborne) + " of the time on average and " +
        percent(p.unilateral_final_airborne) + " of the loop at T" +
        last_airborne_text(p, o.duration_s) + "; the bilateral spring pulls over " +
        percent(p.bilateral_lifted) + " on average.");
  }
  std::string lead;
  if (!uni.empty()) {
    lead = "Unilateral contact gives G(T)/G(0) = " + joined(uni, " and ") + " against bilateral " +
           joined(bi, " and ") + ", with the tyre off the road " + joined(air, " and ") +
           " of the time";
  }
  if (!uni.empty())
    items.push_back(
        "Off the road: the fraction of the loop's cells where 1 + H − Z ≤ 0 (unilateral: the "
        "tyre in flight; bilateral: where the paper's spring pulls the vehicle down), sampled at "
        "t = 0 and each of the " +
        std::to_string(o.outputs) + " outputs and averaged over the run (trapezoid).");
  // The column.
  std::size_t compared = 0, changed = 0, lower = 0, map_agrees = 0;
  std::vector<std::string> changes, map_differs;
  Span uni_ratio, bi_ratio, airborne;
  for (const ContactRun& row : o.column) {
    const ContactPair p = contact_pair(row);
    if (!p.ok) continue;
    ++compared;
    uni_ratio.add(p.unilateral_ratio);
    bi_ratio.add(p.bilateral_ratio);
    if (std::isfinite(p.unilateral_airborne)) airborne.add(p.unilateral_airborne);
    lower += p.unilateral_ratio < p.bilateral_ratio;
    if (p.changed()) {
      ++changed;
      changes.push_back(axis_text(o, row) + ": " + sim::to_string(p.bilateral) + " → " +
                        sim::to_string(p.unilateral));
    }
    if (row.map_phase == p.bilateral) {
      ++map_agrees;
    } else {
      map_differs.push_back(axis_text(o, row) + " (map " + sim::to_string(row.map_phase) +
                            ", short run " + sim::to_string(p.bilateral) + ")");
    }
  }
  if (o.column_wavelength_m > 0) {
    const std::string of = " of " + std::to_string(compared);
    std::string where = "In the map's column at λ = " + fmt("%.3g", o.column_wavelength_m) +
                        " m (" + std::to_string(o.column.size()) + " cells";
    if (!o.column.empty())
      where += ", " + axis_text(o, o.column.front()) + " to " + axis_text(o, o.column.back());
    where += ")";
    std::string text = where + ", " + std::to_string(changed) + of + " labels change";
    if (!changes.empty()) text += " (" + joined(changes, ", ") + ")";
    if (compared > 0) {
      text += "; unilateral G(T)/G(0) is " + uni_ratio.text(ratio_text) + " against bilateral " +
              bi_ratio.text(ratio_text) + ", lower in " + std::to_string(lower) + of +
              " cells; off the road " + airborne.text(percent) + " of the time on average";
    }
    text += ".";
    items.insert(items.begin(), text);
    const std::string count = std::to_string(changed) + of + " column labels change";
    lead = lead.empty() ? "With unilateral contact " + count : lead + "; " + count;
    if (compared > 0) {
      items.push_back("The short bilateral runs against the map itself (quasi-static, " +
                      fmt("%g", o.map_duration_s) +
                      " s on its own grid, the same phase rule): the same label in " +
                      std::to_string(map_agrees) + of + " cells" +
                      (map_differs.empty()
                           ? std::string(".")
                           : "; it differs at " + joined(map_differs, ", ") +
                                 ": the short run's label is of its first " +
                                 fmt("%g", o.duration_s) +
                                 " s, not the map's, so the contact is compared run against "
                                 "run of the same solver, grid and length, never against the "
                                 "map."));
    }
  } else {
    items.push_back("No column of the map: " + o.column_missing + ".");
  }
  f.text = lead.empty()
               ? "No run of the comparison ran (see the runs that failed)."
               : lead + ". Each run is " + fmt("%g", o.duration_s) + " s on " +
                     std::to_string(o.cells) + " cells per wavelength, the characteristics solver.";
  f.details = std::move(items);
  f.details.push_back(
      "Limits: each run is " + fmt("%g", o.duration_s) + " s of road time on " +
      std::to_string(o.cells) +
      " cells per wavelength, so its labels and G(T)/G(0) are of that short run, not of a run "
      "of the map's " +
      fmt("%g", o.map_duration_s) +
      " s; the tyre leaves where the spring's compression 1 + H − Z vanishes (a "
      "massless tyre: no tyre dynamics, no impact beyond what the spring feels on landing); the "
      "loop's vehicles are independent (one vehicle at each point, docs/model.md §2.1), so the "
      "airborne fraction is of the loop's cells, a time fraction of one vehicle only where the "
      "state is steady in the road frame; a hop depends so sharply on its phase that no run "
      "follows a vehicle point by point beyond a few seconds (docs/model.md §2.11), and what is "
      "compared is the field's G and airborne fraction; the characteristics solver has no energy "
      "guard of its own (its tests bound the energy); one vehicle, no mixed traffic.");
  std::vector<std::string> numbers;
  for (const FigureSpec& s : figures)
    if (s.group == "contact") numbers.push_back(s.number);
  if (!numbers.empty()) f.details.push_back("Figure " + joined(numbers, ", ") + ".");
  out.push_back(std::move(f));
}

}  // namespace washboard::report
