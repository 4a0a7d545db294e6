#include <benchmark/benchmark.h>

#include <filesystem>

#include "fit/consolidation_data.h"
#include "fit/fit.h"
#include "fit/synthetic.h"

using namespace washboard::fit;

namespace {

const Dataset& shipped() {
  static const Dataset d = read_consolidation_csv(
      (std::filesystem::path(WASHBOARD_SOURCE_DIR) / "samples" / "consolidation_synthetic.csv")
          .string());
  return d;
}

FitOptions only(std::vector<std::string> methods, int realisations = 0) {
  FitOptions o;
  o.methods = std::move(methods);
  o.monte_carlo_realisations = realisations;
  return o;
}

// Target: under 50 ms.
void BM_FitPaper(benchmark::State& state) {
  const FitOptions o = only({kMethodPaper});
  for (auto _ : state) benchmark::DoNotOptimize(fit_consolidation(shipped(), o, nullptr));
}
BENCHMARK(BM_FitPaper)->Unit(benchmark::kMillisecond);

// Paper (its starting point) plus global-ode. Target: under 1 s.
void BM_FitPaperAndGlobalOde(benchmark::State& state) {
  const FitOptions o = only({kMethodPaper, kMethodGlobalOde});
  for (auto _ : state) benchmark::DoNotOptimize(fit_consolidation(shipped(), o, nullptr));
}
BENCHMARK(BM_FitPaperAndGlobalOde)->Unit(benchmark::kMillisecond);

// The full default run: both methods and 200 Monte Carlo realisations of the recipe.
void BM_FitWithMonteCarlo200(benchmark::State& state) {
  const FitOptions o = only({kMethodPaper, kMethodGlobalOde}, 200);
  const SynthRecipe recipe;
  for (auto _ : state) benchmark::DoNotOptimize(fit_consolidation(shipped(), o, &recipe));
}
BENCHMARK(BM_FitWithMonteCarlo200)->Unit(benchmark::kMillisecond);

void BM_ReadCsv(benchmark::State& state) {
  const std::string text = synthesize_csv(SynthRecipe{});
  for (auto _ : state) benchmark::DoNotOptimize(parse_consolidation_csv(text, "synthetic.csv"));
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMicrosecond);

void BM_SynthesizeCsv(benchmark::State& state) {
  const SynthRecipe recipe;
  for (auto _ : state) benchmark::DoNotOptimize(synthesize_csv(recipe));
}
BENCHMARK(BM_SynthesizeCsv)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
