// The configuration's cases and sweep: [[case]], [sweep] and its axes, the road checked
// against the cases, and what the commands require of them.
#include "config/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "sim/grid.h"
#include "sim/solver.h"
#include "sim/traffic.h"

#include "config/detail/sections.h"
#include "config/detail/table_reader.h"

namespace washboard::app {
using namespace detail;

void require_one_vehicle(const Config& config, const std::string& what) {
  if (config.traffic.size() == 1 && config.traffic.front().damping_kg_s) {
    throw ConfigError(what + " takes each case's damping: the damping_kg_s of [[vehicle]] \"" +
                      config.traffic.front().name + "\" is used by `washboard sim` only");
  }
  if (!config.has_mixed_traffic()) return;
  throw ConfigError(what + " runs one vehicle; the configuration's traffic has " +
                    std::to_string(config.traffic.size()) +
                    " classes ([[vehicle]] or a speed distribution): mixed traffic runs with "
                    "`washboard sim`");
}

void require_bilateral_contact(const Config& config, const std::string& what) {
  if (config.vehicle.contact == sim::Contact::kBilateral) return;
  throw ConfigError(what +
                    " runs the paper's bilateral contact; vehicle.contact = \"unilateral\" "
                    "runs with `washboard sim` and `washboard sweep`");
}

void require_sweep_contact(const Config& config) {
  if (config.vehicle.contact == sim::Contact::kBilateral ||
      config.sweep.method == sim::Method::kMacCormack ||
      config.sweep.method == sim::Method::kCharacteristics) {
    return;
  }
  throw ConfigError(std::string("vehicle.contact = \"unilateral\" sweeps with sweep.method = "
                                "\"maccormack\" or \"characteristics\" only, not \"") +
                    sim::to_string(config.sweep.method) + "\" (its vehicle never leaves the road)");
}

void require_sine_road(const Config& config, const std::string& what) {
  if (config.road.initial == sim::RoadInitial::kSine) return;
  throw ConfigError(what +
                    " runs the sine of road.initial = \"sine\" (its cases and sweeps are "
                    "over the sine's wavelength); a road of road.initial = \"" +
                    sim::to_string(config.road.initial) + "\" runs with `washboard sim`");
}

namespace {

// A snapshot time as the refusals quote it (six significant digits).
std::string snapshot_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

void check_snapshot_times(const Config& config, const sim::Case& c) {
  // In order and each once: the profiles are written and drawn in the order given, and a
  // repeated time would be a second copy of one profile under two entries.
  for (std::size_t i = 1; i < c.snapshots_s.size(); ++i) {
    if (!(c.snapshots_s[i] > c.snapshots_s[i - 1])) {
      throw ConfigError("case \"" + c.name + "\": snapshots_s must increase strictly, but " +
                        snapshot_number(c.snapshots_s[i]) + " s follows " +
                        snapshot_number(c.snapshots_s[i - 1]) + " s");
    }
  }
  for (double t : c.snapshots_s) {
    if (t > config.solver.duration_s) {
      throw ConfigError("case \"" + c.name + "\": snapshot time " + snapshot_number(t) +
                        " s is after the end of the run (solver.duration_s = " +
                        snapshot_number(config.solver.duration_s) + " s)");
    }
  }
}

namespace detail {

// A road longer than one wavelength holds whole wavelengths of every case: the initial sine
// must close on the loop (the swept wavelengths are checked where a sweep runs: budget.cpp).
// A road that is not a sine has no use for a case's wavelength: one the user gave is refused,
// the built-in cases' are dropped.
void check_road_against_cases(const toml::table& root, Config& c) {
  if (c.road.initial != sim::RoadInitial::kSine) {
    const toml::array* cases = root.get("case") ? root.get("case")->as_array() : nullptr;
    for (std::size_t i = 0; cases && i < cases->size(); ++i) {
      const toml::node* node = cases->get(i)->as_table()->get("wavelength_m");
      if (user_set(node)) {
        fail(*node, "case \"" + c.cases[i].name +
                        "\": wavelength_m is the sine's; with road.initial = \"" +
                        sim::to_string(c.road.initial) +
                        "\" the road's wavelengths are its band (road.n_min_cycles_per_m, "
                        "road.n_max_cycles_per_m)");
      }
    }
    for (sim::Case& k : c.cases) k.wavelength_m = 0;
    return;
  }
  if (c.road.length_m == 0) return;
  const toml::node& node = *root.get("road")->as_table()->get("length_m");
  auto refuse = [&](const std::string& whose, double wavelength_m) {
    fail(node, sim::road_length_refusal(c.road.length_m, whose, wavelength_m));
  };
  for (const sim::Case& k : c.cases) {
    if (sim::road_wavelengths(c.road, k.wavelength_m) == 0)
      refuse("case \"" + k.name + "\"'s", k.wavelength_m);
  }
}

}  // namespace detail

namespace detail {

bool valid_case_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
}

void read_cases(const toml::table& root, Config& c) {
  const toml::node* node = root.get("case");
  if (!node) return;
  const toml::array* array = node->as_array();
  if (!array) fail(*node, "'case' must be an array of tables ([[case]])");
  c.cases.clear();
  std::set<std::string> names;
  for (const toml::node& item : *array) {
    const toml::table* t = item.as_table();
    if (!t) fail(item, "each [[case]] must be a table");
    TableReader r(*t, "case.", kCaseKeys);
    sim::Case k;
    const toml::node* name_node = t->get("name");
    if (!name_node) fail(item, "a [[case]] needs a name");
    k.name = r.string("name", "");
    if (!valid_case_name(k.name)) {
      fail(*name_node, "case.name \"" + k.name +
                           "\" must be 1-64 letters, digits, '_', '-' or '.' (it names a file)");
    }
    if (!names.insert(k.name).second) fail(*name_node, "duplicate case name \"" + k.name + "\"");
    const bool sine = c.road.initial == sim::RoadInitial::kSine;
    if (sine && !t->get("wavelength_m")) fail(item, "case \"" + k.name + "\" needs wavelength_m");
    if (!t->get("damping_kg_s")) fail(item, "case \"" + k.name + "\" needs damping_kg_s");
    if (t->get("wavelength_m")) k.wavelength_m = r.ranged("wavelength_m", 0, sim::kPositive);
    k.damping_kg_s = r.ranged("damping_kg_s", 0, sim::kNonNegative);
    k.snapshots_s = r.numbers("snapshots_s", {});
    for (double s : k.snapshots_s) {
      if (!(s >= 0)) {
        fail(*t->get("snapshots_s"),
             "case \"" + k.name + "\": snapshot time " + format_number(s) + " s must be >= 0");
      }
    }
    r.finish();
    c.cases.push_back(std::move(k));
  }
}

}  // namespace detail

namespace {

sim::SweepAxis read_axis(const toml::node& node, const sim::SweepParameter& parameter_info,
                         std::string& spacing) {
  const std::string parameter = parameter_info.name;
  const toml::table* t = node.as_table();
  if (!t) {
    fail(node, "sweep." + parameter + " must be a table {from, to, count, spacing} or {values}");
  }
  TableReader r(*t, "sweep." + parameter + ".", kAxisKeys);
  sim::SweepAxis axis;
  axis.parameter = parameter;
  axis.vehicle_class = r.string("class", "");
  if (t->get("values")) {
    spacing = "values";
    axis.values = r.numbers("values", {});
    if (axis.values.empty()) fail(node, "sweep." + parameter + ".values must not be empty");
    for (const char* k : {"from", "to", "count", "spacing"}) {
      if (t->get(k))
        fail(*t->get(k), "sweep." + parameter + ": give either values or from/to/count, not both");
    }
  } else {
    for (const char* k : {"from", "to", "count"}) {
      if (!t->get(k)) fail(node, "sweep." + parameter + " needs '" + k + "' (or 'values')");
    }
    const double from = r.number("from", 0);
    const double to = r.number("to", 0);
    const long long count = r.integer("count", 1, 1);
    if (count > 100000)
      fail(*t->get("count"),
           "sweep." + parameter + ".count is absurd (" + std::to_string(count) + ")");
    spacing = r.choice("spacing", "linear", {"linear", "log"});
    const bool log_spacing = spacing == "log";
    if (log_spacing && !(from > 0 && to > 0)) {
      fail(node, "sweep." + parameter + ": log spacing needs from > 0 and to > 0 (got " +
                     format_number(from) + " to " + format_number(to) + ")");
    }
    if (count == 1 && from != to) {
      fail(*t->get("count"), "sweep." + parameter + ": count = 1 needs from == to");
    }
    axis.values = sim::spaced_values(from, to, count, log_spacing);
  }
  r.finish();
  for (double v : axis.values) {
    // from + f (to - from) overflows to inf between finite ends (from = -1e308, to = 1e308).
    const bool ok = std::isfinite(v) && (parameter_info.positive ? v > 0 : v >= 0);
    if (!ok) {
      fail(node, "sweep." + parameter + " values must be " +
                     (parameter_info.positive ? "> 0" : ">= 0") + " (got " + format_number(v) +
                     ")");
    }
  }
  return axis;
}

// A sweep axis of mixed traffic (docs/architecture.md §5.3): `class` names the class whose
// field it sets; a vehicle field of a traffic of several classes must say which; a share
// needs a class and another class to rescale. A class's mass or contact area changes its
// pressure, so its law: Table 1 cannot follow it. One class: the axis is that class's.
void check_axis_against_traffic(const toml::node& node, const Config& c, sim::SweepAxis& axis) {
  const sim::SweepParameter& p = sim::sweep_parameter(axis.parameter);
  const std::string key = "sweep." + axis.parameter;
  const toml::node& at =
      node.as_table() && node.as_table()->get("class") ? *node.as_table()->get("class") : node;
  std::string names;
  std::vector<sim::SweepClassName> classes;
  for (const TrafficClass& k : c.traffic) {
    names += (names.empty() ? "" : ", ") + k.name;
    classes.push_back({k.name, k.group});
  }
  // The rules are sim's (sim/sweep_parameters.h check_sweep_axis); the words and lines here.
  if (axis.vehicle_class.empty()) {
    if (sim::check_sweep_axis(axis, classes).problem == sim::AxisProblem::kNeedsClass) {
      fail(node, key + " needs class = NAME, the [[vehicle]] class whose share it sets" +
                     (names.empty() ? std::string(" (the configuration has one vehicle)")
                                    : " (one of " + names + ")"));
    }
    const bool vehicle_field = p.class_field && axis.parameter != "damping_kg_s";
    if (vehicle_field && c.traffic.size() == 1) axis.vehicle_class = c.traffic.front().name;
    if (vehicle_field && c.traffic.size() > 1) {
      fail(node, key + ": the traffic has " + std::to_string(c.traffic.size()) + " classes (" +
                     names + "): say whose with class = NAME");
    }
    if (axis.vehicle_class.empty()) return;
  }
  const sim::AxisCheck check = sim::check_sweep_axis(axis, classes);
  switch (check.problem) {
    case sim::AxisProblem::kOk:
    case sim::AxisProblem::kNeedsClass:  // refused above (the axis has a class here)
      break;
    case sim::AxisProblem::kNotClassField:
      fail(at, key + " is the " + (axis.parameter == "wavelength_m" ? "case's" : "road's") +
                   ", not a vehicle class's: drop its class");
    case sim::AxisProblem::kNoClasses:
      fail(at, key + ".class needs [[vehicle]] classes (the configuration has one [vehicle])");
    case sim::AxisProblem::kNoSuchClass:
      fail(at, key + ".class \"" + axis.vehicle_class +
                   "\" names no vehicle class (the traffic has " + names + ")");
    case sim::AxisProblem::kGroupSpeed:
      fail(at, key + ": the speeds of \"" + axis.vehicle_class +
                   "\" are its speed distribution's nodes: sweep one node (" + axis.vehicle_class +
                   "-1, ...) or change its speed_m_s.mean");
    case sim::AxisProblem::kShareWithoutOthers:
      fail(at, key + " needs two vehicle classes or more: the other shares are rescaled");
    case sim::AxisProblem::kShareOutOfRange:  // read_axis refused values below 0
      fail(node, key + " values must be <= 1 (got " + format_number(check.value) + ")");
  }
  if ((axis.parameter == "mass_kg" || axis.parameter == "contact_area_m2") &&
      c.softness.source == SoftnessSource::kTable1) {
    fail(node,
         key + " of class \"" + axis.vehicle_class +
             "\" changes its pressure, but softness.source = \"table1\" holds at the paper's "
             "vehicle pressure only: use softness.source = \"fit\" (the fitted P-laws at each "
             "cell's pressure) or \"custom\"");
  }
}

}  // namespace

namespace detail {

void read_sweep(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "sweep");
  if (!t) return;
  static const std::vector<std::string> keys = sweep_keys();
  TableReader r(*t, "sweep.", keys);
  c.sweep.method = method_of(r.choice("method", "quasi-static", kMethodNames));
  c.sweep.refine_every = static_cast<int>(r.integer("refine_every", 4, 1));
  c.sweep.solver_check_points = static_cast<int>(r.integer("solver_check_points", 1, 1, 64));
  c.sweep.solver_check_low_damping =
      static_cast<int>(r.integer("solver_check_low_damping", 2, 0, 64));
  c.sweep.axes.clear();
  c.sweep.spacing.clear();
  // Axes in the order the file lists them: the first varies slowest.
  struct Read {
    std::size_t position;
    sim::SweepAxis axis;
    std::string spacing;
  };
  std::vector<Read> ordered;
  for (const auto& p : sim::sweep_parameters()) {
    if (const toml::node* node = r.get(p.name)) {
      Read read{node->source().begin.line * 1000 + node->source().begin.column, {}, {}};
      read.axis = read_axis(*node, p, read.spacing);
      ordered.push_back(std::move(read));
    }
  }
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const Read& a, const Read& b) { return a.position < b.position; });
  for (Read& read : ordered) {
    check_axis_against_traffic(*r.get(read.axis.parameter), c, read.axis);
    c.sweep.axes.push_back(std::move(read.axis));
    c.sweep.spacing.push_back(read.spacing);
  }
  if (c.has_mixed_traffic() && (c.sweep.method == sim::Method::kHeunCentral ||
                                c.sweep.method == sim::Method::kCharacteristics)) {
    fail(*r.get("method"), std::string("sweep.method = \"") + sim::to_string(c.sweep.method) +
                               "\" runs one vehicle, not mixed traffic (" +
                               std::to_string(c.traffic.size()) +
                               " classes): use maccormack or quasi-static");
  }
  r.finish();
}

}  // namespace detail

}  // namespace washboard::app
