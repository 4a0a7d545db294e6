#include "report/onset.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "render/figures.h"
#include "report/detail/drawn_by.h"
#include "report/detail/span.h"
#include "report/number_format.h"

namespace washboard::report {

double damping_ratio(double damping_kg_s, const sim::Vehicle& vehicle) {
  return damping_kg_s / (2 * vehicle.mass_kg * vehicle.omega0_rad_s);
}

const char* RowOnset::verdict() const {
  if (corrugated == 0) return "none in range";
  if (crossings == 0) return "corrugated throughout";
  if (windows > 1) return "several windows";
  if (crossings == 1) return has_onset() ? "onset" : "from the lowest speed";
  return "band";
}

RowOnset row_onset(const std::vector<sim::Phase>& labels, const std::vector<double>& speeds_m_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RowOnset r{0, 0, 0, nan, nan, nan};
  for (std::size_t i = 0; i < labels.size() && i < speeds_m_s.size(); ++i) {
    const bool c = labels[i] == sim::Phase::kCorrugated;
    const bool before = i > 0 && labels[i - 1] == sim::Phase::kCorrugated;
    if (c && r.corrugated++ == 0) {
      r.onset_m_s = speeds_m_s[i];
      if (i > 0) r.below_m_s = speeds_m_s[i - 1];
    }
    if (c) r.top_m_s = speeds_m_s[i];
    if (c && !before) ++r.windows;
    if (i > 0 && c != before) ++r.crossings;
  }
  return r;
}

std::vector<sim::Phase> row_labels(const std::vector<sim::SweepCell>& cells, std::size_t row,
                                   std::size_t speeds) {
  std::vector<sim::Phase> out;
  if (cells.size() < (row + 1) * speeds) return out;
  for (std::size_t k = 0; k < speeds; ++k) out.push_back(cells[row * speeds + k].phase);
  return out;
}

std::vector<RowOnset> map_onsets(const Onset& o, const OnsetMap& m) {
  std::vector<RowOnset> out;
  if (m.outcome.failed) return out;
  for (std::size_t row = 0; row < o.dampings_kg_s.size(); ++row) {
    const std::vector<sim::Phase> labels = row_labels(m.cells, row, o.speeds_m_s.size());
    if (labels.empty()) return {};
    out.push_back(row_onset(labels, o.speeds_m_s));
  }
  return out;
}

bool same_onset(const RowOnset& a, const RowOnset& b) {
  const auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.corrugated > 0 && b.corrugated > 0 ? same(a.onset_m_s, b.onset_m_s)
                                              : a.corrugated == 0 && b.corrugated == 0;
}

std::size_t quoted_row(const Onset& o, const sim::Vehicle& vehicle) {
  std::size_t best = 0;
  double distance = HUGE_VAL;
  for (std::size_t row = 0; row < o.dampings_kg_s.size(); ++row) {
    const double d =
        std::abs(std::log(damping_ratio(o.dampings_kg_s[row], vehicle) / o.quoted_damping_ratio));
    if (d < distance) distance = d, best = row;
  }
  return best;
}

std::vector<RoughSpeed> rough_speeds(const WavelengthSelection& w) {
  std::vector<RoughSpeed> out;
  if (!w.ran) return out;
  for (const WavelengthRun& r : w.speeds) {
    const double ratio = r.rms_ratio();
    if (std::isfinite(ratio)) out.push_back({r.speed_m_s, ratio});
  }
  return out;
}

namespace {

std::string fmt(const char* format, double v) {
  return formatted(format, v);
}

void map_figure(const Facts& d, const OnsetMap& m, std::vector<FigureSpec>& out, int& next_number) {
  const Onset& o = d.onset;
  const sim::Vehicle& vehicle = d.settings.vehicle;
  const std::size_t nv = o.speeds_m_s.size(), nb = o.dampings_kg_s.size();
  render::PhaseData phase;
  phase.category_labels = {"corrugated", "flattened", "marginal"};  // sim::Phase's order
  phase.x_label = "Damping ratio \\zeta = b / (2 M \\omega_0)";
  phase.y_label = "Speed v [m s^{-1}]";
  for (double b : o.dampings_kg_s) phase.x_centres.push_back(damping_ratio(b, vehicle));
  phase.y_centres = o.speeds_m_s;
  // The map's rows are dampings; the figure's are speeds.
  for (std::size_t iv = 0; iv < nv; ++iv)
    for (std::size_t ib = 0; ib < nb; ++ib)
      phase.category.push_back(static_cast<int>(m.cells[ib * nv + iv].phase));
  if (std::count(phase.category.begin(), phase.category.end(), 3) > 0)
    phase.category_labels.push_back("undetermined");
  const std::size_t q = quoted_row(o, vehicle);
  const RowOnset r = row_onset(row_labels(m.cells, q, nv), o.speeds_m_s);
  const bool marked = r.corrugated > 0;
  if (marked) phase.marks.push_back({phase.x_centres[q], r.onset_m_s, "v_c"});
  phase.title = std::string(reading_name(m.reading)) + " reading";
  // ζ is the Γ of the quasi-static solver's domain (docs/model.md §2.4 c): its edge drawn.
  const double gamma = d.sweep_height.quasi_static_min_gamma;
  if (gamma > 0) {
    phase.vlines.push_back({gamma, "Γ = " + fmt("%.2g", gamma)});
    phase.vlines_label = "quasi-static trusted to its right";
  }
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_onset_" + reading_name(m.reading) + ".png",
       std::string("The onset speed with c's argument read as the ") + reading_name(m.reading) +
           ": the phase of the λ = " + fmt("%g", o.wavelength_m) + " m sine after " +
           fmt("%g", d.settings.solver.duration_s) + " s over the damping ratio ζ = b/(2Mω0) = " +
           fmt("%.3g", phase.x_centres.front()) + "–" + fmt("%.3g", phase.x_centres.back()) + " (" +
           std::to_string(nb) + ", log; b = " + fmt("%g", o.dampings_kg_s.front()) + "–" +
           fmt("%g", o.dampings_kg_s.back()) +
           " kg/s) and the speed v = " + fmt("%g", o.speeds_m_s.front()) + "–" +
           fmt("%g", o.speeds_m_s.back()) + " m/s (" + std::to_string(nv) +
           ", linear), quasi-static, by the phase rule of docs/model.md §2.4 d" +
           (gamma > 0 ? "; dotted: ζ = " + fmt("%.2g", gamma) +
                            ", left of which the quasi-static solver is not confirmed by "
                            "MacCormack (docs/model.md §2.4 c)"
                      : std::string()) +
           (marked ? ". Marked: v_c, the lowest corrugated speed at ζ = " +
                         fmt("%.2g", phase.x_centres[q]) + "."
                   : "; at ζ = " + fmt("%.2g", phase.x_centres[q]) + " no speed corrugates."),
       std::string("Phase over damping ratio and speed, ") + reading_name(m.reading) + " reading",
       "onset", detail::drawn_by(render::phase_figure, std::move(phase), {1000, 900})});
}

