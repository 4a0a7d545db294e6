#include "config/config.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/input_file.h"
#include "core/sha256.h"
#include "fit/input_error.h"
#include "profile/iso8608.h"
#include "profile/profile_data.h"
#include "sim/grid.h"
#include "sim/solver.h"
#include "sim/traffic.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

// The paper's values and cases (docs/model.md §2.1, paper sections III.C-D). samples/paper.toml
// spells out the same; a test checks that the two agree.
const char* const kDefaultToml = R"(
[vehicle]
mass_kg = 1000.0
speed_m_s = 10.0
contact_area_m2 = 0.16
omega0_rad_s = 100.0

[road]
initial_amplitude_m = 0.01
softness_argument = "height"

[softness]
source = "table1"

[solver]
method = "maccormack"
grid = "resonance"
cells = 64
resonance_cells = 64
courant = 0.5
duration_s = 3600.0
outputs = 60
rtol = 1e-6

[[case]]
name = "fig9"
wavelength_m = 1.0
damping_kg_s = 2.0e4
snapshots_s = [0.0, 600.0, 1800.0, 3600.0]

[[case]]
name = "fig10"
wavelength_m = 1.0
damping_kg_s = 1.0e5
snapshots_s = [0.0, 600.0, 1800.0, 3600.0]

[sweep]
method = "quasi-static"
wavelength_m = { from = 0.4, to = 2.0, count = 32, spacing = "linear" }
damping_kg_s = { from = 5.0e3, to = 2.0e5, count = 32, spacing = "log" }
refine_every = 4
solver_check_points = 1

[fit]
methods = ["paper", "global-ode"]
exclude_masses_kg = [0.4]
right_points = 10
left_points = 6
monte_carlo_realisations = 200
monte_carlo_seed = 1
)";

const char* const kDefaultsName = "<built-in defaults>";

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string nearest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) best_distance = d, best = candidate;
  }
  return best;
}

// "FILE:LINE: " for a node, or "--set KEY=VALUE: " for an override.
std::string where(const toml::source_region& region) {
  if (!region.path) return kDefaultsName + std::string(": ");
  const std::string& path = *region.path;
  if (path.rfind("--set ", 0) == 0) return path + ": ";
  return path + ":" + std::to_string(region.begin.line) + ": ";
}

[[noreturn]] void fail(const toml::node& node, const std::string& message) {
  throw ConfigError(where(node.source()) + message);
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

// Reads one table, remembering which keys were read, so that the rest can be refused.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, const std::vector<std::string>& keys)
      : table_(table), prefix_(std::move(prefix)), keys_(keys) {}

  const toml::node* get(const std::string& key) {
    used_.insert(key);
    return table_.get(key);
  }

  double number(const std::string& key, double fallback) {
    const toml::node* node = get(key);
    if (!node) return fallback;
    if (auto v = node->value_exact<double>()) return check_finite(*node, key, *v);
    if (auto v = node->value_exact<int64_t>()) return static_cast<double>(*v);
    fail(*node, name(key) + " must be a number (got " + type_name(*node) + ")");
  }

  double positive(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v > 0)) fail(*table_.get(key), name(key) + " must be > 0 (got " + format_number(v) + ")");
    return v;
  }

  // A number in a range that is sim's (sim/parameters.h), refused in sim's words.
  double ranged(const std::string& key, double fallback, const sim::Range& range) {
    const double v = number(key, fallback);
    const std::string why = sim::range_refusal(name(key), v, range);
    if (!why.empty()) fail(*table_.get(key), why);
    return v;
  }

  double non_negative(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v >= 0)) {
      fail(*table_.get(key), name(key) + " must be >= 0 (got " + format_number(v) + ")");
    }
    return v;
  }

  // `maximum` defaults to what an int holds: most integers are stored in one, and a larger
  // value must be refused, not wrapped (cells = 2^32 + 8 would silently become 8).
  long long integer(const std::string& key, long long fallback, long long minimum,
                    long long maximum = std::numeric_limits<int>::max()) {
    const toml::node* node = get(key);
    if (!node) return fallback;
    auto v = node->value_exact<int64_t>();
    if (!v) fail(*node, name(key) + " must be an integer (got " + type_name(*node) + ")");
    if (*v < minimum) {
      fail(*node, name(key) + " must be >= " + std::to_string(minimum) + " (got " +
                      std::to_string(*v) + ")");
    }
    if (*v > maximum) {
      fail(*node, name(key) + " must be <= " + std::to_string(maximum) + " (got " +
                      std::to_string(*v) + ")");
    }
    return *v;
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* node = get(key);
    if (!node) return fallback;
    auto v = node->value_exact<bool>();
    if (!v) fail(*node, name(key) + " must be true or false (got " + type_name(*node) + ")");
    return *v;
  }

  std::string string(const std::string& key, const std::string& fallback) {
    const toml::node* node = get(key);
    if (!node) return fallback;
    auto v = node->value_exact<std::string>();
    if (!v) fail(*node, name(key) + " must be a string (got " + type_name(*node) + ")");
    return *v;
  }

  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) {
    const std::string v = string(key, fallback);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
      fail(*table_.get(key), name(key) + " must be one of " + list + " (got \"" + v + "\")");
    }
    return v;
  }

  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback) {
    const toml::node* node = get(key);
    if (!node) return fallback;
    const toml::array* array = node->as_array();
    if (!array)
      fail(*node, name(key) + " must be an array of numbers (got " + type_name(*node) + ")");
    std::vector<double> out;
    for (const toml::node& item : *array) {
      if (auto v = item.value_exact<double>()) {
        out.push_back(check_finite(item, key, *v));
      } else if (auto i = item.value_exact<int64_t>()) {
        out.push_back(static_cast<double>(*i));
      } else {
        fail(item, name(key) + " must hold numbers only (got " + type_name(item) + ")");
      }
    }
    return out;
  }

  // A relative path in a file is relative to that file; elsewhere to the current directory.
  std::string path(const std::string& key, const std::string& fallback) {
    const std::string v = string(key, fallback);
    if (v.empty()) return v;
    fs::path p(v);
    const toml::node* node = table_.get(key);
    if (p.is_relative() && node && node->source().path) {
      const std::string& source = *node->source().path;
      if (source.rfind("--set ", 0) != 0) p = fs::path(source).parent_path() / p;
    }
    return fs::absolute(p).lexically_normal().string();
  }

  // Refuses every key that no read asked for, suggesting the nearest valid one.
  void finish() const {
    for (const auto& [key, node] : table_) {
      const std::string k(key.str());
      if (used_.count(k)) continue;
      std::string message = "unknown key '" + name(k) + "'";
      const std::string suggestion = nearest(k, keys_);
      if (!suggestion.empty()) message += " (did you mean '" + name(suggestion) + "'?)";
      fail(node, message);
    }
  }

  std::string name(const std::string& key) const { return prefix_ + key; }

 private:
  static std::string type_name(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a number";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::table:
        return "a table";
      default:
        return "a date or time";
    }
  }

  double check_finite(const toml::node& node, const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(node, name(key) + " must be finite (got " + format_number(v) + ")");
    return v;
  }

  const toml::table& table_;
  std::string prefix_;
  const std::vector<std::string>& keys_;
  std::set<std::string> used_;
};

const toml::table* section(const toml::table& root, const std::string& key) {
  const toml::node* node = root.get(key);
  if (!node) return nullptr;
  if (!node->is_table()) fail(*node, "'" + key + "' must be a table");
  return node->as_table();
}

const std::vector<std::string> kTopKeys = {"vehicle",  "road",        "softness",
                                           "solver",   "case",        "sweep",
                                           "fit",      "render",      "wavelength_selection",
                                           "profiles", "uncertainty", "mixed_traffic",
                                           "stripes",  "sensitivity", "traffic",
                                           "phase",    "onset"};
const std::vector<std::string> kStripesKeys = {"enabled",       "speeds_m_s", "omega0s_rad_s",
                                               "dampings_kg_s", "step",       "harmonics"};
