// FFTW's planner is not thread-safe (plan creation and destruction), its execution is; and
// sweeps, reports and the profile analysis make plans from several threads. Every plan in the
// program is made and destroyed holding this one lock.
#pragma once

#include <mutex>

namespace washboard::core {

inline std::mutex& fftw_planner_mutex() {
  static std::mutex m;  // one for the program: an inline function's static is shared
  return m;
}

}  // namespace washboard::core
