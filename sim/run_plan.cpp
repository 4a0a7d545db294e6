#include "sim/run_plan.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>

#include "core/physical_constants.h"
#include "sim/cost.h"
#include "sim/grid.h"
#include "sim/stability.h"

namespace washboard::sim {

namespace {

std::string text(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

// The first refusal of `checks` (key, value, range), or "".
struct Check {
  const char* key;
  double value;
  Range range;
};
std::string first_refusal(const std::string& prefix, std::initializer_list<Check> checks) {
  for (const Check& c : checks) {
    std::string why = range_refusal(c.key, c.value, c.range);
    if (!why.empty()) return prefix + why;
  }
  return "";
}

std::string vehicle_refusal(const VehicleClass& k, bool named) {
  const Vehicle& v = k.vehicle;
  const std::string prefix = named ? "vehicle \"" + k.name + "\": " : "";
  return first_refusal(prefix, {{"vehicle.mass_kg", v.mass_kg, kPositive},
                                {"vehicle.speed_m_s", v.speed_m_s, kPositive},
                                {"vehicle.contact_area_m2", v.contact_area_m2, kPositive},
                                {"vehicle.omega0_rad_s", v.omega0_rad_s, kPositive},
                                {"damping_kg_s", k.damping_kg_s, kNonNegative},
                                {"vehicle.share", k.share, kShareRange}});
}

std::string solver_refusal(const SolverOptions& s) {
  return first_refusal(
      "", {{"solver.cells", static_cast<double>(s.cells), kCellsRange},
           {"solver.resonance_cells", static_cast<double>(s.resonance_cells), kCellsRange},
           {"solver.courant", s.courant, kCourantRange},
           {"solver.duration_s", s.duration_s, kPositive},
           {"solver.outputs", static_cast<double>(s.outputs), kOutputsRange},
           {"solver.rtol", s.rtol, kPositive}});
}

std::string road_refusal(const Road& road, const Case& c) {
  if (road.initial == RoadInitial::kSine) {
    std::string why =
        first_refusal("", {{"road.initial_amplitude_m", road.initial_amplitude_m, kNonNegative},
                           {"road.length_m", road.length_m, kNonNegative}});
    if (why.empty()) {
      why =
          first_refusal("case \"" + c.name + "\": ", {{"wavelength_m", c.wavelength_m, kPositive}});
    }
    if (why.empty() && road_wavelengths(road, c.wavelength_m) == 0) {
      why = "case \"" + c.name + "\": " + road_length_refusal(road.length_m, "its", c.wavelength_m);
    }
    return why;
  }
  std::string why =
      first_refusal("", {{"road.length_m", road.length_m, kPositive},
                         {"road.n_min_cycles_per_m", road.n_min_cycles_per_m, kNonNegative},
                         {"road.n_max_cycles_per_m", road.n_max_cycles_per_m, kPositive}});
  if (!why.empty()) return why;
  if (road.initial == RoadInitial::kRandom) {
    const Roughness& r = road.roughness;
    why = r.spectrum == Roughness::Spectrum::kWhite
              ? first_refusal("", {{"road.rms_m", r.rms_m, kPositive}})
              : first_refusal("", {{"road.gd_n0_m3", r.gd_n0_m3, kPositive},
                                   {"road.waviness", r.waviness, kNonNegative}});
  } else {
    why = first_refusal(
        "", {{"the measured profile's spacing [m]", road.measured_spacing_m, kPositive}});
    if (why.empty() && road.measured_height_m.size() < 2) {
      why = "the measured profile holds " + std::to_string(road.measured_height_m.size()) +
            " points (at least 2)";
    }
  }
  if (!why.empty()) return why;
  if (!(road.n_min_cycles_per_m < road.n_max_cycles_per_m)) {
    return "road.n_min_cycles_per_m = " + text(road.n_min_cycles_per_m) +
           " must be below road.n_max_cycles_per_m = " + text(road.n_max_cycles_per_m);
  }
  return band_refusal(road);
}

// Working arrays of `cells` doubles each solver keeps (maccormack: 7; heun-central about as
// many; quasi-static: H, 9 Runge-Kutta stages and buffers, which its Rosenbrock integrator
// takes over, the Jacobian's 2, the steady response's kernel and the FFT's 5): an upper bound.
constexpr double kWorkingArrays = 20;
// A value kept in the result, in the JSON document built from it and in the written text.
constexpr double kBytesPerOutputValue = 8 + 16 + 24;

double memory_estimate(const SolverOptions& solver, double n, std::size_t snapshots, bool spectra) {
  // Spectra: cells / 2 bins at each output, and the analysis' copies of one profile.
  const double bins = spectra ? 0.5 * n * (static_cast<double>(solver.outputs) + 1) + 8 * n : 0;
  const double series = 3.0 * (static_cast<double>(solver.outputs) + 1) + bins;
  const double profiles = 3.0 * n * static_cast<double>(snapshots);
  return 8 * kWorkingArrays * n + (series + profiles) * kBytesPerOutputValue;
}

// Whether `method` takes a fixed number of steps of at most dt_max (known before the run).
bool explicit_method(Method method) {
  switch (method) {
    case Method::kMacCormack:
    case Method::kHeunCentral:
    case Method::kCharacteristics:
      return true;
    case Method::kQuasiStatic:
      return false;
  }
  return false;
}

}  // namespace

std::string invalid_reason(const std::vector<VehicleClass>& traffic, const Road& road,
                           const SolverOptions& options, const Case& c) {
  if (traffic.empty()) return "a traffic needs at least one vehicle class";
  const bool mixture = traffic.size() > 1;
  if (mixture &&
      (options.method == Method::kHeunCentral || options.method == Method::kCharacteristics)) {
    return std::string(to_string(options.method)) + " runs one vehicle class, not a mixed traffic";
  }
  if (traffic.front().vehicle.contact == Contact::kUnilateral &&
      options.method != Method::kMacCormack && options.method != Method::kCharacteristics) {
    return std::string("unilateral contact runs with maccormack or characteristics, not ") +
           to_string(options.method);
  }
  for (const VehicleClass& k : traffic) {
    if (mixture && k.vehicle.contact == Contact::kUnilateral) {
      return "unilateral contact runs one vehicle, not a mixed traffic";
    }
  }
  for (const VehicleClass& k : traffic) {
    if (std::string why = vehicle_refusal(k, mixture); !why.empty()) return why;
  }
  if (std::string why = solver_refusal(options); !why.empty()) return why;
  if (std::string why = road_refusal(road, c); !why.empty()) return why;
  for (double s : c.snapshots_s) {
    if (!(s >= 0.0 && s <= options.duration_s)) {
      std::ostringstream msg;
      msg << "case '" << c.name << "': snapshot time " << s << " s lies outside the run [0, "
          << options.duration_s << "] s";
      return msg.str();
    }
  }
  return "";
}

RunPlan plan_run(const std::vector<VehicleClass>& traffic, const Road& road,
                 const SolverOptions& options, const Case& c, bool courant_limit) {
  RunPlan p;
  p.method = options.method;
  if (traffic.empty()) return p;
  const Vehicle& vehicle = traffic.front().vehicle;
  p.classes = traffic.size();
  p.envelope = envelope_vehicle(traffic);

  const RoadGrid grid = road_grid(p.envelope, road, options, c.wavelength_m);
  p.cells = grid.cells;
  p.road_length_m = grid.length_m;
  if (road.initial == RoadInitial::kSine) {
    p.wavelengths = road_wavelengths(road, c.wavelength_m);
    p.cells_per_wavelength = grid_cells(p.envelope, options, c.wavelength_m);
  }

  const double w0 = vehicle.omega0_rad_s;
  p.time_unit_s = 1.0 / w0;
  p.length_unit_m = vehicle.speed_m_s / w0;
  p.height_unit_m = core::kStandardGravity_m_s2 / (w0 * w0);
  p.length = p.road_length_m / p.length_unit_m;
  p.dx = p.length / p.cells;
  if (traffic.size() > 1) {
    double fastest = 0;
    for (const VehicleClass& k : traffic) {
      fastest = std::max(fastest, k.vehicle.speed_m_s / vehicle.speed_m_s);
    }
    p.fastest_speed_ratio = fastest;
  }

  const double cells = p.cells;
  const std::size_t snapshots = c.snapshots_s.size();
  p.keep_spectra = road.initial != RoadInitial::kSine || road.length_m != 0;
  p.memory_bytes = memory_estimate(options, cells, snapshots, p.keep_spectra);
  p.least_damping_kg_s = traffic.front().damping_kg_s;
  for (const VehicleClass& k : traffic) {
    p.least_damping_kg_s = std::min(p.least_damping_kg_s, k.damping_kg_s);
  }

  if (explicit_method(options.method)) {
    p.steps_known = true;
    // A mixture's single-vehicle loops are kept apart (sim/detail/model.h): one vehicle's
    // step is courant dx itself. The characteristics step dx (courant 1, docs/model.md §2.11).
    const double courant = options.method == Method::kCharacteristics ? 1.0 : options.courant;
    p.dt_max = traffic.size() > 1 ? courant * p.dx / p.fastest_speed_ratio : courant * p.dx;
    // T / dt in SI (w0 cancels): with the sine's one-wavelength cell, as the solver has it.
    const double v = p.envelope.speed_m_s;
    const double through =
        road.initial == RoadInitial::kSine
            ? options.duration_s * v * p.cells_per_wavelength / (courant * c.wavelength_m)
            : options.duration_s * v * cells / (courant * p.road_length_m);
    // Steps are shortened to land on each output and snapshot time: at most one extra each.
    p.steps = std::ceil(through) + options.outputs + static_cast<double>(snapshots);
    p.cell_updates = p.steps * cells * static_cast<double>(traffic.size() > 1 ? p.classes : 1);
    if (options.method == Method::kCharacteristics) {
      p.cost_per_cell_update = vehicle.contact == Contact::kUnilateral
                                   ? kCharacteristicsUnilateralCellCost
                                   : kCharacteristicsCellCost;
    }
  }

  if (options.method == Method::kMacCormack && courant_limit) {
    double limit = 1.0;
    for (const VehicleClass& k : traffic) {
      limit = std::min(
          limit, maccormack_courant_limit(p.envelope, p.cells, p.road_length_m, k.damping_kg_s));
    }
    p.courant_limit = limit;
  } else if (courant_limit) {
    p.courant_limit = 1.0;
  }
  return p;
}

RunPlan plan_run(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
                 const Case& c, bool courant_limit) {
  return plan_run(std::vector<VehicleClass>(1, VehicleClass{"", vehicle, c.damping_kg_s, 1.0, {}}),
                  road, options, c, courant_limit);
}

long long explicit_steps(const RunPlan& plan, const std::vector<double>& events) {
  double steps = 0, t = 0;
  for (double e : events) {
    steps += std::max(1.0, std::ceil((e - t) / plan.dt_max));
    t = e;
  }
  return static_cast<long long>(steps);
}

}  // namespace washboard::sim
