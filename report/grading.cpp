#include "report/grading.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "render/figures.h"
#include "report/number_format.h"

namespace washboard::report {
namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

// The uncertainty stage's P(corrugated) of run's case, where it ran this reading and speed.
std::string p_corrugated(const Facts& d, const GradingRun& run) {
  const Uncertainty& u = d.uncertainty;
  if (!u.ran || u.reading != run.reading || run.speed_m_s != d.settings.vehicle.speed_m_s)
    return "";
  std::vector<std::string> parts;
  for (const UncertaintyMethod& m : u.methods) {
    if (m.outcome.failed) continue;
    for (const UncertainCase& c : m.cases) {
      if (c.wavelength_m != run.wavelength_m || c.damping_kg_s != run.damping_kg_s) continue;
      const int n = c.counts[0] + c.counts[1] + c.counts[2];
      const Probability p = probability(c.counts[0], n);
      parts.push_back(m.method + " " + (p.se > 0 ? with_uncertainty(p.p, p.se) : fmt("%g", p.p)) +
                      " (" + std::to_string(c.counts[0]) + " of " + std::to_string(n) + ")");
    }
  }
  return joined(parts);
}

std::string days_text(double days) {
  return fmt(days < 10 ? "%.2g" : days < 1000 ? "%.3g" : "%.0f", days);
}

// "3.2–64 days" from the fewest to the most.
std::string days_range(double lo, double hi) {
  if (lo == hi) return days_text(lo) + " days";
  return days_text(lo) + "–" + days_text(hi) + " days";
}

// A row's days over the table's volumes.
std::string days_range(const GradingRow& row) {
  const auto [lo, hi] = std::minmax_element(row.days.begin(), row.days.end());
  return days_range(*lo, *hi);
}

// The days of the run's first output over the table's volumes: the bound of a trigger
// crossed before it.
std::string first_output_days(const Facts& d, const GradingRow& row) {
  const double t1 = row.run->t_s[1], v = row.run->speed_m_s;
  return days_range(grading_time(d, t1, v, d.grading.volumes.back()).days,
                    grading_time(d, t1, v, d.grading.volumes.front()).days);
}

std::string volumes_range(const Grading& g) {
  return fmt("%g", g.volumes.back()) + "–" + fmt("%g", g.volumes.front()) + " vehicles a day";
}

}  // namespace

bool early(const GradingRow& row) {
  return row.time.reached && row.time.loading_s <= row.run->t_s[1];
}

sim::CalendarTime grading_time(const Facts& d, double loading_s, double speed_m_s,
                               double vehicles_per_day) {
  sim::Traffic traffic = d.settings.traffic;
  traffic.vehicles_per_day = vehicles_per_day;
  sim::Vehicle vehicle = d.settings.vehicle;
  vehicle.speed_m_s = speed_m_s;
  return sim::calendar_time(loading_s, traffic, vehicle);
}

std::vector<GradingRow> grading_rows(const Facts& d) {
  std::vector<GradingRow> out;
  const Grading& g = d.grading;
  for (const GradingRun& run : g.runs) {
    if (run.outcome.failed || run.t_s.size() < 2) continue;
    for (const auto& [name, amplitude_m] :
         sim::grading_triggers(d.settings.trigger_depth_m, run.amplitude_m.front())) {
      GradingRow row;
      row.run = &run;
      row.trigger = name;
      row.time = sim::time_to_amplitude(run.t_s, run.amplitude_m, amplitude_m);
      if (row.time.reached) {
        row.passes = grading_time(d, row.time.loading_s, run.speed_m_s, 1).passes;
        for (double n : g.volumes)
          row.days.push_back(grading_time(d, row.time.loading_s, run.speed_m_s, n).days);
      }
      row.p_corrugated = p_corrugated(d, run);
      out.push_back(std::move(row));
    }
  }
  return out;
}

