// Road-model throughput (the README's speed targets): maccormack >= 1e8 cell updates/s on one core
// at 64 cells; quasi-static, lambda = 1 m, 1 h of road time, 128 cells, under 10 ms. Memory per
// case is the state (7 (N + 2) doubles for maccormack, 12 N for quasi-static) plus K + 1 samples
// and the requested snapshots: nothing grows with the number of steps.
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
    benchmark::DoNotOptimize(r.amplitude_m.back());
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

void BM_QuasiStatic1h(benchmark::State& state) {
  for (auto _ : state) {
    const ws::CaseResult r =
        run(ws::Method::kQuasiStatic, static_cast<int>(state.range(0)), 3600.0, 2e4);
    benchmark::DoNotOptimize(r.amplitude_m.back());
    state.counters["steps"] = static_cast<double>(r.stats.steps);
  }
}
BENCHMARK(BM_QuasiStatic1h)->Arg(128)->Unit(benchmark::kMillisecond);

// The paper's Fig. 9 case with the reference solver, 1 h: the full cost of one case.
void BM_MacCormack1h(benchmark::State& state) {
  for (auto _ : state) {
    const ws::CaseResult r = run(ws::Method::kMacCormack, 64, 3600.0, 2e4);
    benchmark::DoNotOptimize(r.amplitude_m.back());
    state.counters["cell_updates_per_s"] = r.stats.cell_updates / r.stats.wall_s;
  }
}
BENCHMARK(BM_MacCormack1h)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
