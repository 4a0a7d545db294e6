#include "sim/sweep.h"

#include <chrono>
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
// exact), "end".
const char* const kCellKeyPrefix = "sweep-cell 4|";

bool parse_cell(const std::string& value, SweepCell& cell) {
  std::istringstream in(value);
  std::string phase, ratio, final_amplitude, half_time, trend, wall, end, rest;
  long long steps = 0, updates = 0;
  if (!(in >> phase >> ratio >> final_amplitude >> half_time >> trend >> steps >> updates >> wall >>
        end)) {
    return false;
  }
  if (end != "end" || (in >> rest)) return false;
  bool ok = true;
  cell.phase = phase_of(phase, ok);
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
       << exact(cell.wall_s) << " end\n";
  return text.str();
}

std::string describe(const std::vector<SweepAxis>& axes, const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(6);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    out << (a ? ", " : "") << axes[a].parameter << " = " << values[a];
  }
  return out.str();
}

// MacCormack cells that differ only in damping share a grid (dx, dt, steps, event times):
// batches of them run side by side in one vectorised kernel (sim/detail/maccormack_batch.h).
// Every other cell is a unit of its own. Units are in the order of their first cell.
std::vector<std::vector<std::size_t>> schedule_units(const SweepInputs& inputs,
                                                     const std::vector<std::size_t>& mine) {
  std::vector<std::vector<std::size_t>> units;
  if (inputs.solver.method != Method::kMacCormack) {
    for (const std::size_t index : mine) units.push_back({index});
    return units;
  }
  std::map<std::string, std::size_t> open;  // grid key -> the unit still taking cells
  Vehicle vehicle;
  Road road;
  Case c;
  std::vector<double> values;
  for (const std::size_t index : mine) {
    cell_inputs(inputs, index, vehicle, road, c, values);
    c.damping_kg_s = 0;
    const std::string grid = cell_key(vehicle, road, inputs.law, inputs.solver, c, "");
    const auto it = open.find(grid);
    if (it != open.end() && units[it->second].size() < detail::kMaxBatch) {
      units[it->second].push_back(index);
    } else {
      open[grid] = units.size();
      units.push_back({index});
    }
  }
  return units;
}

}  // namespace

std::size_t sweep_size(const SweepInputs& inputs) {
  std::size_t n = 1;
  for (const auto& axis : inputs.axes) n *= axis.values.size();
  return n;
}

void cell_inputs(const SweepInputs& inputs, std::size_t index, Vehicle& vehicle, Road& road,
                 Case& c, std::vector<double>& values) {
  vehicle = inputs.vehicle;
  road = inputs.road;
  c = inputs.base;
  c.snapshots_s.clear();
  values.assign(inputs.axes.size(), 0.0);
  // Row-major: the last axis varies fastest.
  for (std::size_t a = inputs.axes.size(); a-- > 0;) {
    const auto& axis = inputs.axes[a];
    const std::size_t n = axis.values.size();
    values[a] = axis.values[index % n];
    index /= n;
    *sweep_parameter(axis.parameter).field(vehicle, road, c) = values[a];
  }
  c.name = "cell";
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
      << ";rtol=" << exact(solver.rtol) << ";lambda=" << exact(c.wavelength_m)
      << ";b=" << exact(c.damping_kg_s);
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

SweepResult run_sweep(const SweepInputs& inputs, const SweepOptions& options) {
  for (const auto& axis : inputs.axes) sweep_parameter(axis.parameter);  // unknown: refused early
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
      Vehicle vehicle;
      Road road;
      Case c;
    };
    std::vector<Pending> todo;
    std::vector<double> values;
    for (const std::size_t index : units[u]) {
      Pending p{index, {}, {}, {}, {}, {}};
      cell_inputs(inputs, index, p.vehicle, p.road, p.c, values);
      p.cell.values = values;
      p.key = kCellKeyPrefix +
              cell_key(p.vehicle, p.road, inputs.law, inputs.solver, p.c, options.cache_salt);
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
      if (todo.size() == 1) {
        rs.push_back(
            run_case(todo[0].vehicle, todo[0].road, inputs.law, inputs.solver, todo[0].c, control));
      } else {
        std::vector<Case> cases;
        for (const Pending& p : todo) cases.push_back(p.c);
        rs = detail::run_maccormack_batch(todo[0].vehicle, todo[0].road, inputs.law, inputs.solver,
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