void rough_figure(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  const WavelengthSelection& w = d.wavelength;
  const std::vector<RoughSpeed> speeds = rough_speeds(w);
  if (speeds.empty()) return;
  render::LinesPanel p;
  render::XYSeries line{
      "rough road, " + std::string(reading_name(w.road.softness_argument)) + " reading", {}, {}};
  for (const RoughSpeed& s : speeds) {
    line.x.push_back(s.speed_m_s);
    line.y.push_back(s.rms_ratio);
  }
  // The runs as open markers on their line; the line the road is read against as a reference
  // (black dots), not as data.
  p.points.push_back(line);
  p.points.back().label = "its runs, one a speed";
  p.lines.push_back(std::move(line));
  p.references.push_back(
      {"rms(T) = rms(0)", {speeds.front().speed_m_s, speeds.back().speed_m_s}, {1.0, 1.0}});
  p.log_y = true;
  p.x_label = "v [m/s]";
  p.y_label = "rms(T) / rms(0)";
  const std::string n = std::to_string(next_number++);
  out.push_back(
      {n, "fig" + n, "figures/fig" + n + "_onset_rough_road.png",
       "The rough road against speed: rms(T)/rms(0) of its relief after " +
           fmt("%g", d.settings.solver.duration_s / 60) + " min on the " +
           fmt("%g", w.road.length_m) + " m loop of ISO 8608 class " + w.iso_class +
           " roughness of the wavelength selection (its runs, not new ones), b = " +
           fmt("%g", w.at_speed.run.c.damping_kg_s) + " kg/s (ζ = " +
           fmt("%.2g", damping_ratio(w.at_speed.run.c.damping_kg_s, d.settings.vehicle)) +
           "), quasi-static; above the line rms(T) = rms(0) the road grows.",
       "Rough road's rms ratio against speed", "onset",
       detail::drawn_by(render::panels_figure, std::vector<render::LinesPanel>{p}, {1200, 900})});
}

