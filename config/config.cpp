#include "config/config.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "core/input_file.h"
#include "core/sha256.h"
#include "fit/input_error.h"
#include "sim/solver.h"
#include "sim/traffic.h"

#include "config/detail/sections.h"
#include "config/detail/table_reader.h"

namespace washboard::app {
using namespace detail;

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

}  // namespace

namespace {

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

}  // namespace

namespace detail {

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

}  // namespace detail

namespace {

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(e.source()) + toml_error_text(e));
  }
}

}  // namespace

namespace {

// Through the program's one input reader (size limit, errno text); its InputError is a
// ConfigError here, as every other fault of a configuration file.
std::string read_text(const std::string& path, const std::string& what) {
  try {
    return core::read_input_file(path, core::kTomlLimitBytes, what);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace

namespace {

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
    add("contact", kContactKeys);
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
  read_contact(root, c);

  std::ostringstream effective;
  effective << root;
  c.effective_toml = effective.str();
  c.sha256 = core::sha256_hex(c.effective_toml);
  return c;
}

}  // namespace washboard::app