std::string grading_json(const Facts& d) {
  using nlohmann::json;
  const Grading& g = d.grading;
  json runs = json::array(), rows = json::array();
  for (const GradingRun& r : g.runs) {
    runs.push_back({{"reading", reading_name(r.reading)},
                    {"case", r.name},
                    {"wavelength_m", r.wavelength_m},
                    {"damping_kg_s", r.damping_kg_s},
                    {"speed_m_s", r.speed_m_s},
                    {"reused", r.reused},
                    {"status", r.outcome.status()},
                    {"t_s", r.t_s},
                    {"amplitude_m", r.amplitude_m}});
  }
  for (const GradingRow& r : grading_rows(d)) {
    json days = json::array();
    for (std::size_t i = 0; i < g.volumes.size(); ++i)
      days.push_back(r.time.reached ? r.days[i] : -1.0);
    rows.push_back({{"reading", reading_name(r.run->reading)},
                    {"case", r.run->name},
                    {"speed_m_s", r.run->speed_m_s},
                    {"trigger", r.trigger},
                    {"trigger_m", r.time.trigger_m},
                    {"reached", r.time.reached},
                    {"loading_s", r.time.reached ? r.time.loading_s : -1.0},
                    {"passes", r.passes},
                    {"days", days},
                    {"final_amplitude_m", r.time.final_amplitude_m},
                    {"last_tenth_change", r.time.last_tenth_change},
                    {"saturated", r.time.saturated}});
  }
  const sim::Traffic& t = d.settings.traffic;
  return json({{"vehicles_per_day", g.volumes},
               {"figure_vehicles_per_day", g.figure_volumes},
               {"speeds_m_s", g.speeds_m_s},
               {"axles_per_vehicle", t.axles_per_vehicle},
               {"patch_length_m", sim::patch_length_m(t, d.settings.vehicle)},
               {"trigger_depth_m", d.settings.trigger_depth_m},
               {"added_runs", g.added_runs},
               {"runs", runs},
               {"rows", rows}})
             .dump(1) +
         "\n";
}

std::string trigger_label(const GradingRow& row) {
  const std::string mm = fmt("%.3g", 1e3 * row.time.trigger_m) + " mm";
  return row.trigger == "depth" ? mm : "2 G(0) = " + mm;
}

std::string not_reached_text(const sim::TriggerTime& t) {
  return "G(T) = " + fmt("%.3g", 1e3 * t.final_amplitude_m) + " mm, " +
         (t.saturated               ? "saturated"
          : t.last_tenth_change > 0 ? "growing"
                                    : "falling") +
         " (" + fmt("%+.2g", 100 * t.last_tenth_change) + " % over the last tenth)";
}

std::string grading_intro(const Facts& d) {
  const Grading& g = d.grading;
  const sim::Traffic& t = d.settings.traffic;
  const double patch_m = sim::patch_length_m(t, d.settings.vehicle);
  std::vector<std::string> speeds;
  for (double v : g.speeds_m_s) speeds.push_back(fmt("%g", v));
  return "How long the paper's two cases (λ = 1 m) take to reach a grading trigger at the traffic "
         "an unpaved road carries: the model's time is loading time, and a day of N vehicles of " +
         std::to_string(t.axles_per_vehicle) +
         " axles, each tyre's patch ℓ = " + fmt("%.3g", patch_m) +
         " m long, loads a point of a wheel path for N a ℓ / v seconds (docs/model.md §2.10). "
         "Triggers: the " +
         fmt("%.3g", 1e3 * d.settings.trigger_depth_m) +
         " mm grading depth (traffic.trigger_depth_m) and a doubling of G(0). Speeds " +
         joined(speeds, ", ") + " m/s, both readings, quasi-static on the paper's grid for " +
         duration_text(d.settings.solver.duration_s) + "; G(t) at " +
         fmt("%g", d.settings.vehicle.speed_m_s) + " m/s is the readings' runs', the other " +
         std::to_string(g.added_runs) +
         " runs are this section's (fig9: b = 2·10⁴ kg/s, fig10: 10⁵ kg/s). Columns: the loading "
         "seconds to the trigger, tyre passes over a point, and the days at N vehicles a day "
         "(N/day); \"≤ t₁ (t)\": crossed before the first output t₁, t the line between the two "
         "outputs. A trigger not reached is \"not within the run\", with G(T) "
         "and its trend over the run's last tenth (saturated: under 1 % of the run's change). "
         "The clock adds no recovery between passes, no weather and no hysteresis, as the "
         "paper's model has none.";
}

