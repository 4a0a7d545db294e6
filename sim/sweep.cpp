#include "sim/sweep.h"

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/maccormack_batch.h"

namespace washboard::sim {
namespace fs = std::filesystem;

namespace {

struct Parameter {
  const char* name;
  double* (*field)(Vehicle&, Road&, Case&);
};

const Parameter kParameters[] = {
    {"wavelength_m", [](Vehicle&, Road&, Case& c) { return &c.wavelength_m; }},
    {"damping_kg_s", [](Vehicle&, Road&, Case& c) { return &c.damping_kg_s; }},
    {"speed_m_s", [](Vehicle& v, Road&, Case&) { return &v.speed_m_s; }},
    {"omega0_rad_s", [](Vehicle& v, Road&, Case&) { return &v.omega0_rad_s; }},
    {"mass_kg", [](Vehicle& v, Road&, Case&) { return &v.mass_kg; }},
    {"contact_area_m2", [](Vehicle& v, Road&, Case&) { return &v.contact_area_m2; }},
    {"initial_amplitude_m", [](Vehicle&, Road& r, Case&) { return &r.initial_amplitude_m; }},
};

const Parameter& parameter(const std::string& name) {
  for (const auto& p : kParameters) {
    if (name == p.name) return p;
  }
  throw std::invalid_argument("sweep: unknown parameter '" + name + "'");
}

// Hex floats: exact, so a cached cell is bit for bit the computed one.
std::string exact(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  return h;
}

std::string cache_path(const std::string& dir, const std::string& key) {
  char name[32];
  std::snprintf(name, sizeof name, "%016" PRIx64 ".cell", fnv1a(key));
  return (fs::path(dir) / name).string();
}

Phase phase_of(const std::string& name, bool& ok) {
  for (Phase p : {Phase::kCorrugated, Phase::kFlattened, Phase::kMarginal}) {
    if (name == to_string(p)) return p;
  }
  ok = false;
  return Phase::kMarginal;
}

// Format 2: half_amplitude_time_s at the solver's resolution (format 1 had the outputs').
// A cache entry holds its whole key: a hash collision or a damaged file is a miss, never a
// wrong result.
bool load_cell(const std::string& path, const std::string& key, SweepCell& cell) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line) || line != "washboard-sweep-cell 2") return false;
  if (!std::getline(in, line) || line != "key " + key) return false;
  std::string phase, ratio, final_amplitude, half_time, wall, end;
  long long steps = 0, updates = 0;
  if (!(in >> phase >> ratio >> final_amplitude >> half_time >> steps >> updates >> wall >> end)) {
    return false;
  }
  if (end != "end") return false;
  bool ok = true;
  cell.phase = phase_of(phase, ok);
  try {
    cell.growth_ratio = std::stod(ratio);
    cell.final_amplitude_m = std::stod(final_amplitude);
    cell.half_amplitude_time_s = std::stod(half_time);
    cell.wall_s = std::stod(wall);
  } catch (const std::exception&) {
    return false;
  }
  cell.steps = steps;
  cell.cell_updates = updates;
  return ok;
}

// Written to a temporary name and renamed: a sweep killed mid-write leaves no torn entry.
void store_cell(const std::string& path, const std::string& key, const SweepCell& cell) {
  std::ostringstream text;
  text << "washboard-sweep-cell 2\nkey " << key << "\n"
       << to_string(cell.phase) << ' ' << exact(cell.growth_ratio) << ' '
       << exact(cell.final_amplitude_m) << ' ' << exact(cell.half_amplitude_time_s) << ' '
       << cell.steps << ' ' << cell.cell_updates << ' ' << exact(cell.wall_s) << " end\n";
  const std::string body = text.str();
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid()) + "-" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;  // a cache that cannot be written only costs time
  const bool written = ::write(fd, body.data(), body.size()) == static_cast<ssize_t>(body.size());
  ::close(fd);
  if (!written || ::rename(tmp.c_str(), path.c_str()) != 0) ::unlink(tmp.c_str());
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
// batches of them run side by side in one vectorised kernel (sim/maccormack_batch.h).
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

const std::vector<std::string>& sweep_parameters() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& p : kParameters) out.push_back(p.name);
    return out;
  }();
  return names;
}

int available_cpus() {
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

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
    *parameter(axis.parameter).field(vehicle, road, c) = values[a];
  }
  c.name = "cell";
}

