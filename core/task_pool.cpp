#include "core/task_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "core/interrupt.h"

namespace washboard::core {

void run_parallel(std::vector<std::function<void()>>& tasks, int jobs) {
  if (jobs <= 0) jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < tasks.size();) {
      if (interrupt_flag().load()) return;
      try {
        tasks[i]();
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < n; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  if (interrupt_flag().load()) throw Interrupted("interrupted before the work was done");
}

}  // namespace washboard::core