void grading_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const Grading& g = d.grading;
  if (!g.ran) return;
  const double v = d.settings.vehicle.speed_m_s;
  std::vector<render::LinesPanel> panels;
  double depth_mm = 1e3 * d.settings.trigger_depth_m, doubling_mm = 0;
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    render::LinesPanel p;
    double x_min = std::numeric_limits<double>::infinity(), x_max = 0;
    for (const GradingRun& run : g.runs) {
      if (run.reading != reading || run.speed_m_s != v || run.outcome.failed) continue;
      doubling_mm = 2e3 * run.amplitude_m.front();
      for (double n : g.figure_volumes) {
        render::XYSeries s{run.name + ", " + fmt("%g", n) + " vehicles/day", {}, {}};
        for (std::size_t k = 1; k < run.t_s.size(); ++k) {  // log axis: not t = 0
          s.x.push_back(grading_time(d, run.t_s[k], v, n).days);
          s.y.push_back(1e3 * run.amplitude_m[k]);
        }
        if (s.x.empty()) continue;
        x_min = std::min(x_min, s.x.front());
        x_max = std::max(x_max, s.x.back());
        p.lines.push_back(std::move(s));
      }
    }
    if (p.lines.empty()) continue;
    p.references.push_back(
        {"grading depth " + fmt("%.3g", depth_mm) + " mm", {x_min, x_max}, {depth_mm, depth_mm}});
    p.references.push_back({"2 G(0) = " + fmt("%.3g", doubling_mm) + " mm",
                            {x_min, x_max},
                            {doubling_mm, doubling_mm}});
    p.log_x = p.log_y = true;
    p.x_label = "calendar time [days] (" + std::string(reading_name(reading)) + " reading)";
    p.y_label = "G [mm]";
    panels.push_back(std::move(p));
  }
  if (panels.empty()) return;
  const sim::Traffic& t = d.settings.traffic;
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_grading_calendar.png",
       "When the road needs grading: G = max H − min H [mm] of the paper's cases (λ = 1 m) against "
       "calendar days (log scales) at " +
           fmt("%g", g.figure_volumes.front()) + " and " + fmt("%g", g.figure_volumes.back()) +
           " vehicles a day, v = " + fmt("%g", v) +
           " m/s, top the height reading, bottom the settlement reading (quasi-static, the "
           "paper's grid, " +
           duration_text(d.settings.solver.duration_s) +
           " of loading); black lines: the grading depth (dotted) and 2 G(0) (dashed). Assumed: " +
           std::to_string(t.axles_per_vehicle) + " axles a vehicle, a tyre patch of " +
           fmt("%.3g", sim::patch_length_m(t, d.settings.vehicle)) +
           " m, every vehicle in the same wheel path, and no recovery between passes, no "
           "weather, no hysteresis (the paper's model).",
       "Corrugation amplitude against calendar days at two traffic volumes", "grading", [panels] {
         render::Figure figure = render::panels_figure(panels, {1200, 1100});
         Drawing drawing;
         drawing.image = figure.render();
         drawing.boxes = figure.boxes();
         return drawing;
       }});
}