std::string cell_key(const Vehicle& vehicle, const Road& road, const SoftnessLaw& law,
                     const SolverOptions& solver, const Case& c, const std::string& salt) {
  std::ostringstream key;
  key << "v=" << salt << ";M=" << exact(vehicle.mass_kg) << ";v=" << exact(vehicle.speed_m_s)
      << ";S=" << exact(vehicle.contact_area_m2) << ";w0=" << exact(vehicle.omega0_rad_s)
      << ";h0=" << exact(road.initial_amplitude_m)
      << ";arg=" << (road.softness_argument == SoftnessArgument::kHeight ? "height" : "settlement")
      << ";law=" << exact(law.alpha_per_mm) << "," << exact(law.beta_per_mm) << ","
      << exact(law.gamma_a) << "," << exact(law.gamma_b) << ";method=" << to_string(solver.method)
      << ";cells=" << solver.cells << ";courant=" << exact(solver.courant)
      << ";T=" << exact(solver.duration_s) << ";K=" << solver.outputs
      << ";rtol=" << exact(solver.rtol) << ";lambda=" << exact(c.wavelength_m)
      << ";b=" << exact(c.damping_kg_s);
  return key.str();
}

SweepResult run_sweep(const SweepInputs& inputs, const SweepOptions& options) {
  for (const auto& axis : inputs.axes) parameter(axis.parameter);  // refuse unknown names early
  const auto start = std::chrono::steady_clock::now();
  const std::size_t total = sweep_size(inputs);
  SweepResult result;
  result.cells.resize(total);
  result.done.assign(total, false);
  if (!options.cache_dir.empty()) fs::create_directories(options.cache_dir);

  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < total; ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.ranks)) == options.rank)
      mine.push_back(i);
  }
  const std::vector<std::vector<std::size_t>> units = schedule_units(inputs, mine);
  // Dynamic scheduling: cells differ in cost (short wavelengths take more steps), so each
  // worker takes the next unit (a cell, or a batch sharing a grid) when it is free.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards progress calls, counters and the first error
  std::exception_ptr error;
  std::size_t finished = 0;

  struct Pending {
    std::size_t index;
    SweepCell cell;
    std::string key, path;
    Vehicle vehicle;
    Road road;
    Case c;
  };
  RunControl control = options.budget;
  control.stop = options.stop;
  auto worker = [&] {
    std::vector<Pending> todo;
    std::vector<double> values;
    auto finish = [&](std::size_t index, SweepCell&& cell, bool cached) {
      cell.from_cache = cached;
      std::lock_guard<std::mutex> lock(mutex);
      result.cells[index] = std::move(cell);
      result.done[index] = true;
      ++(cached ? result.cached : result.computed);
      ++finished;
      if (options.progress) options.progress(finished, mine.size());
    };
    for (;;) {
      if (failed.load() || (options.stop && options.stop->load())) return;
      const std::size_t u = next.fetch_add(1);
      if (u >= units.size()) return;
      todo.clear();
      for (const std::size_t index : units[u]) {
        Pending p{index, {}, {}, {}, {}, {}, {}};
        cell_inputs(inputs, index, p.vehicle, p.road, p.c, values);
        p.cell.values = values;
        p.key = cell_key(p.vehicle, p.road, inputs.law, inputs.solver, p.c, options.cache_salt);
        p.path = options.cache_dir.empty() ? "" : cache_path(options.cache_dir, p.key);
        if (!p.path.empty() && load_cell(p.path, p.key, p.cell)) {
          finish(index, std::move(p.cell), true);
        } else {
          todo.push_back(std::move(p));
        }
      }
      if (todo.empty()) continue;
      std::vector<CaseResult> rs;
      std::size_t bad = 0;
      try {
        if (todo.size() == 1) {
          rs.push_back(run_case(todo[0].vehicle, todo[0].road, inputs.law, inputs.solver, todo[0].c,
                                control));
        } else {
          std::vector<Case> cases;
          for (const Pending& p : todo) cases.push_back(p.c);
          rs = detail::run_maccormack_batch(todo[0].vehicle, todo[0].road, inputs.law,
                                            inputs.solver, cases, bad, control);
        }
      } catch (const core::Interrupted&) {
        return;  // the cells in hand stay undone: result.interrupted
      } catch (const SolverError& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) {
          error = std::make_exception_ptr(SolverError(std::string(e.what()) + " (sweep cell " +
                                                      describe(inputs.axes, todo[bad].cell.values) +
                                                      ")"));
        }
        failed = true;
        return;
      }
      for (std::size_t i = 0; i < todo.size(); ++i) {
        Pending& p = todo[i];
        const CaseResult& r = rs[i];
        p.cell.phase = r.phase;
        p.cell.growth_ratio = r.growth_ratio;
        p.cell.final_amplitude_m = r.final_amplitude_m;
        p.cell.half_amplitude_time_s = r.half_amplitude_time_s;
        p.cell.steps = r.stats.steps;
        p.cell.cell_updates = r.stats.cell_updates;
        p.cell.wall_s = r.stats.wall_s;
        if (!p.path.empty()) store_cell(p.path, p.key, p.cell);
        finish(p.index, std::move(p.cell), false);
      }
    }
  };

  int jobs = options.jobs > 0 ? options.jobs : available_cpus();
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(units.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  result.interrupted = finished < mine.size();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace washboard::sim
