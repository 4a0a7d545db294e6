// Figure rendering at 1600x1200: context made once (outside the timing), then each figure
// built, laid out, rasterised and read back; PNG encoding measured separately.
#include <benchmark/benchmark.h>

#include "render/gl_context.h"
#include "render_samples/render_samples.h"

using namespace washboard::render;

namespace {

const FigureSize kSize{1600, 1200, 0};

void BM_Figure(benchmark::State& state, std::string name) {
  shared_gl_context();
  render_sample(name, kSize);  // warm the glyph cache and target, as a report run would
  for (auto _ : state) benchmark::DoNotOptimize(render_sample(name, kSize));
  state.SetLabel(name);
}

void BM_WritePng(benchmark::State& state) {
  const Image im = render_sample("consolidation", kSize);
  for (auto _ : state) im.write_png("/tmp/washboard_bench_render.png", "bench");
}

const bool registered = [] {
  for (const std::string& name : sample_names())
    benchmark::RegisterBenchmark(("BM_Figure/" + name).c_str(), BM_Figure, name)
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_WritePng/1600x1200", BM_WritePng)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
