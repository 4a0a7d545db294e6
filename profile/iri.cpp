#include "profile/iri.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/interrupt.h"
#include "core/number_text.h"

namespace washboard::profile {

namespace {

using Matrix4 = Eigen::Matrix4d;
using Vector4 = Eigen::Vector4d;

std::string text(double v) {
  return core::formatted("%.4g", v);
}

// The car over one step dt: z' = A z + B y. With the input replaced by the profile's slope
// the states become the slopes of [sprung height, sprung velocity, unsprung height,
// unsprung velocity], and z1 - z3 is the suspension velocity over the speed.
struct Transition {
  Matrix4 st;  // exp(A dt)
  Vector4 pr;  // A^-1 (exp(A dt) - I) B: a constant input over the step
};

Transition transition(const GoldenCar& car, double dt_s) {
  Matrix4 a;
  a << 0, 1, 0, 0,                                               //
      -car.k2_per_s2, -car.c_per_s, car.k2_per_s2, car.c_per_s,  //
      0, 0, 0, 1,                                                //
      car.k2_per_s2 / car.mu, car.c_per_s / car.mu,              //
      -(car.k1_per_s2 + car.k2_per_s2) / car.mu, -car.c_per_s / car.mu;
  Vector4 b(0, 0, 0, car.k1_per_s2 / car.mu);
  Transition t;
  t.st = (a * dt_s).exp();
  t.pr = a.partialPivLu().solve((t.st - Matrix4::Identity()) * b);
  return t;
}

// Slope of the 250 mm moving average between samples i and i+1: (y[i+k] - y[i]) / (k dx).
class SmoothedSlope {
 public:
  SmoothedSlope(const std::vector<double>& y, double dx, bool periodic)
      : y_(y), periodic_(periodic) {
    k_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kIriBaseLength_m / dx)));
    base_ = static_cast<double>(k_) * dx;
  }
  // Slopes available: N - k open, N (one lap) on a loop.
  std::size_t count() const { return periodic_ ? y_.size() : y_.size() - k_; }
  double operator()(std::size_t i) const {
    const std::size_t n = y_.size();
    if (!periodic_) return (y_[i + k_] - y_[i]) / base_;
    return (y_[(i + k_) % n] - y_[i % n]) / base_;
  }

 private:
  const std::vector<double>& y_;
  bool periodic_;
  std::size_t k_ = 1;
  double base_ = 0;
};

}  // namespace

IriResult international_roughness_index(const std::vector<double>& height_m, double spacing_m,
                                        bool periodic, const GoldenCar& car,
                                        const std::atomic<bool>* stop) {
  IriResult r;
  const std::size_t n = height_m.size();
  const double length_m = spacing_m * static_cast<double>(periodic ? n : n - 1);
  if (spacing_m > kIriMaxSpacing_m) {
    r.reason = "spacing " + text(spacing_m) + " m is coarser than the " + text(kIriBaseLength_m) +
               " m moving-average base of ASTM E1926";
    return r;
  }
  if (length_m < kIriMinLength_m) {
    r.reason = "profile is " + text(length_m) + " m long; ASTM E1926 starts the car on the slope " +
               "of the first " + text(kIriLeadIn_m) + " m, so at least that is needed";
    return r;
  }
  const Transition t = transition(car, spacing_m / car.speed_m_s);
  const SmoothedSlope slope(height_m, spacing_m, periodic);
  const std::size_t lead =
      std::min(n - 1, static_cast<std::size_t>(std::lround(kIriLeadIn_m / spacing_m)));
  const double initial = (height_m[lead] - height_m[0]) / (static_cast<double>(lead) * spacing_m);
  Vector4 z(initial, 0, initial, 0);
  const std::size_t steps = slope.count();
  if (periodic) {
    const auto laps = static_cast<std::size_t>(std::ceil(kIriLoopWarmUp_m / length_m));
    for (std::size_t i = 0; i < laps * steps; ++i) {
      if (i % 65536 == 0) core::throw_if_stopped(stop, "the IRI");
      z = t.st * z + t.pr * slope(i % steps);
    }
  }
  double sum = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    if (i % 65536 == 0) core::throw_if_stopped(stop, "the IRI");
    z = t.st * z + t.pr * slope(i);
    sum += std::abs(z(0) - z(2));
  }
  r.iri_m_per_km = 1000.0 * sum / static_cast<double>(steps);
  return r;
}

}  // namespace washboard::profile
