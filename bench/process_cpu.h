// The CPU time of the whole process (every thread), for benchmarks that report CPU seconds
// beside wall time: a stage on 2 jobs is judged by both.
#pragma once

#include <time.h>

namespace washboard::bench {

inline double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace washboard::bench
