// Road-model throughput (the README's speed targets): maccormack >= 1e8 cell updates/s on one core
// at 64 cells; quasi-static, lambda = 1 m, 1 h of road time, 128 cells, under 10 ms. Memory per
// case is the state (7 (N + 2) doubles for maccormack, 18 N for quasi-static) plus K + 1 samples
// and the requested snapshots: nothing grows with the number of steps. A rough 20 m road:
// quasi-static 1 h under 1 s, MacCormack at the one-wavelength run's cell-update rate.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim/detail/maccormack_kernel.h"
#include "sim/detail/model.h"
#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

ws::CaseResult run(ws::Method method, int cells, double duration_s, double damping_kg_s) {
  ws::SolverOptions o;
  o.method = method;
  o.grid = ws::Grid::kPerWavelength;  // the counts the benchmarks name
  o.cells = cells;
  o.duration_s = duration_s;
  return ws::run_case({}, {}, {}, o, {"bench", 1.0, damping_kg_s, {}});
}

// Whole run_case, 60 s of road time (76 800 steps at 64 cells).
void BM_MacCormack(benchmark::State& state) {
  long long updates = 0;
  for (auto _ : state) {
    const ws::CaseResult r =
        run(ws::Method::kMacCormack, static_cast<int>(state.range(0)), 60.0, 2e4);
    updates += r.stats.cell_updates;
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
  }
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MacCormack)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