const std::vector<std::string> kSensitivityKeys = {"enabled", "amplitudes_m", "durations_s"};
const std::vector<std::string> kOnsetKeys = {"enabled",      "wavelength_m", "speed_from_m_s",
                                             "speed_to_m_s", "speeds",       "dampings",
                                             "refined_rows", "damping_ratio"};
const std::vector<std::string> kPhaseKeys = {"rule"};
const std::vector<std::string> kMixedTrafficKeys = {
    "enabled",         "name",         "mass_kg",      "speed_m_s",
    "contact_area_m2", "omega0_rad_s", "damping_kg_s", "shares"};
const std::vector<std::string> kUncertaintyKeys = {"enabled", "samples", "source", "seed",
                                                   "points"};
const std::vector<std::string> kProfilesKeys = {"files",  "speeds_m_s", "x_unit",
                                                "z_unit", "periodic",   "resample"};
const std::vector<std::string> kRenderKeys = {"backend"};
const std::vector<std::string> kTrafficClockKeys = {"vehicles_per_day", "axles_per_vehicle",
                                                    "patch_length_m", "trigger_depth_m"};
const std::vector<std::string> kWavelengthKeys = {
    "enabled", "length_m",   "iso_class", "n_min_cycles_per_m", "n_max_cycles_per_m",
    "seed",    "speeds_m_s", "snapshots"};
const std::vector<std::string> kVehicleKeys = {"mass_kg", "speed_m_s", "contact_area_m2",
                                               "omega0_rad_s", "contact"};
// A [[vehicle]] class's: the vehicle's, and its own damping (else the case's) and share.
// Its volume instead of its share: vehicles_per_day (docs/model.md §2.10).
const std::vector<std::string> kVehicleClassKeys = {
    "name",         "mass_kg",      "speed_m_s", "contact_area_m2",
    "omega0_rad_s", "damping_kg_s", "share",     "vehicles_per_day"};
const std::vector<std::string> kSpeedDistributionKeys = {"mean", "sd", "classes"};
const std::vector<std::string> kRoadKeys = {"initial_amplitude_m",
                                            "softness_argument",
                                            "length_m",
                                            "initial",
                                            "seed",
                                            "iso_class",
                                            "gd_n0_m3",
                                            "waviness",
                                            "rms_m",
                                            "n_min_cycles_per_m",
                                            "n_max_cycles_per_m",
                                            "profile_file",
                                            "profile_x_unit",
                                            "profile_z_unit",
                                            "profile_periodic",
                                            "profile_resample"};
// The keys of each initial profile but the sine's.
const std::vector<std::string> kRandomRoadKeys = {"seed", "iso_class", "gd_n0_m3", "waviness",
                                                  "rms_m"};
const std::vector<std::string> kFileRoadKeys = {"profile_file", "profile_x_unit", "profile_z_unit",
                                                "profile_periodic", "profile_resample"};
const std::vector<std::string> kBandKeys = {"n_min_cycles_per_m", "n_max_cycles_per_m"};
const std::vector<std::string> kSoftnessKeys = {"source",  "alpha_per_mm", "beta_per_mm", "gamma_a",
                                                "gamma_b", "fit_file",     "fit_method"};
const std::vector<std::string> kSolverKeys = {"method",  "grid",       "cells",   "resonance_cells",
                                              "courant", "duration_s", "outputs", "rtol"};
const std::vector<std::string> kCaseKeys = {"name", "wavelength_m", "damping_kg_s", "snapshots_s"};
const std::vector<std::string> kFitKeys = {"data",
                                           "synth_recipe",
                                           "methods",
                                           "exclude_masses_kg",
                                           "right_points",
                                           "left_points",
                                           "monte_carlo_realisations",
                                           "monte_carlo_seed"};
const std::vector<std::string> kAxisKeys = {"from", "to", "count", "spacing", "values", "class"};

std::vector<std::string> sweep_keys() {
  std::vector<std::string> keys{"method", "refine_every", "solver_check_points",
                                "solver_check_low_damping"};
  for (const auto& p : sim::sweep_parameters()) keys.push_back(p.name);
  return keys;
}

const std::vector<std::string> kMethodNames = {"maccormack", "heun-central", "quasi-static",
                                               "characteristics"};

sim::Method method_of(const std::string& name) {
  return *parse_method(name);
}

bool valid_case_name(const std::string& name);

// What a speed distribution left out (sim/traffic.h): nodes at or below 0 m/s, negligible
// ones, and what that did to the mean, printed with the digits that tell the two apart.
std::string left_out_speeds(const sim::SpeedClasses& speeds, int count, double mean, double sd) {
  double mean_kept = 0;
  for (const sim::SpeedNode& n : speeds.nodes) mean_kept += n.weight * n.speed_m_s;
  const auto text = [](const char* format, auto... values) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, format, values...);
    return std::string(buffer);
  };
  std::string out;
  if (speeds.dropped > 0) {
    out += text(
        "%d of its %d Gauss-Hermite nodes lie at or below 0 m/s and are left out (%.1f %% "
        "of the normal's weight)",
        speeds.dropped, count, 100 * speeds.dropped_weight);
  }
  if (speeds.negligible > 0) {
    out += out.empty() ? text("%d of its %d Gauss-Hermite nodes", speeds.negligible, count)
                       : text("; %d more", speeds.negligible);
    out += text(" carry less than %.0e of the normal's weight each (%.2g in all) and are left out",
                sim::kNegligibleSpeedWeight, speeds.negligible_weight);
  }
  int digits = 3;
  while (digits < 17 && text("%.*g", digits, mean_kept) == text("%.*g", digits, mean)) ++digits;
  if (digits == 17) return out + "; the classes' mean speed stays " + text("%.3g", mean) + " m/s";
  out += "; the classes' mean speed is " + text("%.*g", digits, mean_kept) + " m/s, not " +
         text("%.*g", digits, mean) + " m/s";
  if (speeds.dropped > 0) out += text(" (sd %.3g m/s is large for that mean)", sd);
  return out;
}

// speed_m_s = {mean, sd, classes}: the class as `classes` classes at the Gauss-Hermite
// speeds (sim/traffic.h), each with its weight of the class's share.
std::vector<TrafficClass> expand_speed_distribution(const toml::node& node,
                                                    const std::string& prefix,
                                                    const TrafficClass& base,
                                                    std::vector<std::string>& warnings) {
  const toml::table& t = *node.as_table();
  TableReader r(t, prefix + "speed_m_s.", kSpeedDistributionKeys);
  for (const char* key : {"mean", "sd"}) {
    if (!t.get(key)) fail(node, prefix + "speed_m_s needs " + key + " (and optionally classes)");
  }
  const double mean = r.positive("mean", 0);
  const double sd = r.positive("sd", 0);
  const int count = static_cast<int>(r.integer("classes", 5, 1, 64));
  r.finish();
  const sim::SpeedClasses speeds = sim::gauss_hermite_speeds(mean, sd, count);
  if (speeds.dropped + speeds.negligible > 0) {
    warnings.push_back(where(node.source()) + prefix +
                       "speed_m_s: " + left_out_speeds(speeds, count, mean, sd));
  }
  std::vector<TrafficClass> out;
  for (std::size_t k = 0; k < speeds.nodes.size(); ++k) {
    TrafficClass cls = base;
    cls.name = base.name + "-" + std::to_string(k + 1);
    cls.group = base.name;
    cls.vehicle.speed_m_s = speeds.nodes[k].speed_m_s;
    cls.share = base.share * speeds.nodes[k].weight;
    if (base.vehicles_per_day)
      cls.vehicles_per_day = *base.vehicles_per_day * speeds.nodes[k].weight;
    out.push_back(cls);
  }
  return out;
}

