// The report's contact stage (docs/model.md §2.12; pipeline/contact.cpp): the paper's two cases
// and the phase map's column at λ = 1.02 m (8 of its 32 dampings), each with bilateral and with
// unilateral contact on the characteristics solver, 300 s on 64 cells per wavelength: 20 runs,
// no cache. Argument: jobs. Besides wall time the benchmark reports `cpu_s` (process CPU
// time, all threads): on a machine shared with other work the wall figure understates what 2
// free cores do, the CPU one does not. Second argument 1: the reduced report's design (60 s on
// 32 cells, 3 dampings of its 4 x 3 map; tests/reduced_report.h).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/process_cpu.h"
#include "config/config.h"
#include "core/file_cache.h"
#include "pipeline/contact.h"
#include "report/facts.h"

namespace wa = washboard::app;
namespace wr = washboard::report;

using washboard::bench::process_cpu_s;

namespace {

void BM_ContactStage(benchmark::State& state) {
  std::vector<std::string> overrides;
  if (state.range(1) == 1) {
    overrides = {"contact={duration_s=60.0, cells=32, dampings=3, outputs=12}",
                 "sweep={method=\"quasi-static\", wavelength_m={from=0.5, to=2.0, count=4}, "
                 "damping_kg_s={from=1e4, to=1e5, count=3, spacing=\"log\"}}"};
  }
  const wa::Config config = wa::load_config("", overrides);
  const washboard::core::FileCache no_cache("");
  double cpu_s = 0;
  long long updates = 0;
  for (auto _ : state) {
    wr::Facts data;
    // The column's axes as the sweeps stage leaves them (its labels are not read for the cost).
    for (const auto& axis : config.sweep.axes) {
      data.sweep_height.parameters.push_back(axis.parameter);
      data.sweep_height.axis_values.push_back(axis.values);
    }
    const double cpu0 = process_cpu_s();
    wa::stage_contact(data, config, no_cache, static_cast<int>(state.range(0)));
    cpu_s += process_cpu_s() - cpu0;
    for (const auto* list : {&data.contact.cases, &data.contact.column})
      for (const wr::ContactRun& r : *list)
        updates += r.bilateral.result.stats.cell_updates + r.unilateral.result.stats.cell_updates;
    double last = data.contact.cases.back().unilateral.result.growth_ratio;
    benchmark::DoNotOptimize(last);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cpu_s"] = cpu_s / n;
  state.counters["cell_updates"] = static_cast<double>(updates) / n;
}
BENCHMARK(BM_ContactStage)
    ->Args({2, 0})
    ->Args({1, 0})
    ->Args({2, 1})
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
