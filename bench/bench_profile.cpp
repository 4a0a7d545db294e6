#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "profile/analysis.h"
#include "profile/profile_data.h"

using namespace washboard::profile;

namespace {

// 100 000 points every 0.05 m (5 km): a rough road (random walk, about ISO class C) with a
// washboard of pitch 0.7 m, as a profilometer writes it (m, mm, a header).
const std::string& profile_text() {
  static const std::string text = [] {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> step(0, 0.9e-3);
    std::string t = "distance_m height_mm\n";
    char line[64];
    double z = 0;
    for (int i = 0; i < 100000; ++i) {
      const double x = 0.05 * i;
      std::snprintf(line, sizeof line, "%.4f %.5f\n", x,
                    1e3 * (z + 8e-3 * std::sin(2 * std::numbers::pi * x / 0.7)));
      t += line;
      z += step(rng);
    }
    return t;
  }();
  return text;
}

const std::string& profile_file() {
  static const std::string path = [] {
    const auto p = std::filesystem::temp_directory_path() /
                   ("washboard-bench-profile-" + std::to_string(::getpid()) + ".txt");
    std::ofstream(p) << profile_text();
    return p.string();
  }();
  return path;
}

}  // namespace

// Reading the file (chunks, line limit, parse, spacing check).
void BM_ProfileRead100k(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(read_profile(profile_file()));
}
BENCHMARK(BM_ProfileRead100k)->Unit(benchmark::kMillisecond);

// RMS, Welch PSD, dominant wavelength, ISO 8608 class, IRI.
void BM_ProfileAnalyse100k(benchmark::State& state) {
  const ProfileData d = read_profile(profile_file());
  for (auto _ : state) benchmark::DoNotOptimize(analyse_profile(d, {}));
}
BENCHMARK(BM_ProfileAnalyse100k)->Unit(benchmark::kMillisecond);

// Target: under 50 ms. What `washboard profile` computes before drawing: read, analyse,
// profile.json text (the figures are drawn by render/, benchmarked in bench_render).
void BM_ProfileCommand100k(benchmark::State& state) {
  for (auto _ : state) {
    const ProfileData d = read_profile(profile_file());
    benchmark::DoNotOptimize(to_json_text(analyse_profile(d, {})));
  }
}
BENCHMARK(BM_ProfileCommand100k)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::filesystem::remove(profile_file());
  return 0;
}