// One class from a [vehicle] table or a [[vehicle]] entry: the paper's car where a key is
// not given.
std::vector<TrafficClass> read_vehicle_class(const toml::table& t, TableReader& r,
                                             const std::string& prefix, TrafficClass cls,
                                             std::vector<std::string>& warnings) {
  cls.vehicle.mass_kg = r.ranged("mass_kg", cls.vehicle.mass_kg, sim::kPositive);
  cls.vehicle.contact_area_m2 =
      r.ranged("contact_area_m2", cls.vehicle.contact_area_m2, sim::kPositive);
  cls.vehicle.omega0_rad_s = r.ranged("omega0_rad_s", cls.vehicle.omega0_rad_s, sim::kPositive);
  const toml::node* speed = t.get("speed_m_s");
  if (speed && speed->is_table()) {
    r.get("speed_m_s");
    return expand_speed_distribution(*speed, prefix, cls, warnings);
  }
  cls.vehicle.speed_m_s = r.ranged("speed_m_s", cls.vehicle.speed_m_s, sim::kPositive);
  return {cls};
}

double positive_at_most(TableReader& r, const toml::table& t, const std::string& key,
                        double fallback, double limit);

// [[vehicle]]: each entry a class with a unique name, and either shares > 0 that sum to 1
// or every class's own vehicles_per_day (the shares derived once [traffic] is read,
// derive_volume_shares).
void read_traffic(const toml::array& array, Config& c) {
  std::set<std::string> names;
  double total = 0;
  const auto has_volume = [&](std::size_t i) {
    return array.get(i)->is_table() && array.get(i)->as_table()->get("vehicles_per_day");
  };
  const bool volumes = !array.empty() && has_volume(0);
  for (std::size_t i = 0; i < array.size(); ++i) {
    const toml::node& item = *array.get(i);
    const toml::table* t = item.as_table();
    if (!t) fail(item, "each [[vehicle]] must be a table");
    TableReader r(*t, "vehicle.", kVehicleClassKeys);
    TrafficClass cls;
    cls.entry = static_cast<int>(i);
    cls.name = r.string("name", "vehicle" + std::to_string(i + 1));
    if (!valid_case_name(cls.name)) {
      fail(t->get("name") ? *t->get("name") : item,
           "vehicle.name \"" + cls.name + "\" must be 1-64 letters, digits, '_', '-' or '.'");
    }
    if (!names.insert(cls.name).second) {
      fail(*t->get("name"), "duplicate vehicle name \"" + cls.name + "\"");
    }
    if (t->get("damping_kg_s")) cls.damping_kg_s = r.ranged("damping_kg_s", 0, sim::kNonNegative);
    if (has_volume(i) != volumes) {
      fail(has_volume(i) ? *t->get("vehicles_per_day") : item,
           "vehicle \"" + cls.name + "\"" + (volumes ? " needs" : " has") +
               " vehicles_per_day: every [[vehicle]] gives its own volume, or none does and "
               "each gives its share");
    }
    if (volumes) {
      if (t->get("share")) {
        fail(*t->get("share"), "vehicle \"" + cls.name +
                                   "\" gives share and vehicles_per_day: give one (with volumes "
                                   "the shares follow from them)");
      }
      cls.vehicles_per_day = positive_at_most(r, *t, "vehicles_per_day", 0, 1e6);
      for (TrafficClass& k : read_vehicle_class(*t, r, "vehicle.", cls, c.warnings)) {
        c.traffic.push_back(std::move(k));
      }
      r.finish();
      continue;
    }
    if (!t->get("share") && array.size() > 1) {
      fail(item, "vehicle \"" + cls.name + "\" needs a share (the fraction of the road's " +
                     "loading time; the shares of [[vehicle]] sum to 1)");
    }
    cls.share = r.positive("share", 1.0);
    if (cls.share > 1) {
      fail(*t->get("share"), "vehicle.share of \"" + cls.name + "\" must be <= 1 (got " +
                                 format_number(cls.share) + ")");
    }
    total += cls.share;
    for (TrafficClass& k : read_vehicle_class(*t, r, "vehicle.", cls, c.warnings)) {
      c.traffic.push_back(std::move(k));
    }
    r.finish();
  }
  if (array.empty()) fail(array, "[[vehicle]] needs at least one vehicle class");
  if (!volumes && std::fabs(total - 1.0) > 1e-9) {
    fail(*array.get(0), "the shares of [[vehicle]] sum to " + format_number(total) +
                            ", not 1 (each is the fraction of the road's loading time)");
  }
}

void read_vehicle(const toml::table& root, Config& c) {
  const toml::node* node = root.get("vehicle");
  if (!node) return;
  if (const toml::array* array = node->as_array()) {
    read_traffic(*array, c);
    c.vehicle = c.traffic.front().vehicle;
    return;
  }
  const toml::table* t = section(root, "vehicle");
  TableReader r(*t, "vehicle.", kVehicleKeys);
  if (const toml::node* volume = t->get("vehicles_per_day")) {
    fail(*volume,
         "vehicle.vehicles_per_day is a [[vehicle]] class's volume: the one [vehicle]'s "
         "is traffic.vehicles_per_day");
  }
  TrafficClass cls;
  cls.name = "vehicle";
  cls.vehicle = c.vehicle;
  std::vector<TrafficClass> classes = read_vehicle_class(*t, r, "vehicle.", cls, c.warnings);
  const sim::Contact contact =
      r.choice("contact", "bilateral", {"bilateral", "unilateral"}) == "unilateral"
          ? sim::Contact::kUnilateral
          : sim::Contact::kBilateral;
  if (contact == sim::Contact::kUnilateral && classes.size() > 1) {
    fail(*t->get("contact"),
         "vehicle.contact = \"unilateral\" runs one vehicle, not a speed "
         "distribution (" +
             std::to_string(classes.size()) + " classes)");
  }
  for (TrafficClass& k : classes) k.vehicle.contact = contact;
  r.finish();
  c.vehicle = classes.front().vehicle;
  // A speed distribution makes the one [vehicle] a traffic of classes; a plain [vehicle]
  // stays the paper's one vehicle.
  if (t->get("speed_m_s") && t->get("speed_m_s")->is_table()) c.traffic = std::move(classes);
}

// A node the user wrote (a file or --set), not one of the built-in defaults.
bool user_set(const toml::node* node) {
  return node && node->source().path && *node->source().path != kDefaultsName;
}

// Keys that belong to another initial profile than the one chosen are refused, not ignored.
void refuse_keys_of_other_profiles(const toml::table& t, TableReader& r,
                                   const std::string& initial) {
  const auto refuse = [&](const std::vector<std::string>& keys, const std::string& wanted) {
    for (const std::string& key : keys) {
      if (const toml::node* node = t.get(key);
          node && wanted.find('"' + initial + '"') == std::string::npos)
        fail(*node, r.name(key) + " is used only with road.initial = " + wanted +
                        " (initial is \"" + initial + "\")");
    }
  };
  refuse(kRandomRoadKeys, "\"random\"");
  refuse(kFileRoadKeys, "\"file\"");
  refuse(kBandKeys, "\"random\" or \"file\"");
  if (initial != "sine" && user_set(t.get("initial_amplitude_m"))) {
    fail(*t.get("initial_amplitude_m"),
         "road.initial_amplitude_m is the sine's (road.initial is \"" + initial +
             "\": its roughness sets the heights)");
  }
}

void read_roughness(const toml::table& t, TableReader& r, sim::Road& road) {
  if (!t.get("length_m"))
    fail(*t.get("initial"), "road.initial = \"random\" needs road.length_m (the loop's length)");
  int given = 0;
  for (const char* key : {"iso_class", "gd_n0_m3", "rms_m"}) given += t.get(key) != nullptr;
  if (given != 1) {
    fail(*t.get("initial"),
         std::string("road.initial = \"random\" needs exactly one of road.iso_class, ") +
             "road.gd_n0_m3 (a power-law PSD) and road.rms_m (a white band); " +
             std::to_string(given) + " given");
  }
  sim::Roughness& rough = road.roughness;
  rough.seed =
      static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  if (t.get("iso_class")) {
    const std::string letter = r.choice("iso_class", "A", {"A", "B", "C", "D", "E", "F", "G", "H"});
    rough.gd_n0_m3 = profile::iso_class_centre_m3(letter[0] - 'A');
  }
  rough.gd_n0_m3 = r.positive("gd_n0_m3", rough.gd_n0_m3);
  rough.waviness = r.non_negative("waviness", rough.waviness);
  if (t.get("rms_m")) {
    if (t.get("waviness"))
      fail(*t.get("waviness"),
           "road.waviness is the power law's, not the white band's (road.rms_m)");
    rough.spectrum = sim::Roughness::Spectrum::kWhite;
    rough.rms_m = r.positive("rms_m", 0);
  }
}

