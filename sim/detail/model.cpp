#include "sim/detail/model.h"

#include <algorithm>
#include <cassert>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/physical_constants.h"
#include "law/softness_law.h"
#include "profile/spectrum.h"
#include "sim/grid.h"
#include "sim/road_profile.h"

namespace washboard::sim::detail {

namespace {

// H0 on the model's grid, and the band its spectrum's peak is looked for in.
void initial_profile(const Road& road, Model& m) {
  const double cell_m = m.road_length_m / m.cells;
  if (road.initial == RoadInitial::kSine) {
    const int per_wave = m.plan.cells_per_wavelength;
    const double h0 = road.initial_amplitude_m / m.height_unit_m;
    m.H0.resize(m.cells);
    for (int j = 0; j < m.cells; ++j) {
      // The one-wavelength run's value of this cell, exactly: the road repeats it.
      m.H0[j] = h0 * std::sin(2.0 * std::numbers::pi * (j % per_wave) / per_wave);
    }
    m.keep_spectra = m.plan.keep_spectra;
    m.band_min_m = 4 * cell_m;
    m.band_max_m = 0.5 * m.road_length_m;
    return;
  }
  m.H0 = road_heights(road_modes(road), m.cells);
  for (double& h : m.H0) h /= m.height_unit_m;
  m.keep_spectra = m.plan.keep_spectra;
  m.band_min_m = 1.0 / road.n_max_cycles_per_m;
  const double longest = road.n_min_cycles_per_m > 0 ? 1.0 / road.n_min_cycles_per_m : HUGE_VAL;
  m.band_max_m = std::min(longest, 0.5 * m.road_length_m);
}

// mu(a) of `law` for a vehicle of mass M and area S in units whose time is 1 / w0_ref and
// whose height is unit_mm millimetres; ln_share (0 for one vehicle) folds the share in.
Softness softness_in_units(const SoftnessLaw& law, const Vehicle& vehicle, double w0_ref,
                           double unit_mm, double ln_share) {
  // ln mu = ln10 * log10 c + ln(M w0 / S), log10 c linear in dH [mm] = a * height_unit_mm.
  const double ln10 = std::numbers::ln10;
  const double ln_scale = std::log(vehicle.mass_kg * w0_ref / vehicle.contact_area_m2) + ln_share;
  Softness soft;
  soft.slope_a = ln10 * law.alpha_per_mm * unit_mm;
  soft.offset_a = ln10 * law.gamma_a + ln_scale;
  soft.slope_b = ln10 * law.beta_per_mm * unit_mm;
  soft.offset_b = ln10 * law.gamma_b + ln_scale;
  // Parallel lines (e.g. constant softness, alpha = beta = 0) never cross: the primary
  // line then holds everywhere (a_cross = -inf).
  soft.a_cross = law.primary_above_mm() / unit_mm;
  return soft;
}

}  // namespace

Model make_model(const std::vector<VehicleClass>& traffic, const Road& road,
                 const SolverOptions& options, const Case& c) {
  // The configuration refuses what sim refuses; a library caller may not.
  if (const std::string why = invalid_reason(traffic, road, options, c); !why.empty()) {
    throw std::invalid_argument(why);
  }
  const Vehicle& vehicle = traffic.front().vehicle;
  Model m;
  m.plan = plan_run(traffic, road, options, c);
  const RunPlan& plan = m.plan;
  const double w0 = vehicle.omega0_rad_s;
  m.time_unit_s = plan.time_unit_s;
  m.length_unit_m = plan.length_unit_m;
  m.height_unit_m = plan.height_unit_m;
  m.cells = plan.cells;
  m.wavelength_m = c.wavelength_m;
  m.road_length_m = plan.road_length_m;
  m.length = plan.length;
  m.dx = plan.dx;
  m.dt_max = plan.dt_max;
  const double unit_mm = m.height_unit_m * 1e3;
  m.gamma = traffic.front().damping_kg_s / (2.0 * vehicle.mass_kg * w0);
  m.softness = softness_in_units(traffic.front().law, vehicle, w0, unit_mm, 0.0);
  m.unilateral = vehicle.contact == Contact::kUnilateral;
  if (traffic.size() > 1) {
    for (const VehicleClass& k : traffic) {
      const double ratio = k.vehicle.omega0_rad_s / w0;
      m.mixture.push_back({k.vehicle.speed_m_s / vehicle.speed_m_s, ratio * ratio,
                           k.damping_kg_s / (k.vehicle.mass_kg * w0),
                           softness_in_units(k.law, k.vehicle, w0, unit_mm, std::log(k.share))});
    }
  }

  initial_profile(road, m);
  if (road.softness_argument == SoftnessArgument::kSettlement) {
    m.softness_shift = m.H0;
  } else {
    m.softness_shift.assign(m.cells, 0.0);
  }
  return m;
}

Recorder::Recorder(const Model& model, const SolverOptions& options, const Case& c)
    : model_(model) {
  // make_model refused inputs outside their ranges (sim::invalid_reason), snapshot times
  // outside [0, duration] among them.
  assert(options.outputs >= 1 && options.duration_s > 0);
  const int K = options.outputs;
  const double T = options.duration_s;

  // Output k and a snapshot closer than this share one event: no needless tiny step.
  const double merge_s = 1e-9 * T;
  struct Event {
    double t_s;
    int output;
    int snapshot;
  };
  std::vector<Event> all;
  for (int k = 1; k <= K; ++k) all.push_back({T * k / K, k, -1});
  for (std::size_t s = 0; s < c.snapshots_s.size(); ++s) {
    if (c.snapshots_s[s] <= merge_s) {
      initial_snapshots_.push_back(static_cast<int>(s));
    } else {
      all.push_back({c.snapshots_s[s], 0, static_cast<int>(s)});
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  std::vector<double> event_s;
  for (const Event& e : all) {
    if (event_s.empty() || e.t_s - event_s.back() > merge_s) {
      event_s.push_back(e.t_s);
      event_output_.push_back(0);
      event_snapshots_.emplace_back();
    } else if (e.output > 0) {
      event_s.back() = e.t_s;  // land on the output time itself
    }
    if (e.output > 0) event_output_.back() = e.output;
    if (e.snapshot >= 0) event_snapshots_.back().push_back(e.snapshot);
  }
  events_.reserve(event_s.size());
  for (double t : event_s) events_.push_back(t / model.time_unit_s);

  result_.case_name = c.name;
  result_.method = options.method;
  result_.t_s.resize(K + 1);
  result_.amplitude_m.resize(K + 1);
  result_.mean_height_m.resize(K + 1);
  result_.lifted_fraction.resize(K + 1);
  for (int k = 0; k <= K; ++k) result_.t_s[k] = T * k / K;
  if (model.keep_spectra) {
    RoadSpectra& sp = result_.spectra;
    sp.gd_m3.resize(K + 1);
    sp.rms_m.resize(K + 1);
    sp.dominant_wavelength_m.resize(K + 1);
    sp.band_min_m = model.band_min_m;
    sp.band_max_m = model.band_max_m;
  }
  result_.snapshots.resize(c.snapshots_s.size());
  for (std::size_t s = 0; s < c.snapshots_s.size(); ++s) {
    result_.snapshots[s].t_s = c.snapshots_s[s];
  }
}

void Recorder::sample(int k, const double* H) {
  double lo = H[0], hi = H[0], sum = 0;
  for (int j = 0; j < model_.cells; ++j) {
    lo = std::min(lo, H[j]);
    hi = std::max(hi, H[j]);
    sum += H[j];
  }
  result_.amplitude_m[k] = (hi - lo) * model_.height_unit_m;
  result_.mean_height_m[k] = sum / model_.cells * model_.height_unit_m;
  if (model_.keep_spectra) sample_spectrum(k, H);
}

// The fraction of the cells where the contact force 1 + H - Z is not compressive: where a
// unilateral tyre is off the road, and where the paper's bilateral spring pulls it down.
void Recorder::sample_lifted(int k, const double* H, const double* Z) {
  int lifted = 0;
  for (int j = 0; j < model_.cells; ++j) lifted += !(1.0 + H[j] - Z[j] > 0.0);
  result_.lifted_fraction[k] = static_cast<double>(lifted) / model_.cells;
}

void Recorder::sample_spectrum(int k, const double* H) {
  std::vector<double> h_m(H, H + model_.cells);
  for (double& h : h_m) h *= model_.height_unit_m;
  const profile::Spectrum s =
      profile::loop_spectrum(profile::detrended(h_m, true), model_.road_length_m / model_.cells);
  RoadSpectra& sp = result_.spectra;
  if (sp.n_cycles_per_m.empty()) {
    sp.n_cycles_per_m = s.n_cycles_per_m;
    sp.bin_cycles_per_m = s.bin_cycles_per_m;
  }
  sp.rms_m[k] = std::sqrt(profile::spectrum_variance_m2(s));
  const profile::DominantResult peak =
      profile::dominant_wavelength(s, model_.band_min_m, model_.band_max_m);
  sp.dominant_wavelength_m[k] = peak.peak ? peak.peak->wavelength_m : std::nan("");
  sp.gd_m3[k] = s.gd_m3;
}

void Recorder::snapshot(int s, const double* H, const double* Z) {
  Snapshot& snap = result_.snapshots[s];
  const int n = model_.cells;
  snap.x_m.resize(n);
  snap.H_m.resize(n);
  snap.Z_m.resize(n);
  for (int j = 0; j < n; ++j) {
    snap.x_m[j] = model_.road_length_m * j / n;
    snap.H_m[j] = H[j] * model_.height_unit_m;
    snap.Z_m[j] = Z[j] * model_.height_unit_m;
  }
}

void Recorder::watch(double t, const double* H) {
  if (!watching()) return;
  double lo = H[0], hi = H[0];
  for (int j = 0; j < model_.cells; ++j) {
    lo = std::min(lo, H[j]);
    hi = std::max(hi, H[j]);
  }
  const double G = (hi - lo) * model_.height_unit_m, t_s = t * model_.time_unit_s;
  const double half = 0.5 * result_.amplitude_m[0];
  if (G < half && t_s > watched_t_s_) {
    // Linear between the bracketing watched states: the crossing, not the state after it.
    const double f = (watched_G_m_ - half) / (watched_G_m_ - G);
    result_.half_amplitude_time_s = watched_t_s_ + f * (t_s - watched_t_s_);
  }
  watched_t_s_ = t_s;
  watched_G_m_ = G;
}

void Recorder::record_initial(const double* H, const double* Z) {
  sample(0, H);
  sample_lifted(0, H, Z);
  result_.half_amplitude_time_s = -1;
  watched_t_s_ = 0;
  watched_G_m_ = result_.amplitude_m[0];
  for (int s : initial_snapshots_) snapshot(s, H, Z);
}

void Recorder::record(std::size_t event_index, const double* H, const double* Z) {
  if (const int k = event_output_[event_index]; k > 0) {
    sample(k, H);
    sample_lifted(k, H, Z);
  }
  for (int s : event_snapshots_[event_index]) snapshot(s, H, Z);
  watch(events_[event_index], H);
}

void throw_unstable(const char* scheme, double t_dimensionless, long long step, const Model& model,
                    const std::string& what) {
  std::ostringstream msg;
  msg.precision(6);
  msg << scheme << " scheme went unstable at t = " << t_dimensionless * model.time_unit_s
      << " s (step " << step << "): " << what;
  throw SolverError(msg.str());
}

}  // namespace washboard::sim::detail

namespace washboard::sim::detail {

void check_stop(const RunControl& control, const char* scheme, double t_dimensionless,
                const Model& model) {
  if (control.road_time_s) {
    control.road_time_s->store(t_dimensionless * model.time_unit_s, std::memory_order_relaxed);
  }
  if (control.stop && control.stop->load(std::memory_order_relaxed)) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "interrupted: " << scheme
        << " run stopped at t = " << t_dimensionless * model.time_unit_s << " s";
    throw core::Interrupted(msg.str());
  }
}

long long explicit_steps_within_budget(const char* scheme, const std::vector<double>& events,
                                       const Model& model, const RunControl& control) {
  const double steps = static_cast<double>(explicit_steps(model.plan, events));
  // A mixture's class updates its own vertical state on every cell.
  const double updates = steps * model.cells * std::max<double>(1, model.mixture.size());
  const bool too_many_steps = control.max_steps > 0 && steps > control.max_steps;
  if (too_many_steps || (control.max_cell_updates > 0 && updates > control.max_cell_updates)) {
    std::ostringstream msg;
    msg.precision(3);
    msg << scheme << " run of " << events.back() * model.time_unit_s << " s would take " << steps
        << " steps (" << updates << " cell updates), beyond the run budget of "
        << (too_many_steps ? control.max_steps : control.max_cell_updates)
        << (too_many_steps ? " steps" : " cell updates")
        << ": refused before starting; shorten the run or coarsen the grid";
    throw SolverError(msg.str());
  }
  return static_cast<long long>(steps);
}

}  // namespace washboard::sim::detail
