#include "pipeline/wavelength_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "config/softness.h"
#include "core/task_pool.h"
#include "pipeline/case_cache.h"
#include "profile/analysis.h"
#include "profile/iso8608.h"
#include "sim/linear_theory.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

std::string speed_name(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "roughness-v%04.1f", v);
  return text;
}

// A run of the rough road at speed v, in a configuration of its own (run_cached takes the
// vehicle and the road from it).
struct SpeedRun {
  Config config;
  report::WavelengthRun* out;
};

}  // namespace

std::vector<report::MeasuredProfile> measured_profiles(const Config& config) {
  const ProfilesConfig& p = config.profiles;
  if (!p.files.empty() && !config.wavelength_selection.enabled) {
    throw ConfigError(
        "[profiles] are set beside the report's wavelength selection, which "
        "wavelength_selection.enabled = false leaves out");
  }
  profile::ProfileReadOptions read;
  read.x_unit = profile::parse_length_unit(p.x_unit);
  read.z_unit = profile::parse_length_unit(p.z_unit);
  read.resample = p.resample;
  read.resample_hint = "profiles.resample = true interpolates onto an even grid";
  profile::AnalysisOptions analysis;
  analysis.periodic = p.periodic;
  std::vector<report::MeasuredProfile> out;
  for (std::size_t i = 0; i < p.files.size(); ++i) {
    const profile::ProfileAnalysis a =
        profile::analyse_profile(profile::read_profile(p.files[i], read), analysis);
    report::MeasuredProfile m;
    m.name = fs::path(p.files[i]).filename().string();
    m.speed_m_s = p.speeds_m_s[i];
    m.length_m = a.length_m;
    m.spacing_m = a.spacing_m;
    m.rms_m = a.rms_m;
    m.dominant_m = a.dominant.peak ? a.dominant.peak->wavelength_m : std::nan("");
    m.reason = a.dominant.reason;
    m.band_min_m = a.band_min_m;
    m.band_max_m = a.band_max_m;
    if (a.iso.class_index) m.iso_class = profile::iso_class_letter(*a.iso.class_index);
    out.push_back(std::move(m));
  }
  return out;
}

void stage_wavelength_selection(report::Facts& data, const Config& config,
                                const core::FileCache& cache, int jobs,
                                std::vector<report::MeasuredProfile> measured) {
  const WavelengthSelectionConfig& design = config.wavelength_selection;
  if (!design.enabled) return;
  report::WavelengthSelection& w = data.wavelength;
  w.measured = std::move(measured);
  w.road = config.road;
  w.road.initial = sim::RoadInitial::kRandom;
  w.road.length_m = design.length_m;
  w.road.roughness = {};
  w.road.roughness.gd_n0_m3 = profile::iso_class_centre_m3(design.iso_class[0] - 'A');
  w.road.roughness.seed = design.seed;
  w.road.n_min_cycles_per_m = design.n_min_cycles_per_m;
  w.road.n_max_cycles_per_m = design.n_max_cycles_per_m;
  w.iso_class = design.iso_class;

  const sim::SoftnessLaw law = vehicle_softness(config);
  sim::SolverOptions solver = config.solver;
  solver.method = sim::Method::kQuasiStatic;
  const double damping = config.cases.front().damping_kg_s;
  const auto make = [&](double v, std::vector<double> snapshots) {
    sim::Vehicle vehicle = config.vehicle;
    vehicle.speed_m_s = v;
    report::WavelengthRun r;
    r.speed_m_s = v;
    r.lambda_star_m = sim::fastest_growing_wavelength_m(vehicle, damping);
    r.run = {
        speed_name(v), "vehicle law", law, solver, {speed_name(v), 0.0, damping, snapshots}, {},
        false};
    return r;
  };
  std::vector<double> times;
  for (int k = 0; k < design.snapshots; ++k)
    times.push_back(config.solver.duration_s * k / (design.snapshots - 1));
  w.at_speed = make(config.vehicle.speed_m_s, times);
  // The configured speeds and each measured profile's, in order, each once.
  std::vector<double> speeds = design.speeds_m_s;
  for (const report::MeasuredProfile& m : w.measured) speeds.push_back(m.speed_m_s);
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
  for (double v : speeds) w.speeds.push_back(make(v, {}));

  // A speed of the list that is the configured one is that run, without its snapshots.
  std::vector<SpeedRun> runs;
  runs.push_back({config, &w.at_speed});
  for (report::WavelengthRun& r : w.speeds)
    if (r.speed_m_s != w.at_speed.speed_m_s) runs.push_back({config, &r});
  for (SpeedRun& r : runs) {
    r.config.road = w.road;
    r.config.vehicle.speed_m_s = r.out->speed_m_s;
  }
  std::vector<std::function<void()>> tasks;
  for (SpeedRun& r : runs)
    tasks.push_back([&r, &cache] { run_recorded(r.out->run, r.config, cache); });
  core::run_parallel(tasks, jobs);
  for (report::WavelengthRun& r : w.speeds) {
    if (r.speed_m_s != w.at_speed.speed_m_s) continue;
    r.run.outcome = w.at_speed.run.outcome;
    r.run.result = w.at_speed.run.result;
    r.run.result.snapshots.clear();
  }
  w.ran = true;
}

}  // namespace washboard::app