void read_measured_road(const toml::table& t, TableReader& r, sim::Road& road) {
  if (t.get("length_m")) {
    fail(*t.get("length_m"),
         "road.length_m is the measured profile's with road.initial = \"file\"");
  }
  if (!t.get("profile_file"))
    fail(*t.get("initial"), "road.initial = \"file\" needs road.profile_file");
  profile::ProfileReadOptions options;
  const auto unit = [&](const char* key, const char* fallback) {
    const std::string u = r.choice(key, fallback, {"m", "mm"});
    return profile::parse_length_unit(u);
  };
  options.x_unit = unit("profile_x_unit", "m");
  options.z_unit = unit("profile_z_unit", "mm");
  options.resample = r.boolean("profile_resample", false);
  options.resample_hint = "road.profile_resample = true interpolates onto an even grid";
  const profile::ProfileData data = profile::read_profile(r.path("profile_file", ""), options);
  road.measured_height_m = data.height_m;
  road.measured_spacing_m = data.spacing_m;
  road.measured_periodic = r.boolean("profile_periodic", false);
  road.length_m = data.spacing_m * static_cast<double>(data.height_m.size());
}

void read_band(const toml::table& t, TableReader& r, sim::Road& road) {
  road.n_min_cycles_per_m = r.non_negative("n_min_cycles_per_m", road.n_min_cycles_per_m);
  road.n_max_cycles_per_m = r.positive("n_max_cycles_per_m", road.n_max_cycles_per_m);
  const toml::node* band_node = t.get("n_max_cycles_per_m");
  if (!band_node) band_node = t.get("n_min_cycles_per_m");
  const toml::node& where_band = band_node ? *band_node : *t.get("initial");
  if (!(road.n_min_cycles_per_m < road.n_max_cycles_per_m)) {
    const toml::node* n_min = t.get("n_min_cycles_per_m");
    fail(n_min ? *n_min : where_band,
         "road.n_min_cycles_per_m = " + format_number(road.n_min_cycles_per_m) +
             " must be below road.n_max_cycles_per_m = " + format_number(road.n_max_cycles_per_m));
  }
  const std::string why = sim::band_refusal(road);
  if (!why.empty()) fail(where_band, why);
}

void read_road(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "road");
  if (!t) return;
  TableReader r(*t, "road.", kRoadKeys);
  c.road.initial_amplitude_m =
      r.ranged("initial_amplitude_m", c.road.initial_amplitude_m, sim::kNonNegative);
  const std::string arg = r.choice("softness_argument", "height", {"height", "settlement"});
  c.road.softness_argument =
      arg == "height" ? sim::SoftnessArgument::kHeight : sim::SoftnessArgument::kSettlement;
  const std::string initial = r.choice("initial", "sine", {"sine", "random", "file"});
  refuse_keys_of_other_profiles(*t, r, initial);
  c.road.initial = initial == "sine"     ? sim::RoadInitial::kSine
                   : initial == "random" ? sim::RoadInitial::kRandom
                                         : sim::RoadInitial::kFile;
  if (r.get("length_m")) c.road.length_m = r.positive("length_m", 0);
  if (c.road.initial == sim::RoadInitial::kRandom) read_roughness(*t, r, c.road);
  if (c.road.initial == sim::RoadInitial::kFile) read_measured_road(*t, r, c.road);
  if (c.road.initial != sim::RoadInitial::kSine) read_band(*t, r, c.road);
  r.finish();
}

}  // namespace

namespace {

// Table 1 is the law at the paper's vehicle pressure: a class pressing otherwise needs the
// fitted P-laws (or a law of its own), not the paper's numbers taken as if they held there.
void check_traffic_against_softness(const toml::table& root, const Config& c) {
  if (c.softness.source != SoftnessSource::kTable1) return;
  const double paper_Pa = sim::contact_pressure_Pa(sim::Vehicle{});
  for (const TrafficClass& k : c.traffic) {
    const double P = sim::contact_pressure_Pa(k.vehicle);
    if (std::fabs(P / paper_Pa - 1) <= 1e-9) continue;
    const toml::node* vehicle = root.get("vehicle");
    const toml::node* where = k.entry >= 0 ? vehicle->as_array()->get(k.entry) : vehicle;
    std::ostringstream msg;
    msg.precision(6);
    msg << "vehicle \"" << k.name << "\" presses " << P
        << " Pa, but softness.source = \"table1\" holds at the paper's vehicle pressure "
        << paper_Pa
        << " Pa only: use softness.source = \"fit\" (the fitted P-laws at each class's "
           "pressure) or \"custom\"";
    fail(*where, msg.str());
  }
}

// Unilateral contact is MacCormack's and the characteristics' (docs/model.md §2.11): the
// quasi-static steady response and heun-central keep the tyre on the road.
void check_contact_against_solver(const toml::table& root, const Config& c) {
  if (c.vehicle.contact != sim::Contact::kUnilateral ||
      c.solver.method == sim::Method::kMacCormack ||
      c.solver.method == sim::Method::kCharacteristics) {
    return;
  }
  const toml::node* method = root.at_path("solver.method").node();
  fail(method ? *method : *root.at_path("vehicle.contact").node(),
       std::string("vehicle.contact = \"unilateral\" runs with solver.method = \"maccormack\" "
                   "or \"characteristics\" only, not \"") +
           sim::to_string(c.solver.method) + "\" (its vehicle never leaves the road)");
}

// heun-central (the appendix as printed, kept to show its instability) and characteristics
// (one speed: its step is the one vehicle's dx / v) run one vehicle.
void check_traffic_against_solver(const toml::table& root, const Config& c) {
  if (!c.has_mixed_traffic() || (c.solver.method != sim::Method::kHeunCentral &&
                                 c.solver.method != sim::Method::kCharacteristics)) {
    return;
  }
  const toml::node* method = root.at_path("solver.method").node();
  fail(method ? *method : *root.get("vehicle"),
       std::string("solver.method = \"") + sim::to_string(c.solver.method) +
           "\" runs one vehicle, not mixed traffic (" + std::to_string(c.traffic.size()) +
           " classes): use maccormack or quasi-static");
}

}  // namespace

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

namespace {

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

void read_softness(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "softness");
  if (!t) return;
  TableReader r(*t, "softness.", kSoftnessKeys);
  const std::string source = r.choice("source", "table1", {"table1", "fit", "custom"});
  c.softness.source = source == "table1" ? SoftnessSource::kTable1
                      : source == "fit"  ? SoftnessSource::kFit
                                         : SoftnessSource::kCustom;
  sim::SoftnessLaw& law = c.softness.custom;
  law.alpha_per_mm = r.number("alpha_per_mm", law.alpha_per_mm);
  law.beta_per_mm = r.number("beta_per_mm", law.beta_per_mm);
  law.gamma_a = r.number("gamma_a", law.gamma_a);
  law.gamma_b = r.number("gamma_b", law.gamma_b);
  c.softness.fit_file = r.path("fit_file", "");
  c.softness.fit_method = r.string("fit_method", c.softness.fit_method);
  if (c.softness.source == SoftnessSource::kFit && c.softness.fit_file.empty()) {
    fail(*t->get("source"), "softness.source = \"fit\" needs softness.fit_file (a fit.json)");
  }
  // A law number beside source = "table1" would be silently ignored: refused instead.
  const auto only_with = [&](const char* key, const char* wanted) {
    if (const toml::node* node = t->get(key); node && source != wanted) {
      fail(*node, r.name(key) + " is used only with softness.source = \"" + wanted +
                      "\" (source is \"" + source + "\")");
    }
  };
  for (const char* key : {"alpha_per_mm", "beta_per_mm", "gamma_a", "gamma_b"}) {
    only_with(key, "custom");
  }
  only_with("fit_file", "fit");
  only_with("fit_method", "fit");
  r.finish();
}

