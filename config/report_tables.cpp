// The tables of the report's stages: [fit], [uncertainty], [mixed_traffic], [traffic],
// [wavelength_selection], [profiles], [render], [phase], [stripes], [sensitivity], [onset],
// [contact].
#include "config/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <toml++/toml.h>

#include "profile/iso8608.h"
#include "profile/profile_data.h"
#include "sim/grid.h"
#include "sim/solver.h"
#include "sim/traffic.h"

#include "config/detail/sections.h"
#include "config/detail/table_reader.h"

namespace washboard::app {
using namespace detail;

namespace {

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

}  // namespace

namespace detail {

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

void read_contact(const toml::table& root, Config& c) {
  const toml::table* t = section(root, "contact");
  if (!t) return;
  TableReader r(*t, "contact.", kContactKeys);
  ContactConfig& o = c.contact;
  o.enabled = r.boolean("enabled", true);
  o.wavelength_m = r.positive("wavelength_m", o.wavelength_m);
  if (!(o.wavelength_m >= 0.01 && o.wavelength_m <= 100))
    fail(*t->get("wavelength_m"), "contact.wavelength_m must be in [0.01, 100] m (got " +
                                      format_number(o.wavelength_m) + ")");
  o.duration_s = r.positive("duration_s", o.duration_s);
  if (!(o.duration_s <= 3600))
    fail(*t->get("duration_s"),
         "contact.duration_s must be at most 3600 s (got " + format_number(o.duration_s) + ")");
  o.cells = static_cast<int>(r.integer("cells", o.cells, sim::kMinCells, 1024));
  o.outputs = static_cast<int>(r.integer("outputs", o.outputs, 2, 10000));
  o.dampings = static_cast<int>(r.integer("dampings", o.dampings, 0, 1024));
  r.finish();
}

}  // namespace detail

namespace detail {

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

}  // namespace detail

namespace detail {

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

}  // namespace detail

}  // namespace washboard::app