nlohmann::json row_json(const Onset& o, std::size_t row, const RowOnset& r,
                        const sim::Vehicle& vehicle) {
  nlohmann::json entry = {{"damping_kg_s", o.dampings_kg_s[row]},
                          {"damping_ratio", damping_ratio(o.dampings_kg_s[row], vehicle)},
                          {"verdict", r.verdict()},
                          {"crossings", r.crossings},
                          {"corrugated_speeds", r.corrugated}};
  // No null in the file: a row without an onset has no v_c.
  if (std::isfinite(r.onset_m_s)) entry["onset_m_s"] = r.onset_m_s;
  if (std::isfinite(r.below_m_s)) entry["below_m_s"] = r.below_m_s;
  if (std::isfinite(r.top_m_s)) entry["top_m_s"] = r.top_m_s;
  return entry;
}

}  // namespace

void onset_figures(const Facts& d, std::vector<FigureSpec>& out, int& next_number) {
  if (!d.onset.ran) return;
  for (const OnsetMap& m : d.onset.maps)
    if (!m.outcome.failed) map_figure(d, m, out, next_number);
  rough_figure(d, out, next_number);
}

nlohmann::json onset_json(const Facts& d) {
  const Onset& o = d.onset;
  const sim::Vehicle& vehicle = d.settings.vehicle;
  nlohmann::json maps = nlohmann::json::array();
  for (const OnsetMap& m : o.maps) {
    nlohmann::json entry = {{"reading", reading_name(m.reading)}, {"status", m.outcome.status()}};
    if (m.outcome.failed) entry["message"] = m.outcome.message;
    const std::vector<RowOnset> rows = map_onsets(o, m);
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t row = 0; row < rows.size(); ++row)
      list.push_back(row_json(o, row, rows[row], vehicle));
    entry["rows"] = list;
    nlohmann::json refined = {{"status", m.refined_outcome.status()}};
    if (m.refined_outcome.failed) refined["message"] = m.refined_outcome.message;
    nlohmann::json refined_rows = nlohmann::json::array();
    const std::size_t nv = o.speeds_m_s.size();
    for (std::size_t k = 0; k < m.refined_rows.size() && !m.refined_outcome.failed; ++k) {
      const std::size_t row = m.refined_rows[k];
      const RowOnset r = row_onset(row_labels(m.refined, k, nv), o.speeds_m_s);
      nlohmann::json e = row_json(o, row, r, vehicle);
      e["row"] = row;
      if (row < rows.size()) {
        e["same_as_map"] = same_onset(rows[row], r);
        e["same_top_as_map"] = rows[row].corrugated == r.corrugated && rows[row].corrugated == 0
                                   ? true
                                   : rows[row].top_m_s == r.top_m_s;
      }
      refined_rows.push_back(e);
    }
    refined["rows"] = refined_rows;
    entry["refined"] = refined;
    maps.push_back(entry);
  }
  nlohmann::json rough = nlohmann::json::array();
  for (const RoughSpeed& s : rough_speeds(d.wavelength))
    rough.push_back({{"speed_m_s", s.speed_m_s}, {"rms_ratio", s.rms_ratio}});
  nlohmann::json out = {{"wavelength_m", o.wavelength_m},
                        {"speeds_m_s", o.speeds_m_s},
                        {"dampings_kg_s", o.dampings_kg_s},
                        {"refined_by", o.refined_by},
                        {"maps", maps},
                        {"rough_road", rough}};
  if (d.wavelength.ran) {
    out["rough_road_damping_kg_s"] = d.wavelength.at_speed.run.c.damping_kg_s;
    out["rough_road_reading"] = reading_name(d.wavelength.road.softness_argument);
  }
  return out;
}

