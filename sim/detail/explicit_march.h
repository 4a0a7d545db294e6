// The explicit schemes' walk through a run's events (MacCormack for one vehicle and for a
// mixture, heun-central): one loop, so that the three land on the events, look at their
// state and see a stop request alike. Not part of the public interface.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/detail/model.h"

namespace washboard::sim::detail {

// What a scheme gives the march:
//   void steps(double dt, long long count)  advance `count` steps of dt
//   double worst()                          largest |value| of the state, infinity for NaN
//   const double* H(), const double* Z()    the N cells of H and of the (first) vehicle's Z
//   const char* blown_up(bool finite)       why a state beyond kAbsurd (or NaN) is a blow-up
//
// The march takes equal steps no longer than dt_max that land exactly on each event, in
// chunks of at most `check_every` steps (64 while the recorder watches G, so that the time G
// halves is found at a few hundredths of a second); after each chunk the state is checked,
// the stop flag read and G watched; at each event the profiles are recorded. Checking after
// every step would cost more than the step, and a blow-up of a stable scheme is still caught
// long before NaN is everywhere. Returns the steps taken.
template <class Scheme>
long long march_explicit(const char* scheme, const Model& model, const RunControl& control,
                         Recorder& recorder, double dt_max, long long check_every, Scheme& s) {
  constexpr long long kWatchEvery = 64;
  const std::vector<double>& events = recorder.event_times();
  double t = 0;
  long long steps = 0;
  for (std::size_t e = 0; e < events.size(); ++e) {
    const double span = events[e] - t;
    const long long count = std::max(1LL, static_cast<long long>(std::ceil(span / dt_max)));
    const double dt = span / count;
    for (long long done = 0; done < count;) {
      const long long chunk = std::min(
          recorder.watching() ? std::min(kWatchEvery, check_every) : check_every, count - done);
      s.steps(dt, chunk);
      done += chunk;
      steps += chunk;
      const double worst = s.worst();
      if (!(worst <= kAbsurd)) {
        throw_unstable(scheme, t + done * dt, steps, model, s.blown_up(std::isfinite(worst)));
      }
      check_stop(control, scheme, t + done * dt, model);
      if (done < count) recorder.watch(t + done * dt, s.H());
    }
    t = events[e];
    recorder.record(e, s.H(), s.Z());
  }
  return steps;
}

// How often a scheme of `per_step` cell updates a step checks its state: every
// kCellUpdatesPerCheck updates (about 10 ms of work, where a stop request is seen), at most
// every 1024 steps.
inline long long check_interval(long long per_step) {
  return std::clamp<long long>(kCellUpdatesPerCheck / per_step, 1, 1024);
}

}  // namespace washboard::sim::detail