void read_solver(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "solver");
  if (!t) return;
  TableReader r(*t, "solver.", kSolverKeys);
  c.solver.method = method_of(r.choice("method", "maccormack", kMethodNames));
  c.solver.grid = r.choice("grid", "resonance", {"resonance", "per-wavelength"}) == "resonance"
                      ? sim::Grid::kResonance
                      : sim::Grid::kPerWavelength;
  // The ranges are sim's (sim/parameters.h); the messages name the key's line.
  c.solver.cells = static_cast<int>(r.integer("cells", c.solver.cells, sim::kMinCells));
  c.solver.resonance_cells =
      static_cast<int>(r.integer("resonance_cells", c.solver.resonance_cells, sim::kMinCells));
  c.solver.courant = r.ranged("courant", c.solver.courant, sim::kCourantRange);
  c.solver.duration_s = r.ranged("duration_s", c.solver.duration_s, sim::kPositive);
  c.solver.outputs = static_cast<int>(r.integer("outputs", c.solver.outputs, sim::kMinOutputs));
  c.solver.rtol = r.ranged("rtol", c.solver.rtol, sim::kPositive);
  r.finish();
}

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

// Which fit methods run: "paper" always (global-ode starts from its estimates), each once.
std::vector<std::string> read_fit_methods(TableReader& r, const toml::table& t,
                                          const std::vector<std::string>& fallback) {
  const toml::node* node = r.get("methods");
  if (!node) return fallback;
  const toml::array* array = node->as_array();
  if (!array) fail(*node, "fit.methods must be an array of strings");
  std::vector<std::string> methods;
  for (const toml::node& item : *array) {
    const auto name = item.value_exact<std::string>();
    if (!name || (*name != fit::kMethodPaper && *name != fit::kMethodGlobalOde)) {
      fail(item, "fit.methods must hold \"paper\" and optionally \"global-ode\"");
    }
    if (std::find(methods.begin(), methods.end(), *name) != methods.end()) {
      fail(item, "fit.methods lists \"" + *name + "\" twice");
    }
    methods.push_back(*name);
  }
  if (std::find(methods.begin(), methods.end(), fit::kMethodPaper) == methods.end()) {
    fail(t, "fit.methods must include \"paper\": global-ode starts from its estimates");
  }
  return methods;
}

void read_fit(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "fit");
  if (!t) return;
  TableReader r(*t, "fit.", kFitKeys);
  c.fit.data_file = r.path("data", "");
  c.fit.synth_recipe_file = r.path("synth_recipe", "");
  fit::FitOptions& o = c.fit.options;
  o.methods = read_fit_methods(r, *t, o.methods);
  o.exclude_masses_kg = r.numbers("exclude_masses_kg", o.exclude_masses_kg);
  for (double m : o.exclude_masses_kg) {
    if (!(m > 0)) fail(*t->get("exclude_masses_kg"), "fit.exclude_masses_kg must hold masses > 0");
  }
  // 3: a line through 2 points has no residual, and so no uncertainty.
  o.right_points = static_cast<int>(r.integer("right_points", o.right_points, 3));
  o.left_points = static_cast<int>(r.integer("left_points", o.left_points, 3));
  o.monte_carlo_realisations =
      static_cast<int>(r.integer("monte_carlo_realisations", o.monte_carlo_realisations, 0));
  o.monte_carlo_seed = static_cast<std::uint64_t>(
      r.integer("monte_carlo_seed", static_cast<long long>(o.monte_carlo_seed), 0,
                std::numeric_limits<long long>::max()));
  r.finish();
}

void read_uncertainty(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "uncertainty");
  if (!t) return;
  TableReader r(*t, "uncertainty.", kUncertaintyKeys);
  UncertaintyConfig& u = c.uncertainty;
  u.enabled = r.boolean("enabled", true);
  u.samples = static_cast<int>(r.integer("samples", u.samples, 1, 100000));
  u.source = r.choice("source", u.source, {"covariance", "monte-carlo"});
  u.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long long>(u.seed), 0,
                                                std::numeric_limits<std::int64_t>::max()));
  u.points = static_cast<int>(r.integer("points", u.points, 2, 1000));
  u.points_given = t->get("points") != nullptr;
  r.finish();
}

void read_mixed_traffic(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "mixed_traffic");
  if (!t) return;
  TableReader r(*t, "mixed_traffic.", kMixedTrafficKeys);
  MixedTrafficConfig& m = c.mixed_traffic;
  m.enabled = r.boolean("enabled", true);
  m.name = r.string("name", m.name);
  if (!valid_case_name(m.name)) {
    fail(*t->get("name"),
         "mixed_traffic.name \"" + m.name + "\" must be 1-64 letters, digits, '_', '-' or '.'");
  }
  m.heavy.mass_kg = r.positive("mass_kg", m.heavy.mass_kg);
  m.heavy.speed_m_s = r.positive("speed_m_s", m.heavy.speed_m_s);
  m.heavy.contact_area_m2 = r.positive("contact_area_m2", m.heavy.contact_area_m2);
  m.heavy.omega0_rad_s = r.positive("omega0_rad_s", m.heavy.omega0_rad_s);
  m.damping_kg_s = r.positive("damping_kg_s", m.damping_kg_s);
  if (t->get("shares")) {
    const toml::node& node = *t->get("shares");
    m.shares = r.numbers("shares", {});
    if (m.shares.empty()) fail(node, "mixed_traffic.shares needs at least one share");
    for (std::size_t i = 0; i < m.shares.size(); ++i) {
      const double s = m.shares[i];
      if (!(s >= 0 && s < 1) || (i > 0 && !(s > m.shares[i - 1]))) {
        fail(node, "mixed_traffic.shares must be in [0, 1) and increasing (got " +
                       format_number(s) + " at position " + std::to_string(i + 1) + ")");
      }
    }
  }
  r.finish();
}

// A positive number no larger than `limit`, or the fallback when absent.
double positive_at_most(TableReader& r, const toml::table& t, const std::string& key,
                        double fallback, double limit) {
  const double v = r.positive(key, fallback);
  if (v > limit) {
    fail(*t.get(key), r.name(key) + " must be at most " + format_number(limit) + " (got " +
                          format_number(v) + ")");
  }
  return v;
}

void read_traffic_clock(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "traffic");
  if (!t) return;
  TableReader r(*t, "traffic.", kTrafficClockKeys);
  TrafficClockConfig& k = c.traffic_clock;
  k.traffic.vehicles_per_day =
      positive_at_most(r, *t, "vehicles_per_day", k.traffic.vehicles_per_day, 1e6);
  k.traffic.axles_per_vehicle =
      static_cast<int>(r.integer("axles_per_vehicle", k.traffic.axles_per_vehicle, 1, 20));
  if (t->get("patch_length_m")) {
    k.traffic.patch_length_m = positive_at_most(r, *t, "patch_length_m", 0.2, 10);
  }
  k.trigger_depth_m = positive_at_most(r, *t, "trigger_depth_m", k.trigger_depth_m, 1);
  r.finish();
}