namespace {

std::string speed(double v) {
  return fmt("%.3g", v) + " m/s";
}

std::string ratio(double z) {
  return fmt("%.2g", z);
}

// What the row says, in the lead's words: "no corrugation below v_c = 8.68 m/s nor above
// 12.4 m/s" (the first reading), "none below 6.45 m/s nor above 16.1 m/s" (the others).
std::string row_phrase(const RowOnset& r, const Onset& o, bool first) {
  const std::string range = speed(o.speeds_m_s.front()) + " to " + speed(o.speeds_m_s.back());
  if (r.corrugated == 0) return "corrugated at no speed from " + range;
  if (r.crossings == 0) return "corrugated at every speed from " + range;
  std::string text =
      r.has_onset() ? (first ? "no corrugation below v_c = " : "none below ") + speed(r.onset_m_s)
                    : "corrugated from the lowest speed " + speed(r.onset_m_s);
  if (r.top_m_s < o.speeds_m_s.back())
    text += std::string(r.has_onset() ? " nor" : " but not") + " above " + speed(r.top_m_s);
  if (r.windows > 1) text += " (" + std::to_string(r.windows) + " windows)";
  return text;
}

std::string lead(const Onset& o, const sim::Vehicle& vehicle,
                 const std::vector<std::pair<const OnsetMap*, std::vector<RowOnset>>>& maps) {
  const std::size_t q = quoted_row(o, vehicle);
  std::vector<std::string> parts;
  for (const auto& [m, rows] : maps) {
    parts.push_back(std::string(reading_name(m->reading)) + " reading, " +
                    row_phrase(rows[q], o, parts.empty()));
  }
  return "At ζ = " + ratio(damping_ratio(o.dampings_kg_s[q], vehicle)) +
         " on the λ = " + fmt("%g", o.wavelength_m) + " m road: " + joined(parts, "; ") + ".";
}

// Of the rows that corrugate, how many have a threshold (corrugated up to the highest speed)
// and how many a window closed above too: what the model says beside the experiments' onset.
std::string kind_of_onset(
    const Onset& o, const std::vector<std::pair<const OnsetMap*, std::vector<RowOnset>>>& maps) {
  std::vector<std::string> parts;
  for (const auto& [m, rows] : maps) {
    std::size_t threshold = 0, window = 0, some = 0;
    for (const RowOnset& r : rows) {
      if (r.corrugated == 0) continue;
      ++some;
      if (!r.has_onset()) continue;
      (r.top_m_s < o.speeds_m_s.back() ? window : threshold)++;
    }
    parts.push_back("with the " + std::string(reading_name(m->reading)) + " reading " +
                    std::to_string(threshold) + " of the " + std::to_string(some) +
                    " rows that corrugate have such a threshold (corrugated up to " +
                    speed(o.speeds_m_s.back()) + ") and " + std::to_string(window) +
                    " a lower edge v_c and an upper one");
  }
  return "In the model, " + joined(parts, "; ") + ".";
}

using detail::Span;

std::string three_digits(double v) {
  return fmt("%.3g", v);
}

// One map's rows: where it corrugates, its edges, how clean the windows are.
std::string map_item(const Onset& o, const OnsetMap& m, const std::vector<RowOnset>& rows,
                     const sim::Vehicle& vehicle) {
  Span some_z, none_z, onset_v, top_v;
  std::size_t one_window = 0, several = 0, throughout = 0, from_lowest = 0, below_k1 = 0;
  const double k1 = o.wavelength_m * vehicle.omega0_rad_s / (2 * M_PI);
  for (std::size_t row = 0; row < rows.size(); ++row) {
    const double z = damping_ratio(o.dampings_kg_s[row], vehicle);
    const RowOnset& r = rows[row];
    if (r.corrugated == 0) {
      none_z.add(z);
      continue;
    }
    some_z.add(z);
    throughout += r.crossings == 0;
    from_lowest += !r.has_onset() && r.crossings > 0;
    if (r.has_onset()) onset_v.add(r.onset_m_s);
    top_v.add(r.top_m_s);
    below_k1 += r.top_m_s < k1;
    (r.windows == 1 ? one_window : several)++;
  }
  const std::string of = " of " + std::to_string(rows.size()) + " rows";
  std::string text = "With the " + std::string(reading_name(m.reading)) + " reading ";
  if (some_z.n == 0)
    return text + "no row corrugates at any speed (ζ = " + none_z.text(three_digits) + ").";
  text += std::to_string(some_z.n) + of + " (ζ = " + some_z.text(three_digits) +
          ") corrugate at some speed";
  if (onset_v.n)
    text += ", from v_c = " + onset_v.text(three_digits) + " m/s" + " (" +
            std::to_string(onset_v.n) + " rows)";
  if (from_lowest) text += ", " + std::to_string(from_lowest) + " already at the lowest speed";
  if (throughout) text += ", " + std::to_string(throughout) + " at every speed";
  text += "; the highest corrugated speed is " + top_v.text(three_digits) + " m/s" +
          ", below λω0/2π = " + speed(k1) + " (where k = 1) in " + std::to_string(below_k1) +
          " of them";
  text += "; the corrugated speeds form one window in " + std::to_string(one_window) +
          " rows and several (marginal or flattened speeds between) in " + std::to_string(several);
  if (none_z.n)
    text += "; " + std::to_string(none_z.n) + " rows (ζ = " + none_z.text(three_digits) +
            ") corrugate at no speed";
  return text + ".";
}

// The refined rows against the map's.
std::string refined_item(const Onset& o, const OnsetMap& m, const std::vector<RowOnset>& rows,
                         const sim::Vehicle& vehicle) {
  const std::string what = "On the grid refined by " + std::to_string(o.refined_by) + " (the " +
                           reading_name(m.reading) + " reading)";
  if (m.refined_outcome.failed)
    return what + " the rows could not be run: " + m.refined_outcome.message;
  std::size_t same = 0;
  std::vector<std::string> moved, zetas, tops;
  const std::size_t nv = o.speeds_m_s.size();
  for (std::size_t k = 0; k < m.refined_rows.size(); ++k) {
    const std::size_t row = m.refined_rows[k];
    const RowOnset fine = row_onset(row_labels(m.refined, k, nv), o.speeds_m_s);
    const std::string z = ratio(damping_ratio(o.dampings_kg_s[row], vehicle));
    zetas.push_back(z);
    if (rows[row].corrugated > 0 && fine.corrugated > 0 && rows[row].top_m_s != fine.top_m_s)
      tops.push_back("ζ = " + z + ": " + speed(rows[row].top_m_s) + " → " + speed(fine.top_m_s));
    if (same_onset(rows[row], fine)) {
      ++same;
    } else {
      moved.push_back("ζ = " + z + ": " +
                      (rows[row].corrugated ? speed(rows[row].onset_m_s) : std::string("none")) +
                      " → " + (fine.corrugated ? speed(fine.onset_m_s) : std::string("none")));
    }
  }
  std::string text = what + " " + std::to_string(same) + " of " +
                     std::to_string(m.refined_rows.size()) + " rows (ζ = " + joined(zetas, ", ") +
                     ") keep their lowest corrugated speed";
  if (!moved.empty()) text += "; it moves at " + joined(moved, ", ");
  text += tops.empty() ? "; the highest corrugated speed stays in every row"
                       : "; the highest corrugated speed moves at " + joined(tops, ", ");
  return text + " (the speed grid's step is " +
         speed(o.speeds_m_s.size() > 1 ? o.speeds_m_s[1] - o.speeds_m_s[0] : 0.0) + ").";
}

std::string rough_item(const Facts& d) {
  const std::vector<RoughSpeed> speeds = rough_speeds(d.wavelength);
  if (speeds.empty()) return "";
  std::vector<std::string> grows, falls;
  for (const RoughSpeed& s : speeds)
    (s.rms_ratio > 1 ? grows : falls).push_back(fmt("%g", s.speed_m_s));
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const RoughSpeed& s : speeds) lo = std::min(lo, s.rms_ratio), hi = std::max(hi, s.rms_ratio);
  const WavelengthSelection& w = d.wavelength;
  std::string text =
      "The rough road of the wavelength selection (its runs: ISO 8608 class " + w.iso_class +
      ", b = " + prose_number(w.at_speed.run.c.damping_kg_s) +
      " kg/s, ζ = " + ratio(damping_ratio(w.at_speed.run.c.damping_kg_s, d.settings.vehicle)) +
      ", the " + reading_name(w.road.softness_argument) +
      " reading): rms(T)/rms(0) = " + fmt("%.3g", lo) + "–" + fmt("%.3g", hi) + " over " +
      std::to_string(speeds.size()) + " speeds; ";
  if (grows.empty()) return text + "it flattens at every speed, so it has no onset in this range.";
  if (falls.empty())
    return text + "it grows at every speed, so any onset lies below " +
           speed(speeds.front().speed_m_s) + ".";
  return text + "it grows at " + joined(grows, ", ") + " m/s and flattens at " +
         joined(falls, ", ") + " m/s.";
}

}  // namespace

