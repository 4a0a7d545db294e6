#include "core/task_pool.h"

#include <sched.h>

#include <algorithm>
#include <exception>
#include <thread>

namespace washboard::core {

int available_cpus() {
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

bool run_tasks(std::size_t count, const std::function<void(std::size_t)>& task,
               const TaskPoolOptions& options) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false}, stopped{false};
  auto worker = [&] {
    for (;;) {
      if (options.stop_on_error && failed.load()) return;
      if (options.stop && options.stop->load()) {
        stopped = true;
        return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const int jobs = options.jobs > 0 ? options.jobs : available_cpus();
  const int n = std::max(1, static_cast<int>(std::min<std::size_t>(jobs, count)));
  std::vector<std::thread> threads;
  for (int j = 1; j < n; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return !stopped.load() || next.load() >= count;
}

void run_parallel(std::vector<std::function<void()>>& tasks, int jobs,
                  const std::atomic<bool>* stop) {
  const bool all =
      run_tasks(tasks.size(), [&tasks](std::size_t i) { tasks[i](); }, {jobs, stop, false});
  // Also when every task ran: one of them may have given up quietly at the request.
  if (!all || (stop && stop->load())) throw Interrupted("interrupted before the work was done");
}

}  // namespace washboard::core
