// Seeded standard normal deviates, the same on every platform: a generator's raw 64-bit
// stream (the standard fixes std::mt19937_64's output, not its distributions'), its 53 high
// bits as a uniform, Box–Muller. The three users draw the numbers they always drew, so each
// keeps its engine and its uniform's offset (a different offset is a different sequence):
//
//   fit/synthetic.cpp (the synthetic data's noise)  Xoshiro256ss, UniformOffset::kHalf, one()
//   fit/law_samples.cpp (laws from a covariance)    std::mt19937_64, UniformOffset::kHalf, pair()
//   sim/road_profile.cpp (random roughness)         std::mt19937_64, UniformOffset::kOne, pair()
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace washboard::core {

// xoshiro256** (Blackman and Vigna), its state seeded by splitmix64 from one 64-bit seed.
class Xoshiro256ss {
 public:
  using result_type = std::uint64_t;
  explicit Xoshiro256ss(std::uint64_t seed);
  std::uint64_t next();
  std::uint64_t operator()() { return next(); }

 private:
  std::uint64_t s_[4];
};

// Where the uniform from k, the 53 high bits, lies: (k + 0.5) 2^-53 is in (0, 1) and
// symmetric about 1/2; (k + 1) 2^-53 is in (0, 1]. Neither is 0, so log() is finite.
enum class UniformOffset { kHalf, kOne };

template <class Engine>
class NormalDeviates {
 public:
  NormalDeviates(std::uint64_t seed, UniformOffset offset)
      : engine_(seed), offset_(offset == UniformOffset::kHalf ? 0.5 : 1.0) {}

  double uniform() { return (static_cast<double>(engine_() >> 11) + offset_) * 0x1p-53; }

  // Two independent deviates from two uniforms: r cos φ and r sin φ.
  void pair(double& a, double& b) {
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * std::numbers::pi * uniform();
    a = r * std::cos(phi);
    b = r * std::sin(phi);
  }

  // One deviate from two uniforms, r cos φ (the partner r sin φ is not drawn).
  double one() {
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    return r * std::cos(2.0 * std::numbers::pi * uniform());
  }

  Engine& engine() { return engine_; }

 private:
  Engine engine_;
  double offset_;
};

}  // namespace washboard::core