void onset_finding(const Facts& d, const std::vector<FigureSpec>& figures,
                   std::vector<Finding>& out) {
  const Onset& o = d.onset;
  if (!o.ran) return;
  const sim::Vehicle& vehicle = d.settings.vehicle;
  std::vector<std::pair<const OnsetMap*, std::vector<RowOnset>>> maps;
  for (const OnsetMap& m : o.maps) {
    std::vector<RowOnset> rows = map_onsets(o, m);
    if (!rows.empty()) maps.emplace_back(&m, std::move(rows));
  }
  Finding f;
  f.heading = "The onset speed";
  if (maps.empty()) {
    f.text = "No onset map ran (see the runs and checks that failed).";
    out.push_back(f);
    return;
  }
  f.text = lead(o, vehicle, maps);
  for (const auto& [m, rows] : maps) f.details.push_back(map_item(o, *m, rows, vehicle));
  for (const auto& [m, rows] : maps)
    if (!m->refined_rows.empty()) f.details.push_back(refined_item(o, *m, rows, vehicle));
  const double gamma = d.sweep_height.quasi_static_min_gamma;
  if (gamma > 0) {
    std::size_t below = 0;
    for (double b : o.dampings_kg_s) below += damping_ratio(b, vehicle) < gamma;
    f.details.push_back(std::to_string(below) + " of " + std::to_string(o.dampings_kg_s.size()) +
                        " rows lie below ζ = " + ratio(gamma) +
                        ", under which the quasi-static solver is not confirmed by MacCormack "
                        "(docs/model.md §2.4 c, measured at the vehicle's speed): their labels "
                        "are the quasi-static solver's alone.");
  }
  if (const std::string rough = rough_item(d); !rough.empty()) f.details.push_back(rough);
  f.details.push_back(
      "Taberlet, Morris and McElwaine (Phys. Rev. Lett. 99, 068003, 2007) saw ripples appear only "
      "above a critical speed, in laboratory experiments with a wheel rolling on a bed of sand "
      "and in 2D soft-particle simulations; their wheel has no suspension and no tyre (the "
      "authors' project page), so the comparison is of the kind of onset, not of its value. " +
      kind_of_onset(o, maps));
  std::vector<std::string> numbers;
  for (const FigureSpec& s : figures)
    if (s.group == "onset") numbers.push_back(s.number);
  if (!numbers.empty()) f.details.push_back("Figures " + joined(numbers, ", ") + ".");
  out.push_back(f);
}

}  // namespace washboard::report
