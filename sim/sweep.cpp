#include "sim/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "core/file_cache.h"
#include "core/sha256.h"
#include "core/task_pool.h"
#include "sim/detail/maccormack_batch.h"

namespace washboard::sim {

namespace {

// Hex floats: exact, so a cached cell is bit for bit the computed one.
std::string exact(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

Phase phase_of(const std::string& name, bool& ok) {
  for (Phase p : {Phase::kCorrugated, Phase::kFlattened, Phase::kMarginal, Phase::kUndetermined}) {
    if (name == to_string(p)) return p;
  }
  ok = false;
  return Phase::kMarginal;
}

// A cell in the cache (core::FileCache, which keeps the whole key: a collision or a damaged
// entry is a miss, never a wrong result). The key is the cell's with this prefix, so that
// cells and the report's stage entries never meet; the value is phase, growth ratio, final
// amplitude, half-amplitude time, trend ratio, steps, cell updates, wall time (hex floats:
// exact), the other rule's phase, "end".
const char* const kCellKeyPrefix = "sweep-cell 5|";

bool parse_cell(const std::string& value, SweepCell& cell) {
  std::istringstream in(value);
  std::string phase, ratio, final_amplitude, half_time, trend, wall, other, end, rest;
  long long steps = 0, updates = 0;
  if (!(in >> phase >> ratio >> final_amplitude >> half_time >> trend >> steps >> updates >> wall >>
        other >> end)) {
    return false;
  }
  if (end != "end" || (in >> rest)) return false;
  bool ok = true;
  cell.phase = phase_of(phase, ok);
  cell.other_rule_phase = phase_of(other, ok);
  try {
    cell.growth_ratio = std::stod(ratio);
    cell.final_amplitude_m = std::stod(final_amplitude);
    cell.half_amplitude_time_s = std::stod(half_time);
    cell.trend_ratio = std::stod(trend);
    cell.wall_s = std::stod(wall);
  } catch (const std::exception&) {
    return false;
  }
  cell.steps = steps;
  cell.cell_updates = updates;
  return ok;
}

std::string cell_text(const SweepCell& cell) {
  std::ostringstream text;
  text << to_string(cell.phase) << ' ' << exact(cell.growth_ratio) << ' '
       << exact(cell.final_amplitude_m) << ' ' << exact(cell.half_amplitude_time_s) << ' '
       << exact(cell.trend_ratio) << ' ' << cell.steps << ' ' << cell.cell_updates << ' '
       << exact(cell.wall_s) << ' ' << to_string(cell.other_rule_phase) << " end\n";
  return text.str();
}

std::string describe(const std::vector<SweepAxis>& axes, const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(6);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    out << (a ? ", " : "") << axes[a].label() << " = " << values[a];
  }
  return out.str();
}

// An axis naming `name` sets class k: its own name, or its speed distribution's.
bool named(const SweptClass& k, const std::string& name) {
  return k.vehicle_class.name == name || (!k.group.empty() && k.group == name);
}

// Refuses, before any work, axes that name no parameter, a class the traffic does not have,
// a place the parameter does not have, or law samples that are not there.
void check_axes(const SweepInputs& inputs) {
  int shares = 0;
  std::vector<SweepClassName> names;
  for (const SweptClass& k : inputs.traffic) names.push_back({k.vehicle_class.name, k.group});
  for (const SweepAxis& axis : inputs.axes) {
    if (axis.parameter == kLawSampleAxis) {
      if (!inputs.traffic.empty()) {
        throw std::invalid_argument("sweep: law samples are for one vehicle, not mixed traffic");
      }
      for (double v : axis.values) {
        if (!(v >= 0 && v < static_cast<double>(inputs.laws.size()) && v == std::floor(v))) {
          throw std::invalid_argument("sweep: law sample " + std::to_string(v) + " is not one of " +
                                      std::to_string(inputs.laws.size()));
        }
      }
      continue;
    }
    const SweepParameter& p = sweep_parameter(axis.parameter);  // unknown: throws
    if (!axis.vehicle_class.empty() && p.class_field && axis.parameter == "share" && ++shares > 1) {
      throw std::invalid_argument("sweep: one share axis at most");
    }
    const std::string& k = axis.vehicle_class;
    switch (check_sweep_axis(axis, names).problem) {  // the rules: sim/sweep_parameters.h
      case AxisProblem::kOk:
        break;
      case AxisProblem::kNeedsClass:
        throw std::invalid_argument("sweep: " + axis.parameter + " needs a class");
      case AxisProblem::kNotClassField:
        throw std::invalid_argument("sweep: " + axis.parameter + " is not a vehicle class's");
      case AxisProblem::kNoClasses:
      case AxisProblem::kNoSuchClass:
        throw std::invalid_argument("sweep: no vehicle class '" + k + "'");
      case AxisProblem::kGroupSpeed:
        throw std::invalid_argument("sweep: the speeds of '" + k +
                                    "' are a speed distribution's nodes");
      case AxisProblem::kShareWithoutOthers:
        throw std::invalid_argument("sweep: a share axis needs another vehicle class to rescale");
      case AxisProblem::kShareOutOfRange:
        throw std::invalid_argument("sweep: a share must be in [0, 1]");
    }
  }
}

// A share axis's value s for the classes it names (their own total s0): each keeps its part
// of s0; every other class is scaled by (1 - s) / (1 - s0).
void set_share(const SweepInputs& inputs, const std::string& name, double s,
               std::vector<VehicleClass>& classes) {
  double own = 0;
  for (const SweptClass& k : inputs.traffic) {
    if (named(k, name)) own += k.vehicle_class.share;
  }
  for (std::size_t j = 0; j < classes.size(); ++j) {
    const double share = inputs.traffic[j].vehicle_class.share;
    classes[j].share = named(inputs.traffic[j], name) ? s * (share / own)
                                                      : classes[j].share * ((1 - s) / (1 - own));
  }
}

// The classes of a cell: the swept traffic with the case's damping where a class has none
// of its own, the class axes applied, the shares rescaled and the empty classes left out.
std::vector<VehicleClass> cell_traffic(const SweepInputs& inputs, const std::vector<double>& values,
                                       const Case& c) {
  std::vector<VehicleClass> classes;
  std::vector<bool> pressed(inputs.traffic.size(), false);  // mass or contact area changed
  for (const SweptClass& k : inputs.traffic) {
    classes.push_back(k.vehicle_class);
    if (!k.own_damping) classes.back().damping_kg_s = c.damping_kg_s;
  }
  for (std::size_t a = 0; a < inputs.axes.size(); ++a) {
    const SweepAxis& axis = inputs.axes[a];
    if (axis.vehicle_class.empty()) continue;
    if (axis.parameter == "share") {
      set_share(inputs, axis.vehicle_class, values[a], classes);
      continue;
    }
    for (std::size_t i = 0; i < classes.size(); ++i) {
      if (!named(inputs.traffic[i], axis.vehicle_class)) continue;
      *sweep_parameter(axis.parameter).class_field(classes[i]) = values[a];
      pressed[i] = pressed[i] || axis.parameter == "mass_kg" || axis.parameter == "contact_area_m2";
    }
  }
  std::vector<VehicleClass> out;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (pressed[i] && inputs.class_law) classes[i].law = inputs.class_law(classes[i].vehicle);
    if (classes[i].share > 0) out.push_back(std::move(classes[i]));
  }
  return out;
}

// MacCormack cells that differ only in damping share a grid (dx, dt, steps, event times):
// batches of them run side by side in one vectorised kernel (sim/detail/maccormack_batch.h),
// but only full ones, 8 or 4 wide. The kernel is 4 or 8 lanes wide whatever the batch, so a
// batch of 2 costs what 4 cells cost and holds one thread where 2 could run: measured with
// `washboard sweep --jobs 1`, 360 s of maccormack at λ = 1.277 m, 2 dampings took 2.5 CPU-s
// as a batch, 0.7 CPU-s each alone. A grid's cells left over from full batches, and every
// other cell, are units of their own. Units are in the order of their first cell.
std::vector<std::vector<std::size_t>> schedule_units(const SweepInputs& inputs,
                                                     const std::vector<std::size_t>& mine) {
  std::vector<std::vector<std::size_t>> units;
  if (inputs.solver.method != Method::kMacCormack || !inputs.traffic.empty() ||
      inputs.vehicle.contact == Contact::kUnilateral) {
    for (const std::size_t index : mine) units.push_back({index});
    return units;
  }
  std::map<std::string, std::size_t> group_of;   // grid key -> its group
  std::vector<std::vector<std::size_t>> groups;  // cells sharing a grid, in order
  CellInputs cell;
  for (const std::size_t index : mine) {
    cell_inputs(inputs, index, cell);
    cell.c.damping_kg_s = 0;
    const std::string grid = cell_key(cell.vehicle, cell.road, cell.law, inputs.solver, cell.c, "");
    const auto [it, added] = group_of.try_emplace(grid, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(index);
  }
  constexpr std::size_t kNarrowBatch = 4;
  static_assert(detail::kMaxBatch == 8, "the batch kernel's widths are 4 and 8");
  for (const std::vector<std::size_t>& group : groups) {
    std::size_t next = 0;
    for (const std::size_t width : {std::size_t{detail::kMaxBatch}, kNarrowBatch}) {
      for (; group.size() - next >= width; next += width)
        units.emplace_back(group.begin() + next, group.begin() + next + width);
    }
    for (; next < group.size(); ++next) units.push_back({group[next]});
  }
  std::sort(units.begin(), units.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return units;
}

}  // namespace

std::size_t sweep_size(const SweepInputs& inputs) {
  std::size_t n = 1;
  for (const auto& axis : inputs.axes) n *= axis.values.size();
  return n;
}

void cell_inputs(const SweepInputs& inputs, std::size_t index, CellInputs& cell) {
  cell.vehicle = inputs.vehicle;
  cell.road = inputs.road;
  cell.law = inputs.law;
  cell.c = inputs.base;
  cell.c.snapshots_s.clear();
  cell.values.assign(inputs.axes.size(), 0.0);
  // Row-major: the last axis varies fastest.
  for (std::size_t a = inputs.axes.size(); a-- > 0;) {
    const auto& axis = inputs.axes[a];
    const std::size_t n = axis.values.size();
    cell.values[a] = axis.values[index % n];
    index /= n;
    if (axis.parameter == kLawSampleAxis) {
      cell.law = inputs.laws[static_cast<std::size_t>(cell.values[a])];
    } else if (axis.vehicle_class.empty()) {
      *sweep_parameter(axis.parameter).field(cell.vehicle, cell.road, cell.c) = cell.values[a];
    }
  }
  cell.c.name = "cell";
  cell.traffic.clear();
  if (!inputs.traffic.empty()) cell.traffic = cell_traffic(inputs, cell.values, cell.c);
}

std::string cell_key(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                     const SolverOptions& solver, const Case& c, const std::string& salt) {
  std::ostringstream key;
  key << "v=" << salt << ";M=" << exact(vehicle.mass_kg) << ";v=" << exact(vehicle.speed_m_s)
      << ";S=" << exact(vehicle.contact_area_m2) << ";w0=" << exact(vehicle.omega0_rad_s)
      << ";h0=" << exact(road.initial_amplitude_m) << ";road=" << exact(road.length_m)
      << ";arg=" << (road.softness_argument == SoftnessArgument::kHeight ? "height" : "settlement")
      << ";law=" << exact(law.alpha_per_mm) << "," << exact(law.beta_per_mm) << ","
      << exact(law.gamma_a) << "," << exact(law.gamma_b) << ";method=" << to_string(solver.method)
      << ";grid=" << to_string(solver.grid) << ";cells=" << solver.cells
      << ";resonance_cells=" << solver.resonance_cells << ";courant=" << exact(solver.courant)
      << ";T=" << exact(solver.duration_s) << ";K=" << solver.outputs
      << ";rtol=" << exact(solver.rtol) << ";phase=" << to_string(solver.phase_rule.start) << ","
      << exact(solver.phase_rule.ripple) << ";lambda=" << exact(c.wavelength_m)
      << ";b=" << exact(c.damping_kg_s);
  if (vehicle.contact == Contact::kUnilateral) key << ";contact=unilateral";
  if (road.initial == RoadInitial::kRandom) {
    const Roughness& r = road.roughness;
    key << ";random=" << r.seed << "," << exact(r.gd_n0_m3) << "," << exact(r.waviness) << ","
        << exact(r.rms_m) << (r.spectrum == Roughness::Spectrum::kWhite ? ",white" : ",power");
  } else if (road.initial == RoadInitial::kFile) {
    // The heights themselves, in a digest: a file of the same name may hold another road.
    key << ";file=" << exact(road.measured_spacing_m) << "," << road.measured_periodic << ","
        << core::sha256_hex(
               std::string_view(reinterpret_cast<const char*>(road.measured_height_m.data()),
                                road.measured_height_m.size() * sizeof(double)));
  }
  if (road.initial != RoadInitial::kSine) {
    key << ";band=" << exact(road.n_min_cycles_per_m) << "," << exact(road.n_max_cycles_per_m);
  }
  return key.str();
}

std::string cell_key(const std::vector<VehicleClass>& traffic, const Road& road,
                     const SolverOptions& solver, const Case& c, const std::string& salt) {
  const VehicleClass& first = traffic.front();
  std::ostringstream key;
  key << cell_key(first.vehicle, road, first.law, solver, c, salt) << ";traffic=";
  for (const VehicleClass& k : traffic) {
    const SoftnessLaw& law = k.law;
    key << "[M=" << exact(k.vehicle.mass_kg) << ",v=" << exact(k.vehicle.speed_m_s)
        << ",S=" << exact(k.vehicle.contact_area_m2) << ",w0=" << exact(k.vehicle.omega0_rad_s)
        << ",b=" << exact(k.damping_kg_s) << ",share=" << exact(k.share)
        << ",law=" << exact(law.alpha_per_mm) << "," << exact(law.beta_per_mm) << ","
        << exact(law.gamma_a) << "," << exact(law.gamma_b) << "]";
  }
  return key.str();
}

SweepResult run_sweep(const SweepInputs& inputs, const SweepOptions& options) {
  check_axes(inputs);
  const auto start = std::chrono::steady_clock::now();
  const std::size_t total = sweep_size(inputs);
  SweepResult result;
  result.cells.resize(total);
  result.done.assign(total, false);
  const core::FileCache cache(options.cache_dir);

  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < total; ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.ranks)) == options.rank)
      mine.push_back(i);
  }
  const std::vector<std::vector<std::size_t>> units = schedule_units(inputs, mine);
  std::mutex mutex;  // guards the progress calls and the counters
  std::size_t finished = 0;
  auto finish = [&](std::size_t index, SweepCell&& cell, bool cached) {
    cell.from_cache = cached;
    std::lock_guard<std::mutex> lock(mutex);
    result.cells[index] = std::move(cell);
    result.done[index] = true;
    ++(cached ? result.cached : result.computed);
    ++finished;
    if (options.progress) options.progress(finished, mine.size());
  };
  RunControl control = options.budget;
  control.stop = options.stop;
  // One task per unit (a cell, or a batch sharing a grid); the pool hands the next one to
  // the next free thread, since cells differ in cost (short wavelengths take more steps).
  auto run_unit = [&](std::size_t u) {
    struct Pending {
      std::size_t index;
      SweepCell cell;
      std::string key;
      CellInputs in;
    };
    std::vector<Pending> todo;
    for (const std::size_t index : units[u]) {
      Pending p{index, {}, {}, {}};
      cell_inputs(inputs, index, p.in);
      p.cell.values = p.in.values;
      p.key = kCellKeyPrefix +
              (p.in.traffic.empty()
                   ? cell_key(p.in.vehicle, p.in.road, p.in.law, inputs.solver, p.in.c,
                              options.cache_salt)
                   : cell_key(p.in.traffic, p.in.road, inputs.solver, p.in.c, options.cache_salt));
      const auto hit = cache.get(p.key);
      if (hit && parse_cell(*hit, p.cell)) {
        finish(index, std::move(p.cell), true);
      } else {
        todo.push_back(std::move(p));
      }
    }
    if (todo.empty()) return;
    std::vector<CaseResult> rs;
    std::size_t bad = 0;
    try {
      const CellInputs& first = todo[0].in;
      if (!first.traffic.empty()) {
        rs.push_back(run_traffic(first.traffic, first.road, inputs.solver, first.c, control));
      } else if (todo.size() == 1) {
        rs.push_back(
            run_case(first.vehicle, first.road, first.law, inputs.solver, first.c, control));
      } else {
        std::vector<Case> cases;
        for (const Pending& p : todo) cases.push_back(p.in.c);
        rs = detail::run_maccormack_batch(first.vehicle, first.road, first.law, inputs.solver,
                                          cases, bad, control);
      }
    } catch (const core::Interrupted&) {
      return;  // the cells in hand stay undone: result.interrupted
    } catch (const SolverError& e) {
      throw SolverError(std::string(e.what()) + " (sweep cell " +
                        describe(inputs.axes, todo[bad].cell.values) + ")");
    }
    for (std::size_t i = 0; i < todo.size(); ++i) {
      Pending& p = todo[i];
      const CaseResult& r = rs[i];
      p.cell.phase = r.phase;
      p.cell.other_rule_phase = classify(r.amplitude_m, other_phase_rule(inputs.solver.phase_rule));
      p.cell.growth_ratio = r.growth_ratio;
      p.cell.trend_ratio = r.trend_ratio;
      p.cell.final_amplitude_m = r.final_amplitude_m;
      p.cell.half_amplitude_time_s = r.half_amplitude_time_s;
      p.cell.steps = r.stats.steps;
      p.cell.cell_updates = r.stats.cell_updates;
      p.cell.wall_s = r.stats.wall_s;
      cache.put(p.key, cell_text(p.cell));
      finish(p.index, std::move(p.cell), false);
    }
  };
  core::run_tasks(units.size(), run_unit, {options.jobs, options.stop, true});
  result.interrupted = finished < mine.size();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace washboard::sim
