// The one task pool: independent pieces of work (cases, checks, sweep cells) on a few
// threads, none of which outlives the call.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/interrupt.h"

namespace washboard::core {

// The CPUs this process may run on (its affinity mask: what Slurm, cgroups or mpirun's
// binding allow), not all the machine's: the default number of jobs.
int available_cpus();

struct TaskPoolOptions {
  int jobs = 0;                             // threads; 0: available_cpus()
  const std::atomic<bool>* stop = nullptr;  // once it reads true, no task starts
  bool stop_on_error = false;               // once a task has thrown, no task starts
};

// Runs task(0) ... task(count - 1), each at most once, the next free thread taking the next
// index (tasks differ in cost). After every thread has finished, rethrows the exception of
// the lowest index that threw. Returns whether every task ran (false: stopped).
bool run_tasks(std::size_t count, const std::function<void(std::size_t)>& task,
               const TaskPoolOptions& options);

// Runs every task on up to `jobs` threads (0: available_cpus()), each once, then rethrows
// the first exception in task order, so that the error reported does not depend on
// scheduling. Tasks not yet started when *stop (default: SIGINT/SIGTERM) reads true are
// skipped, and Interrupted is thrown.
void run_parallel(std::vector<std::function<void()>>& tasks, int jobs,
                  const std::atomic<bool>* stop = &interrupt_flag());

}  // namespace washboard::core