// [[vehicle]] by volumes: each class's share of the loading time from the volumes
// (sim::shares_from_volumes, with [traffic]'s axles and patch), and [traffic]
// vehicles_per_day their sum; a [traffic] vehicles_per_day that says otherwise is refused.
void derive_volume_shares(const toml::table& root, Config& c) {
  if (c.traffic.empty() || !c.traffic.front().vehicles_per_day) return;
  std::vector<sim::VehicleClass> classes;
  std::vector<double> volumes;
  double total = 0;
  for (const TrafficClass& k : c.traffic) {
    sim::VehicleClass v;
    v.vehicle = k.vehicle;
    classes.push_back(v);
    volumes.push_back(*k.vehicles_per_day);
    total += *k.vehicles_per_day;
  }
  const toml::node* vehicles = root.get("vehicle");
  if (total > 1e6) {
    fail(*vehicles, "the [[vehicle]] classes' vehicles_per_day sum to " + format_number(total) +
                        ", above the 1000000 a day [traffic] allows");
  }
  const toml::table* t = root.get("traffic") ? root.get("traffic")->as_table() : nullptr;
  const toml::node* given = t ? t->get("vehicles_per_day") : nullptr;
  if (user_set(given) &&
      std::fabs(c.traffic_clock.traffic.vehicles_per_day - total) > 1e-9 * total) {
    fail(*given,
         "traffic.vehicles_per_day = " + format_number(c.traffic_clock.traffic.vehicles_per_day) +
             " contradicts the [[vehicle]] classes' own vehicles_per_day, which sum to " +
             format_number(total) + ": give one");
  }
  c.traffic_clock.traffic.vehicles_per_day = total;
  const std::vector<double> shares =
      sim::shares_from_volumes(c.traffic_clock.traffic, classes, volumes);
  for (std::size_t i = 0; i < c.traffic.size(); ++i) c.traffic[i].share = shares[i];
}

void read_wavelength_selection(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "wavelength_selection");
  if (!t) return;
  TableReader r(*t, "wavelength_selection.", kWavelengthKeys);
  WavelengthSelectionConfig& w = c.wavelength_selection;
  w.enabled = r.boolean("enabled", w.enabled);
  w.length_m = r.positive("length_m", w.length_m);
  w.iso_class = r.choice("iso_class", w.iso_class, {"A", "B", "C", "D", "E", "F", "G", "H"});
  w.n_min_cycles_per_m = r.non_negative("n_min_cycles_per_m", w.n_min_cycles_per_m);
  w.n_max_cycles_per_m = r.positive("n_max_cycles_per_m", w.n_max_cycles_per_m);
  w.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long long>(w.seed), 0,
                                                std::numeric_limits<std::int64_t>::max()));
  w.snapshots = static_cast<int>(r.integer("snapshots", w.snapshots, 2, 1000));
  if (t->get("speeds_m_s")) {
    const toml::node& node = *t->get("speeds_m_s");
    w.speeds_m_s = r.numbers("speeds_m_s", {});
    if (w.speeds_m_s.empty())
      fail(node, "wavelength_selection.speeds_m_s needs at least one speed");
    for (std::size_t i = 0; i < w.speeds_m_s.size(); ++i) {
      if (!(w.speeds_m_s[i] > 0) || (i > 0 && !(w.speeds_m_s[i] > w.speeds_m_s[i - 1]))) {
        fail(node, "wavelength_selection.speeds_m_s must be positive and increasing (got " +
                       format_number(w.speeds_m_s[i]) + " m/s at position " +
                       std::to_string(i + 1) + ")");
      }
    }
  }
  const toml::node& band = t->get("n_max_cycles_per_m")   ? *t->get("n_max_cycles_per_m")
                           : t->get("n_min_cycles_per_m") ? *t->get("n_min_cycles_per_m")
                                                          : static_cast<const toml::node&>(*t);
  if (!(w.n_min_cycles_per_m < w.n_max_cycles_per_m)) {
    fail(band, "wavelength_selection.n_min_cycles_per_m = " + format_number(w.n_min_cycles_per_m) +
                   " must be below n_max_cycles_per_m = " + format_number(w.n_max_cycles_per_m));
  }
  sim::Road road;  // the road the report will run, for the one band check
  road.initial = sim::RoadInitial::kRandom;
  road.length_m = w.length_m;
  road.n_min_cycles_per_m = w.n_min_cycles_per_m;
  road.n_max_cycles_per_m = w.n_max_cycles_per_m;
  const std::string why = sim::band_refusal(road);
  if (!why.empty()) fail(band, "wavelength_selection: " + why);
  r.finish();
}

void read_profiles(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "profiles");
  if (!t) return;
  TableReader r(*t, "profiles.", kProfilesKeys);
  ProfilesConfig& p = c.profiles;
  const toml::node* files = r.get("files");
  if (!files || !files->is_array()) {
    fail(files ? *files : static_cast<const toml::node&>(*t),
         "profiles.files must be an array of profile files");
  }
  for (const toml::node& item : *files->as_array()) {
    auto v = item.value_exact<std::string>();
    if (!v || v->empty()) fail(item, "profiles.files must hold file names");
    fs::path path(*v);
    if (path.is_relative() && item.source().path && item.source().path->rfind("--set ", 0) != 0) {
      path = fs::path(*item.source().path).parent_path() / path;
    }
    p.files.push_back(fs::absolute(path).lexically_normal().string());
  }
  p.speeds_m_s = r.numbers("speeds_m_s", {});
  if (p.speeds_m_s.size() != p.files.size()) {
    fail(t->get("speeds_m_s") ? *t->get("speeds_m_s") : *files,
         "profiles.speeds_m_s needs one speed per file (" + std::to_string(p.files.size()) +
             " files, " + std::to_string(p.speeds_m_s.size()) + " speeds)");
  }
  for (double v : p.speeds_m_s) {
    if (!(v > 0))
      fail(*t->get("speeds_m_s"), "profiles.speeds_m_s must be > 0 (got " + format_number(v) + ")");
  }
  p.x_unit = r.choice("x_unit", p.x_unit, {"m", "mm"});
  p.z_unit = r.choice("z_unit", p.z_unit, {"m", "mm"});
  p.periodic = r.boolean("periodic", p.periodic);
  p.resample = r.boolean("resample", p.resample);
  r.finish();
}

void read_render(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "render");
  if (!t) return;
  TableReader r(*t, "render.", kRenderKeys);
  c.render.backend = r.choice("backend", c.render.backend, {"auto", "osmesa", "egl"});
  r.finish();
}

// Not in the built-in defaults (the paper's rule when absent), so that a configuration
// without a [phase] table keeps its SHA-256.
void read_phase(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "phase");
  if (!t) return;
  TableReader r(*t, "phase.", kPhaseKeys);
  const std::string rule = r.choice("rule", "paper", {"paper", "after_first_minute"});
  c.solver.phase_rule = sim::phase_rule(*sim::parse_phase_start(rule));
  r.finish();
}

// Later tables win key by key; [[case]] lists and [sweep] are replaced whole, since a
// file that lists its cases or its axes means those and no others. Nodes are moved, not
// copied: a copy in toml++ forgets its source position, and errors must name the line.
void merge(toml::table& into, toml::table&& from) {
  for (auto&& [key, node] : from) {
    const std::string k(key.str());
    toml::node* existing = into.get(k);
    if (existing && existing->is_table() && node.is_table() && k != "sweep") {
      merge(*existing->as_table(), std::move(*node.as_table()));
    } else {
      into.insert_or_assign(k, std::move(node));
    }
  }
}

// toml++ says a number out of range "could not be interpreted" or "is not representable":
// said in the units a user thinks in.
std::string toml_error_text(const toml::parse_error& e) {
  std::string text(e.description());
  if (text.find("floating-point") != std::string::npos)
    text += " (a number's magnitude must lie below about 1.8e308, what a double holds)";
  else if (text.find("not representable in 64 bits") != std::string::npos)
    text += " (an integer must lie within +-9223372036854775807)";
  return text;
}

// Whether toml++ refused a number for its size (toml_error_text), not for its form.
bool out_of_range(const toml::parse_error& e) {
  const std::string text(e.description());
  return text.find("not representable in 64 bits") != std::string::npos ||
         (text.find("floating-point") != std::string::npos &&
          text.find("could not be interpreted") != std::string::npos);
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(e.source()) + toml_error_text(e));
  }
}

// Whether `value` is written as a TOML number (that toml++ may still refuse as out of range):
// then it is not taken for a bare-word string.
bool looks_like_number(const std::string& value) {
  static const std::regex number(R"([+-]?[0-9][0-9_]*(\.[0-9_]+)?([eE][+-]?[0-9_]+)?)");
  return std::regex_match(value, number);
}

// Through the program's one input reader (size limit, errno text); its InputError is a
// ConfigError here, as every other fault of a configuration file.
std::string read_text(const std::string& path, const std::string& what) {
  try {
    return core::read_input_file(path, core::kTomlLimitBytes, what);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  }
}

