// Private to config/: what every section's reader shares. The TableReader (one table read
// key by key, the rest refused), the refusals' FILE:LINE prefix, the key lists of each
// section (valid_keys() lists them all) and the small helpers the sections' files use.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "config/config.h"
#include "sim/solver.h"
#include "sim/sweep_parameters.h"

namespace washboard::app::detail {
namespace fs = std::filesystem;

inline const char* const kDefaultsName = "<built-in defaults>";

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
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

inline std::string nearest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) best_distance = d, best = candidate;
  }
  return best;
}

// "FILE:LINE: " for a node, or "--set KEY=VALUE: " for an override.
inline std::string where(const toml::source_region& region) {
  if (!region.path) return kDefaultsName + std::string(": ");
  const std::string& path = *region.path;
  if (path.rfind("--set ", 0) == 0) return path + ": ";
  return path + ":" + std::to_string(region.begin.line) + ": ";
}

[[noreturn]] inline void fail(const toml::node& node, const std::string& message) {
  throw ConfigError(where(node.source()) + message);
}

inline std::string format_number(double value) {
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

inline const toml::table* section(const toml::table& root, const std::string& key) {
  const toml::node* node = root.get(key);
  if (!node) return nullptr;
  if (!node->is_table()) fail(*node, "'" + key + "' must be a table");
  return node->as_table();
}

inline const std::vector<std::string> kTopKeys = {"vehicle",  "road",        "softness",
                                                  "solver",   "case",        "sweep",
                                                  "fit",      "render",      "wavelength_selection",
                                                  "profiles", "uncertainty", "mixed_traffic",
                                                  "stripes",  "sensitivity", "traffic",
                                                  "phase",    "onset",       "contact"};
inline const std::vector<std::string> kStripesKeys = {
    "enabled", "speeds_m_s", "omega0s_rad_s", "dampings_kg_s", "step", "harmonics"};
inline const std::vector<std::string> kSensitivityKeys = {"enabled", "amplitudes_m", "durations_s"};
inline const std::vector<std::string> kOnsetKeys = {
    "enabled", "wavelength_m", "speed_from_m_s", "speed_to_m_s",
    "speeds",  "dampings",     "refined_rows",   "damping_ratio"};
inline const std::vector<std::string> kContactKeys = {"enabled", "wavelength_m", "duration_s",
                                                      "cells",   "outputs",      "dampings"};
inline const std::vector<std::string> kPhaseKeys = {"rule"};
inline const std::vector<std::string> kMixedTrafficKeys = {
    "enabled",         "name",         "mass_kg",      "speed_m_s",
    "contact_area_m2", "omega0_rad_s", "damping_kg_s", "shares"};
inline const std::vector<std::string> kUncertaintyKeys = {"enabled", "samples", "source", "seed",
                                                          "points"};
inline const std::vector<std::string> kProfilesKeys = {"files",  "speeds_m_s", "x_unit",
                                                       "z_unit", "periodic",   "resample"};
inline const std::vector<std::string> kRenderKeys = {"backend"};
inline const std::vector<std::string> kTrafficClockKeys = {"vehicles_per_day", "axles_per_vehicle",
                                                           "patch_length_m", "trigger_depth_m"};
inline const std::vector<std::string> kWavelengthKeys = {
    "enabled", "length_m",   "iso_class", "n_min_cycles_per_m", "n_max_cycles_per_m",
    "seed",    "speeds_m_s", "snapshots"};
inline const std::vector<std::string> kVehicleKeys = {"mass_kg", "speed_m_s", "contact_area_m2",
                                                      "omega0_rad_s", "contact"};
// A [[vehicle]] class's: the vehicle's, and its own damping (else the case's) and share.
// Its volume instead of its share: vehicles_per_day (docs/model.md §2.10).
inline const std::vector<std::string> kVehicleClassKeys = {
    "name",         "mass_kg",      "speed_m_s", "contact_area_m2",
    "omega0_rad_s", "damping_kg_s", "share",     "vehicles_per_day"};
inline const std::vector<std::string> kSpeedDistributionKeys = {"mean", "sd", "classes"};
inline const std::vector<std::string> kRoadKeys = {"initial_amplitude_m",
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
inline const std::vector<std::string> kRandomRoadKeys = {"seed", "iso_class", "gd_n0_m3",
                                                         "waviness", "rms_m"};
inline const std::vector<std::string> kFileRoadKeys = {
    "profile_file", "profile_x_unit", "profile_z_unit", "profile_periodic", "profile_resample"};
inline const std::vector<std::string> kBandKeys = {"n_min_cycles_per_m", "n_max_cycles_per_m"};
inline const std::vector<std::string> kSoftnessKeys = {
    "source", "alpha_per_mm", "beta_per_mm", "gamma_a", "gamma_b", "fit_file", "fit_method"};
inline const std::vector<std::string> kSolverKeys = {
    "method", "grid", "cells", "resonance_cells", "courant", "duration_s", "outputs", "rtol"};
inline const std::vector<std::string> kCaseKeys = {"name", "wavelength_m", "damping_kg_s",
                                                   "snapshots_s"};
inline const std::vector<std::string> kFitKeys = {"data",
                                                  "synth_recipe",
                                                  "methods",
                                                  "exclude_masses_kg",
                                                  "right_points",
                                                  "left_points",
                                                  "monte_carlo_realisations",
                                                  "monte_carlo_seed"};
inline const std::vector<std::string> kAxisKeys = {"from",    "to",     "count",
                                                   "spacing", "values", "class"};

inline std::vector<std::string> sweep_keys() {
  std::vector<std::string> keys{"method", "refine_every", "solver_check_points",
                                "solver_check_low_damping"};
  for (const auto& p : sim::sweep_parameters()) keys.push_back(p.name);
  return keys;
}

inline const std::vector<std::string> kMethodNames = {"maccormack", "heun-central", "quasi-static",
                                                      "characteristics"};

inline sim::Method method_of(const std::string& name) {
  return *parse_method(name);
}

}  // namespace washboard::app::detail
