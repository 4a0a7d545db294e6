// Figure rendering at 1600x1200: context made once (outside the timing), then each figure
// built, laid out, rasterised and read back; PNG encoding measured separately.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>
#include <vector>

#include "core/memory_tuning.h"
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

// The measure: one figure drawn, read back and encoded as PNG (no file).
void BM_FigurePng(benchmark::State& state, std::string name) {
  shared_gl_context();
  render_sample(name, kSize);
  for (auto _ : state) benchmark::DoNotOptimize(render_sample(name, kSize).png_bytes("bench"));
  state.SetLabel(name);
}

// Every sample figure drawn and encoded as PNG, shared among `threads` threads, each in its
// own GL context (render::GlLease): the report's "figures and page" stage in miniature.
void BM_AllFigures(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const std::vector<std::string> names = sample_names();
  for (const std::string& name : names) render_sample(name, kSize);  // contexts, glyphs warm
  for (auto _ : state) {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < names.size();)
        benchmark::DoNotOptimize(render_sample(names[i], kSize).png_bytes("bench"));
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  state.counters["figures"] = static_cast<double>(names.size());
}

void BM_WritePng(benchmark::State& state) {
  const Image im = render_sample("consolidation", kSize);
  for (auto _ : state) im.write_png("/tmp/washboard_bench_render.png", "bench");
}

const bool registered = [] {
  washboard::core::keep_freed_memory();  // as the program's main does
  for (const std::string& name : sample_names())
    benchmark::RegisterBenchmark(("BM_Figure/" + name).c_str(), BM_Figure, name)
        ->Unit(benchmark::kMillisecond);
  for (const std::string& name : sample_names())
    benchmark::RegisterBenchmark(("BM_FigurePng/" + name).c_str(), BM_FigurePng, name)
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_WritePng/1600x1200", BM_WritePng)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_AllFigures", BM_AllFigures)
      ->Arg(1)
      ->Arg(2)
      ->Arg(3)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