// A word that is no TOML value but plainly means itself (quasi-static, height, a path):
// taken as a string, as git -c and Hydra do. Whitespace, quotes, brackets, braces, '#' and
// '=' keep their TOML meaning, so that a mistyped array or table is still an error.
bool bare_word(const std::string& value) {
  if (value.empty()) return false;
  return std::none_of(value.begin(), value.end(), [](unsigned char ch) {
    return ch <= ' ' || ch == 0x7f || std::strchr("\"'[]{}#=,", ch) != nullptr;
  });
}

// VALUE of a --set as a table with one key, `value`: a TOML value, or a bare word taken as
// a string (parsed quoted, so that its node, like any other, knows the --set it came from).
toml::table parse_override_value(const std::string& value, const std::string& origin) {
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value, origin);
  } catch (const toml::parse_error& e) {
    if (looks_like_number(value)) {
      throw ConfigError(origin + ": VALUE " + value + " is out of range: " + toml_error_text(e));
    }
    if (out_of_range(e))
      throw ConfigError(origin + ": VALUE is out of range: " + toml_error_text(e));
    if (!bare_word(value)) {
      throw ConfigError(origin + ": VALUE is not a TOML value (" + std::string(e.description()) +
                        "; a string with spaces or quotes needs TOML quotes, e.g. "
                        "--set 'fit.data=\"my data.csv\"')");
    }
    try {
      parsed = toml::parse("value = \"" + value + "\"", origin);
    } catch (const toml::parse_error& quoted) {
      // Not even a string: invalid UTF-8, say (found by fuzzing).
      throw ConfigError(origin + ": VALUE is not a TOML value (" +
                        std::string(quoted.description()) + ")");
    }
  }
  // "64\nbogus = 1" would parse as two keys, and only `value` would be read.
  if (parsed.size() != 1) throw ConfigError(origin + ": VALUE must be a single TOML value");
  return parsed;
}

// Applies KEY=VALUE, VALUE a TOML value. A segment that is a number indexes an array
// ("case.0.damping_kg_s"); a segment naming a [[case]] selects it ("case.fig9.damping_kg_s").
void apply_override(toml::table& root, const std::string& assignment) {
  const std::string origin = "--set " + assignment;
  if (std::any_of(assignment.begin(), assignment.end(),
                  [](unsigned char ch) { return ch < ' ' || ch == 0x7f; })) {
    // A newline would let one --set carry several keys, of which only the first is read.
    throw ConfigError(origin + ": KEY=VALUE must not contain a newline or control character");
  }
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(origin + ": expected KEY=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed = parse_override_value(value, origin);
  toml::node* parsed_value = parsed.get("value");
  std::vector<std::string> parts;
  std::stringstream ks(key);
  for (std::string part; std::getline(ks, part, '.');) {
    if (part.empty()) throw ConfigError(origin + ": empty segment in KEY");
    parts.push_back(part);
  }
  toml::node* here = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (toml::table* t = here->as_table()) {
      if (!t->get(part)) {
        if (i == 0 && std::find(kTopKeys.begin(), kTopKeys.end(), part) == kTopKeys.end()) {
          throw ConfigError(origin + ": unknown key '" + part + "' (did you mean '" +
                            nearest(part, kTopKeys) + "'?)");
        }
        t->insert(part, toml::table{});
      }
      here = t->get(part);
    } else if (toml::array* a = here->as_array()) {
      toml::node* next = nullptr;
      if (std::all_of(part.begin(), part.end(),
                      [](unsigned char ch) { return std::isdigit(ch); })) {
        // Longer than 9 digits is past any real array, and std::stoul would throw
        // out_of_range (not a ConfigError) on 20 digits.
        const std::size_t index = part.size() <= 9 ? std::stoul(part) : a->size();
        if (index < a->size()) next = a->get(index);
      } else {
        for (toml::node& item : *a) {
          if (item.is_table() && item.as_table()->get("name") &&
              item.as_table()->get("name")->value_or(std::string()) == part) {
            next = &item;
          }
        }
      }
      if (!next) throw ConfigError(origin + ": no entry '" + part + "' in '" + parts[i - 1] + "'");
      here = next;
    } else {
      throw ConfigError(origin + ": '" + part + "' is not a table");
    }
  }
  toml::table* target = here->as_table();
  if (!target) throw ConfigError(origin + ": '" + parts[parts.size() - 2] + "' is not a table");
  // A table replaced by a number would only be noticed by the next --set into it, which
  // would then be blamed: refuse here, at the override that does it.
  const toml::node* existing = target->get(parts.back());
  const bool top_table = parts.size() == 1 && parts.back() != "case";
  // [vehicle] may become mixed traffic: vehicle=[{...}, {...}], an array of tables.
  const bool traffic =
      parts.size() == 1 && parts.back() == "vehicle" && parsed_value->is_array_of_tables();
  if (!traffic && ((existing && existing->is_table() && !parsed_value->is_table()) ||
                   (top_table && !parsed_value->is_table()))) {
    throw ConfigError(origin + ": '" + key + "' is a table; set one of its keys (" + key +
                      ".KEY=VALUE) or give a table ({KEY = VALUE, ...})");
  }
  target->insert_or_assign(parts.back(), std::move(*parsed_value));
}

const std::vector<std::string> kSynthKeys = {"masses_kg",
                                             "times_s",
                                             "specimen_diameter_m",
                                             "specimen_height_m",
                                             "smooth_min_width_log10c",
                                             "pressure_scale_Pa",
                                             "alpha_per_mm",
                                             "beta_per_mm",
                                             "gamma_a",
                                             "gamma_b",
                                             "noise_sigma_mm",
                                             "resolution_mm",
                                             "seed",
                                             "ode_rtol",
                                             "soil"};

fit::QuadraticHighFirst quadratic(TableReader& r, const toml::table& t, const std::string& key,
                                  const fit::QuadraticHighFirst& fallback) {
  const std::vector<double> v = r.numbers(key, {fallback.begin(), fallback.end()});
  if (v.size() != 3)
    fail(*t.get(key), r.name(key) + " must hold 3 coefficients, highest power first");
  return {v[0], v[1], v[2]};
}

std::vector<double> increasing_positive(TableReader& r, const toml::table& t,
                                        const std::string& key,
                                        const std::vector<double>& fallback) {
  const std::vector<double> v = r.numbers(key, fallback);
  if (v.empty()) fail(*t.get(key), r.name(key) + " must not be empty");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0) || (i > 0 && !(v[i] > v[i - 1]))) {
      fail(*t.get(key), r.name(key) + " must be positive and increasing");
    }
  }
  return v;
}

void read_stripes(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "stripes");
  if (!t) return;
  TableReader r(*t, "stripes.", kStripesKeys);
  StripesConfig& s = c.stripes;
  s.enabled = r.boolean("enabled", true);
  s.speeds_m_s = increasing_positive(r, *t, "speeds_m_s", s.speeds_m_s);
  s.omega0s_rad_s = increasing_positive(r, *t, "omega0s_rad_s", s.omega0s_rad_s);
  s.dampings_kg_s = increasing_positive(r, *t, "dampings_kg_s", s.dampings_kg_s);
  s.step = r.positive("step", s.step);
  if (!(s.step >= 0.001 && s.step <= 0.5))
    fail(*t->get("step"),
         "stripes.step must be in [0.001, 0.5] (got " + format_number(s.step) + ")");
  s.harmonics = static_cast<int>(r.integer("harmonics", s.harmonics, 1, 10));
  r.finish();
}

void read_sensitivity(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "sensitivity");
  if (!t) return;
  TableReader r(*t, "sensitivity.", kSensitivityKeys);
  SensitivityConfig& s = c.sensitivity;
  s.enabled = r.boolean("enabled", true);
  s.amplitudes_m = increasing_positive(r, *t, "amplitudes_m", s.amplitudes_m);
  s.durations_s = increasing_positive(r, *t, "durations_s", s.durations_s);
  r.finish();
}