void grading_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                     std::vector<Finding>& out) {
  const Grading& g = d.grading;
  if (!g.ran) return;
  const std::vector<GradingRow> rows = grading_rows(d);
  const double v0 = d.settings.vehicle.speed_m_s;
  const std::string depth = fmt("%.3g", 1e3 * d.settings.trigger_depth_m) + " mm";
  // The lead: at the configured speed, the depth, the corrugated case in each reading, and
  // the readings in which the flattened case reaches it too.
  const GradingRow* lead_rows[2] = {nullptr, nullptr};  // height, settlement
  std::vector<std::string> flattened_reaches;
  for (const GradingRow& r : rows) {
    if (r.run->speed_m_s != v0 || r.trigger != "depth") continue;
    const int i = r.run->reading == sim::SoftnessArgument::kHeight ? 0 : 1;
    if (r.run->stated == sim::Phase::kCorrugated) lead_rows[i] = &r;
    if (r.run->stated == sim::Phase::kFlattened && r.time.reached)
      flattened_reaches.push_back(std::string(reading_name(r.run->reading)) + " reading");
  }
  std::vector<std::string> reached, not_reached;
  for (int i = 0; i < 2; ++i) {
    if (!lead_rows[i]) continue;
    const std::string with =
        std::string("with the ") + (i == 0 ? "height" : "settlement") + " reading";
    if (lead_rows[i]->time.reached) {
      // Crossed before the first output: the time is known only to that output's bound.
      reached.push_back(early(*lead_rows[i])
                            ? "by " + first_output_days(d, *lead_rows[i]) + " " + with
                            : "after " + days_range(*lead_rows[i]) + " " + with);
    } else {
      not_reached.push_back(with);
    }
  }
  std::string lead = "At " + fmt("%g", v0) + " m/s the corrugated case ";
  if (reached.empty() && not_reached.empty()) {
    lead = "The paper's cases could not be read by the traffic clock: their runs failed";
  } else if (reached.empty()) {
    lead += "does not reach the " + depth + " grading depth within the run " +
            joined(not_reached, " or ");
  } else {
    lead +=
        "needs grading (" + depth + ") " + joined(reached, " and ") + ", at " + volumes_range(g);
    if (!not_reached.empty()) lead += ", not within the run " + joined(not_reached, " or ");
  }
  lead += flattened_reaches.empty()
              ? "; the flattened case does not."
              : "; so does the flattened case (" + joined(flattened_reaches, ", ") + ").";

  std::vector<std::string> details;
  const sim::Traffic& t = d.settings.traffic;
  const double patch_m = sim::patch_length_m(t, d.settings.vehicle);
  const double run_s = d.settings.solver.duration_s;
  details.push_back("The clock: a vehicle of " + std::to_string(t.axles_per_vehicle) +
                    " axles with tyre "
                    "patches of ℓ = " +
                    fmt("%.3g", patch_m) + " m loads a point for " +
                    fmt("%.3g", t.axles_per_vehicle * patch_m / v0) + " s at " + fmt("%g", v0) +
                    " m/s, so " + fmt("%g", g.volumes.front()) + "–" + fmt("%g", g.volumes.back()) +
                    " vehicles a day give " +
                    fmt("%.3g", 1 / grading_time(d, 1, v0, g.volumes.front()).days) + "–" +
                    fmt("%.3g", 1 / grading_time(d, 1, v0, g.volumes.back()).days) +
                    " s of loading a day, and the run's " + duration_text(run_s) + " is " +
                    days_text(grading_time(d, run_s, v0, g.volumes.back()).days) + "–" +
                    days_text(grading_time(d, run_s, v0, g.volumes.front()).days) + " days (" +
                    prose_number(grading_time(d, run_s, v0, 1).passes, "%.2g") + " tyre passes).");
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    for (const PaperCase& p : paper_cases()) {
      for (const char* trigger : {"depth", "doubling"}) {
        std::vector<std::string> parts;
        std::string label;
        for (const GradingRow& r : rows) {
          if (r.run->reading != reading || r.run->name != p.name || r.trigger != trigger) continue;
          label = trigger_label(r);
          parts.push_back(fmt("%g", r.run->speed_m_s) + " m/s: " +
                          (!r.time.reached ? "not within the run, " + not_reached_text(r.time)
                           : early(r)
                               ? "by " + first_output_days(d, r) + " (before the first output)"
                               : "after " + days_range(r) + " (" + prose_number(r.passes, "%.2g") +
                                     " tyre passes)"));
        }
        if (parts.empty()) continue;
        details.push_back(std::string(reading_name(reading)) + " reading, \"" + p.name +
                          "\" (b = " + prose_number(p.damping_kg_s) + " kg/s), " + label + ": " +
                          joined(parts) + ".");
      }
    }
  }
  for (const GradingRun& r : g.runs) {
    if (r.outcome.failed) {
      details.push_back(std::string(reading_name(r.reading)) + " reading, \"" + r.name + "\" at " +
                        fmt("%g", r.speed_m_s) + " m/s: its run failed (" + r.outcome.message +
                        ").");
    }
  }
  // A trigger crossed before the first output is interpolated across that interval: its time
  // is known only to lie in (0, t_1].
  std::size_t early_rows = 0, reached_rows = 0;
  double first_output_s = 0;
  for (const GradingRow& r : rows) {
    if (!r.time.reached) continue;
    ++reached_rows;
    first_output_s = r.run->t_s[1];
    early_rows += early(r);
  }
  if (early_rows > 0) {
    details.push_back(std::to_string(early_rows) + " of the " + std::to_string(reached_rows) +
                      " triggers reached are crossed before the first output, at t = " +
                      fmt("%g", first_output_s) +
                      " s of loading: the time is the line between the two outputs, known only "
                      "to lie between 0 and " +
                      fmt("%g", first_output_s) + " s (" +
                      days_text(grading_time(d, first_output_s, v0, g.volumes.front()).days) +
                      " days at " + fmt("%g", g.volumes.front()) + " vehicles a day and " +
                      fmt("%g", v0) + " m/s).");
  }
  for (const GradingRow& r : rows) {
    if (r.p_corrugated.empty() || r.trigger != "depth") continue;
    details.push_back("P(corrugated) of \"" + r.run->name + "\" over the fits' sampled laws (" +
                      reading_name(r.run->reading) + " reading, " + fmt("%g", v0) +
                      " m/s; the uncertainty stage): " + r.p_corrugated + ".");
  }
  details.push_back(
      "The paper's sine of h0 = " + fmt("%.3g", 1e3 * d.settings.road.initial_amplitude_m) +
      " mm starts at G(0) = " + fmt("%.3g", 2e3 * d.settings.road.initial_amplitude_m) + " mm, " +
      fmt("%.2g", 2 * d.settings.road.initial_amplitude_m / d.settings.trigger_depth_m) +
      " of the grading depth; Fig. " + figure_number(figures, "grading_calendar") +
      " draws G against days.");
  details.push_back(
      "What the clock leaves out, as the paper's model does: no recovery of the soil between "
      "passes, no weather (rain, drying, freezing), no hysteresis of loading and unloading, "
      "every vehicle in one wheel path; it converts loading time to days and changes no run.");
  out.push_back({"When the road needs grading", lead, "", details});
}

}  // namespace washboard::report
