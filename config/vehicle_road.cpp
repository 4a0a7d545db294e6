// The configuration's vehicle and road: [vehicle] / [[vehicle]] (the traffic's classes),
// [road] (sine, random, measured), [softness] and [solver], and their checks against each other.
#include "config/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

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

}  // namespace

namespace {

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

}  // namespace

namespace detail {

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

}  // namespace detail

namespace {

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

}  // namespace

namespace detail {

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

}  // namespace detail

namespace detail {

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

}  // namespace detail

namespace detail {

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

}  // namespace detail

}  // namespace washboard::app
