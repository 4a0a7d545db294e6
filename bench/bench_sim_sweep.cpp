// Sweep throughput (issue 5 targets, on this 2-core machine):
//   quasi-static, 32 x 32 cells of 1 h each (the paper's Fig. 8 grid): under 5 s;
//   maccormack: at least 2.5e8 cell updates/s over the sweep on 2 jobs;
//   scaling from 1 to 2 jobs: at least 1.8x.
// The argument is the number of jobs. Besides wall time each benchmark reports
// `cpu_s` (process CPU time, all threads) and `updates_per_cpu_s`: on a machine shared with
// other work the wall figures understate what 2 free cores do, the CPU ones do not.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench/process_cpu.h"
#include "sim/sweep.h"

namespace ws = washboard::sim;

using washboard::bench::process_cpu_s;

namespace {

std::vector<double> linear(double from, double to, int count) {
  std::vector<double> v;
  for (int i = 0; i < count; ++i) v.push_back(from + (to - from) * i / (count - 1));
  return v;
}

std::vector<double> logarithmic(double from, double to, int count) {
  std::vector<double> v;
  for (int i = 0; i < count; ++i) {
    v.push_back(std::exp(std::log(from) + (std::log(to) - std::log(from)) * i / (count - 1)));
  }
  return v;
}

// The paper's Fig. 8 plane (samples/paper.toml's [sweep]), n x n cells, on the default grid
// rule (64 cells per wavelength and per resonance wavelength: 64 to 208 cells).
ws::SweepInputs fig8(ws::Method method, int n, double duration_s) {
  ws::SweepInputs in;
  in.solver.method = method;
  in.solver.duration_s = duration_s;
  in.axes = {{"wavelength_m", linear(0.4, 2.0, n)}, {"damping_kg_s", logarithmic(5e3, 2e5, n)}};
  return in;
}

void run(benchmark::State& state, const ws::SweepInputs& in) {
  ws::SweepOptions options;
  options.jobs = static_cast<int>(state.range(0));
  long long updates = 0;
  double cpu_s = 0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_s();
    const ws::SweepResult r = ws::run_sweep(in, options);
    cpu_s += process_cpu_s() - cpu0;
    for (const auto& c : r.cells) updates += c.cell_updates;
    double last =
        r.cells.back().growth_ratio;  // a mutable copy: DoNotOptimize(const&) is deprecated
    benchmark::DoNotOptimize(last);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cpu_s"] = cpu_s / n;
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
  state.counters["updates_per_cpu_s"] = static_cast<double>(updates) / cpu_s;
}

void BM_SweepQuasiStatic32x32(benchmark::State& state) {
  run(state, fig8(ws::Method::kQuasiStatic, 32, 3600.0));
}
BENCHMARK(BM_SweepQuasiStatic32x32)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kSecond);

// The report's onset map (docs/model.md §3.5; issue 31 target: under 2 s on 2 jobs): the
// paper's lambda = 1 m over b = 5e3 .. 2e5 kg/s (32, log, slowest) x v = 2 .. 25 m/s (32,
// linear), quasi-static, 1 h, the default grid rule (64 cells per wavelength and per resonance
// wavelength 2 pi v / omega0: 512 cells at 2 m/s, 64 from 6.3 m/s up). Second argument: the
// reading of c's argument (0 height, 1 settlement).
void BM_OnsetMap32x32(benchmark::State& state) {
  ws::SweepInputs in;
  in.solver.method = ws::Method::kQuasiStatic;
  in.solver.duration_s = 3600.0;
  in.base.wavelength_m = 1.0;
  in.road.softness_argument =
      state.range(1) == 0 ? ws::SoftnessArgument::kHeight : ws::SoftnessArgument::kSettlement;
  in.axes = {{"damping_kg_s", logarithmic(5e3, 2e5, 32)}, {"speed_m_s", linear(2.0, 25.0, 32)}};
  run(state, in);
}
BENCHMARK(BM_OnsetMap32x32)
    ->Args({2, 0})
    ->Args({2, 1})
    ->Args({1, 0})
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// 8 x 8 cells of 20 s of road time: about 1.5e8 cell updates, a few seconds a job.
void BM_SweepMacCormack8x8(benchmark::State& state) {
  run(state, fig8(ws::Method::kMacCormack, 8, 20.0));
}
BENCHMARK(BM_SweepMacCormack8x8)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kSecond);

// 4 wavelengths x 8 dampings: every grid (wavelength) shared by 8 cells, as the MacCormack
// sweep batches them.
void BM_SweepMacCormack4x8(benchmark::State& state) {
  ws::SweepInputs in = fig8(ws::Method::kMacCormack, 8, 20.0);
  in.axes[0].values = linear(0.4, 2.0, 4);
  run(state, in);
}
BENCHMARK(BM_SweepMacCormack4x8)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