void read_onset(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "onset");
  if (!t) return;
  TableReader r(*t, "onset.", kOnsetKeys);
  OnsetConfig& o = c.onset;
  o.enabled = r.boolean("enabled", true);
  o.wavelength_m = r.positive("wavelength_m", o.wavelength_m);
  if (!(o.wavelength_m >= 0.01 && o.wavelength_m <= 100))
    fail(*t->get("wavelength_m"),
         "onset.wavelength_m must be in [0.01, 100] m (got " + format_number(o.wavelength_m) + ")");
  o.speed_from_m_s = r.positive("speed_from_m_s", o.speed_from_m_s);
  o.speed_to_m_s = r.positive("speed_to_m_s", o.speed_to_m_s);
  // The key a refusal of two keys points at: the first of them the table holds (one does).
  const auto either = [t](const char* a, const char* b) -> const toml::node& {
    return t->get(a) ? *t->get(a) : *t->get(b);
  };
  if (!(o.speed_to_m_s > o.speed_from_m_s)) {
    fail(either("speed_to_m_s", "speed_from_m_s"),
         "onset.speed_to_m_s must be above onset.speed_from_m_s (got " +
             format_number(o.speed_from_m_s) + " to " + format_number(o.speed_to_m_s) + " m/s)");
  }
  if (!(o.speed_to_m_s <= 100))
    fail(*t->get("speed_to_m_s"),
         "onset.speed_to_m_s must be at most 100 m/s (got " + format_number(o.speed_to_m_s) + ")");
  o.speeds = static_cast<int>(r.integer("speeds", o.speeds, 2, 1024));
  o.dampings = static_cast<int>(r.integer("dampings", o.dampings, 1, 1024));
  o.refined_rows = static_cast<int>(r.integer("refined_rows", o.refined_rows, 0, 1024));
  if (o.refined_rows > o.dampings)
    fail(either("refined_rows", "dampings"),
         "onset.refined_rows must be at most onset.dampings (got " +
             std::to_string(o.refined_rows) + " of " + std::to_string(o.dampings) + ")");
  o.damping_ratio = r.positive("damping_ratio", o.damping_ratio);
  if (!(o.damping_ratio <= 10))
    fail(*t->get("damping_ratio"),
         "onset.damping_ratio must be in (0, 10] (got " + format_number(o.damping_ratio) + ")");
  r.finish();
}

}  // namespace

fit::SynthRecipe load_synth_recipe(const std::string& path) {
  fit::SynthRecipe recipe;
  if (path.empty()) return recipe;
  const toml::table root = parse_toml(read_text(path, "the recipe file"), path);
  static const std::vector<std::string> top = {"synth"};
  TableReader outer(root, "", top);
  const toml::node* node = outer.get("synth");
  outer.finish();
  if (!node) return recipe;
  if (!node->is_table()) fail(*node, "'synth' must be a table");
  const toml::table& t = *node->as_table();
  TableReader r(t, "synth.", kSynthKeys);
  // The old name, for which the nearest valid key would be times_s.
  if (const toml::node* old = t.get("smooth_min_s")) {
    fail(*old,
         "synth.smooth_min_s is now synth.smooth_min_width_log10c (a width in log10 c, "
         "not a time)");
  }
  recipe.masses_kg = increasing_positive(r, t, "masses_kg", recipe.masses_kg);
  recipe.times_s = increasing_positive(r, t, "times_s", recipe.times_s);
  recipe.specimen_diameter_m = r.positive("specimen_diameter_m", recipe.specimen_diameter_m);
  recipe.specimen_height_m = r.positive("specimen_height_m", recipe.specimen_height_m);
  recipe.smooth_min_width_log10c =
      r.positive("smooth_min_width_log10c", recipe.smooth_min_width_log10c);
  recipe.pressure_scale_Pa = r.positive("pressure_scale_Pa", recipe.pressure_scale_Pa);
  recipe.alpha_per_mm = quadratic(r, t, "alpha_per_mm", recipe.alpha_per_mm);
  recipe.beta_per_mm = quadratic(r, t, "beta_per_mm", recipe.beta_per_mm);
  recipe.gamma_a = quadratic(r, t, "gamma_a", recipe.gamma_a);
  recipe.gamma_b = quadratic(r, t, "gamma_b", recipe.gamma_b);
  recipe.noise_sigma_mm = r.non_negative("noise_sigma_mm", recipe.noise_sigma_mm);
  recipe.resolution_mm = r.positive("resolution_mm", recipe.resolution_mm);
  recipe.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long long>(recipe.seed), 0,
                                                     std::numeric_limits<long long>::max()));
  recipe.ode_rtol = r.positive("ode_rtol", recipe.ode_rtol);
  recipe.soil = r.string("soil", recipe.soil);
  r.finish();
  return recipe;
}

const sim::Case* Config::find_case(const std::string& name) const {
  for (const auto& c : cases) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::optional<sim::Method> parse_method(const std::string& name) {
  if (name == "maccormack") return sim::Method::kMacCormack;
  if (name == "heun-central") return sim::Method::kHeunCentral;
  if (name == "quasi-static") return sim::Method::kQuasiStatic;
  if (name == "characteristics") return sim::Method::kCharacteristics;
  return std::nullopt;
}

const std::vector<std::string>& valid_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    auto add = [&](const std::string& section, const std::vector<std::string>& names) {
      for (const auto& n : names) out.push_back(section + "." + n);
    };
    add("vehicle", kVehicleClassKeys);
    out.push_back("vehicle.contact");  // the one [vehicle]'s, not a [[vehicle]] class's
    for (const auto& k : kSpeedDistributionKeys) out.push_back("vehicle.speed_m_s." + k);
    add("road", kRoadKeys);
    add("softness", kSoftnessKeys);
    add("solver", kSolverKeys);
    add("case", kCaseKeys);
    add("sweep", sweep_keys());
    add("fit", kFitKeys);
    add("render", kRenderKeys);
    add("phase", kPhaseKeys);
    add("wavelength_selection", kWavelengthKeys);
    add("profiles", kProfilesKeys);
    add("uncertainty", kUncertaintyKeys);
    add("mixed_traffic", kMixedTrafficKeys);
    add("traffic", kTrafficClockKeys);
    add("stripes", kStripesKeys);
    add("sensitivity", kSensitivityKeys);
    add("onset", kOnsetKeys);
    return out;
  }();
  return keys;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(kDefaultToml, kDefaultsName);
  Config c;
  if (!path.empty()) {
    c.source_file = path;
    c.source_text = read_text(path, "the configuration file");
    toml::table file = parse_toml(c.source_text, path);
    for (const auto& [key, node] : file) {
      const std::string k(key.str());
      if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end()) {
        fail(node, "unknown key '" + k + "' (did you mean '" + nearest(k, kTopKeys) + "'?)");
      }
    }
    merge(root, std::move(file));
  }
  for (const auto& assignment : overrides) apply_override(root, assignment);
  c.overrides = overrides;

  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end()) {
      fail(node, "unknown key '" + k + "' (did you mean '" + nearest(k, kTopKeys) + "'?)");
    }
  }
  read_vehicle(root, c);
  // Before anything that reads the shares (the sweep's share axes): volumes set them.
  read_traffic_clock(root, c);
  derive_volume_shares(root, c);
  read_road(root, c);
  read_softness(root, c);
  read_solver(root, c);
  check_traffic_against_solver(root, c);
  check_contact_against_solver(root, c);
  check_traffic_against_softness(root, c);
  read_cases(root, c);
  read_sweep(root, c);
  check_road_against_cases(root, c);
  read_fit(root, c);
  read_render(root, c);
  read_phase(root, c);
  read_wavelength_selection(root, c);
  read_profiles(root, c);
  read_uncertainty(root, c);
  read_mixed_traffic(root, c);
  read_stripes(root, c);
  read_sensitivity(root, c);
  read_onset(root, c);

  std::ostringstream effective;
  effective << root;
  c.effective_toml = effective.str();
  c.sha256 = core::sha256_hex(c.effective_toml);
  return c;
}

}  // namespace washboard::app