// The step loop alone, each build of the kernel: "before" (baseline SSE2) and "after" (AVX2).
void kernel_bench(benchmark::State& state, ws::detail::MacCormackKernel kernel) {
  namespace d = ws::detail;
  const d::Model m = d::make_model({}, {}, {}, {}, {"bench", 1.0, 2e4, {}});
  const int n = m.cells;
  d::MacCormackStorage storage(m.H0);
  const d::MacCormackArrays a = storage.arrays();
  const double dt = 0.5 * m.dx;
  const d::MacCormackConstants k{dt, 0.5, 2 * m.gamma, m.gamma, m.softness};
  constexpr long long kSteps = 1024;
  for (auto _ : state) {
    kernel(a, k, kSteps);
    benchmark::DoNotOptimize(storage.v.data());
  }
  state.counters["cell_updates_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kSteps * n, benchmark::Counter::kIsRate);
}
void BM_KernelBaseline(benchmark::State& state) {
  kernel_bench(state, &ws::detail::maccormack_steps_baseline);
}
void BM_KernelDispatched(benchmark::State& state) {
  kernel_bench(state, ws::detail::maccormack_kernel());
  state.SetLabel(ws::detail::maccormack_kernel() == &ws::detail::maccormack_steps_baseline
                     ? "baseline"
                     : "avx2");
}
BENCHMARK(BM_KernelBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelDispatched)->Unit(benchmark::kMicrosecond);
// Unilateral contact (docs/model.md §2.11): the same loops with a compare and a select a cell
// and stage, on fig9's state (the tyre leaves the road within the first steps).
void BM_KernelUnilateral(benchmark::State& state) {
  kernel_bench(state, ws::detail::maccormack_unilateral_kernel());
}
BENCHMARK(BM_KernelUnilateral)->Unit(benchmark::kMicrosecond);

void BM_QuasiStatic1h(benchmark::State& state) {
  for (auto _ : state) {
    const ws::CaseResult r =
        run(ws::Method::kQuasiStatic, static_cast<int>(state.range(0)), 3600.0, 2e4);
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
    state.counters["steps"] = static_cast<double>(r.stats.steps);
  }
}
BENCHMARK(BM_QuasiStatic1h)->Arg(128)->Unit(benchmark::kMillisecond);

// One cell of the report's phase maps: 1 h on the default grid rule (64 cells per wavelength
// and per resonance wavelength: 104, 136 and 200 cells), b = 2e4 kg/s, the wavelength in cm.
// The long wavelengths cost most: their start-up transient, where the contact patches' edges
// cross cells again and again, keeps DP5 for the whole run.
void BM_QuasiStatic1hMapCell(benchmark::State& state) {
  ws::SolverOptions o;
  o.method = ws::Method::kQuasiStatic;
  o.duration_s = 3600.0;
  const double wavelength_m = static_cast<double>(state.range(0)) / 100.0;
  for (auto _ : state) {
    const ws::CaseResult r = ws::run_case({}, {}, {}, o, {"bench", wavelength_m, 2e4, {}});
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
    state.counters["steps"] = static_cast<double>(r.stats.steps);
  }
}
BENCHMARK(BM_QuasiStatic1hMapCell)->Arg(100)->Arg(130)->Arg(190)->Unit(benchmark::kMillisecond);

// The scheme along the characteristics (docs/model.md §2.11), 60 s of fig9 on the default grid
// (104 cells, dt = dx: 62 400 steps), bilateral (0) and unilateral (1) contact; beside it
// MacCormack on the same grid (Courant 0.5: 124 800 steps).
void BM_Characteristics(benchmark::State& state) {
  ws::SolverOptions o;
  o.method = state.range(0) == 2 ? ws::Method::kMacCormack : ws::Method::kCharacteristics;
  o.duration_s = 60.0;
  ws::Vehicle vehicle;
  if (state.range(0) == 1) vehicle.contact = ws::Contact::kUnilateral;
  long long updates = 0;
  for (auto _ : state) {
    const ws::CaseResult r = ws::run_case(vehicle, {}, {}, o, {"bench", 1.0, 2e4, {}});
    updates += r.stats.cell_updates;
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
  }
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Characteristics)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The paper's Fig. 9 case with the reference solver, 1 h: the full cost of one case.
void BM_MacCormack1h(benchmark::State& state) {
  for (auto _ : state) {
    const ws::CaseResult r = run(ws::Method::kMacCormack, 64, 3600.0, 2e4);
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
    state.counters["cell_updates_per_s"] = r.stats.cell_updates / r.stats.wall_s;
  }
}
BENCHMARK(BM_MacCormack1h)->Iterations(1)->Unit(benchmark::kSecond);

// A 20 m loop from ISO 8608 class-B roughness (band 0.25 .. 2 m, 64 cells per 0.25 m: 5120
// cells), the paper's vehicle and Table 1: the target is 1 h quasi-static under 1 s
// on one core, and MacCormack at the cell-update rate of the one-wavelength run.
ws::Road rough_road() {
  ws::Road road;
  road.initial = ws::RoadInitial::kRandom;
  road.length_m = 20.0;
  road.roughness.gd_n0_m3 = 64e-6;
  road.roughness.seed = 7;
  road.n_min_cycles_per_m = 0.5;
  road.n_max_cycles_per_m = 4.0;
  return road;
}

void BM_RoughRoadQuasiStatic1h(benchmark::State& state) {
  ws::SolverOptions o;
  o.method = ws::Method::kQuasiStatic;
  for (auto _ : state) {
    const ws::CaseResult r = ws::run_case({}, rough_road(), {}, o, {"rough", 0.0, 2e4, {}});
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
    state.counters["cells"] = static_cast<double>(r.spectra.n_cycles_per_m.size() * 2);
    state.counters["steps"] = static_cast<double>(r.stats.steps);
  }
}
BENCHMARK(BM_RoughRoadQuasiStatic1h)->Unit(benchmark::kMillisecond);

void BM_RoughRoadMacCormack(benchmark::State& state) {
  ws::SolverOptions o;
  o.duration_s = 5.0;
  long long updates = 0;
  for (auto _ : state) {
    const ws::CaseResult r = ws::run_case({}, rough_road(), {}, o, {"rough", 0.0, 2e4, {}});
    updates += r.stats.cell_updates;
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
  }
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RoughRoadMacCormack)->Unit(benchmark::kMillisecond);

// Mixed traffic (model.md §2.9): the paper's car and `classes - 1` copies of it 20 % faster,
// equal shares, 64 cells per wavelength; a class-cell update is one class's Z, Y on a cell.
ws::CaseResult run_traffic(ws::Method method, int classes, double duration_s) {
  std::vector<ws::VehicleClass> traffic(classes);
  for (int i = 0; i < classes; ++i) {
    traffic[i].share = 1.0 / classes;
    if (i > 0) traffic[i].vehicle.speed_m_s = 12.0;
  }
  ws::SolverOptions o;
  o.method = method;
  o.grid = ws::Grid::kPerWavelength;
  o.duration_s = duration_s;
  return ws::run_traffic(traffic, {}, o, {"bench", 1.0, 2e4, {}});
}

void BM_TrafficMacCormack(benchmark::State& state) {
  long long updates = 0;
  for (auto _ : state) {
    const ws::CaseResult r =
        run_traffic(ws::Method::kMacCormack, static_cast<int>(state.range(0)), 60.0);
    updates += r.stats.cell_updates;
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
  }
  state.counters["class_cell_updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrafficMacCormack)->Arg(2)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_TrafficQuasiStatic1h(benchmark::State& state) {
  for (auto _ : state) {
    const ws::CaseResult r =
        run_traffic(ws::Method::kQuasiStatic, static_cast<int>(state.range(0)), 3600.0);
    double last = r.amplitude_m.back();  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
    state.counters["steps"] = static_cast<double>(r.stats.steps);
  }
}
BENCHMARK(BM_TrafficQuasiStatic1h)->Arg(2)->Arg(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
