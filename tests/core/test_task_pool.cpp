// core::run_parallel and core::run_tasks: every task once, stop flags, the order of errors.
#include "catch.h"

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/task_pool.h"

namespace wc = washboard::core;

TEST_CASE("task pool: every task runs once, whatever the number of threads", "[core]") {
  for (int jobs : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(50);
    const bool all =
        wc::run_tasks(runs.size(), [&](std::size_t i) { ++runs[i]; }, {jobs, nullptr, false});
    CHECK(all);
    for (const auto& r : runs) CHECK(r.load() == 1);
  }
}

TEST_CASE("task pool: a set stop flag starts no task and says so", "[core]") {
  const std::atomic<bool> stop{true};
  std::atomic<int> runs{0};
  CHECK_FALSE(wc::run_tasks(10, [&](std::size_t) { ++runs; }, {2, &stop, false}));
  CHECK(runs == 0);
  std::vector<std::function<void()>> tasks(3, [&] { ++runs; });
  CHECK_THROWS_AS(wc::run_parallel(tasks, 2, &stop), wc::Interrupted);
  CHECK(runs == 0);
}

TEST_CASE("task pool: the error of the lowest task is rethrown, after all have finished",
          "[core]") {
  std::atomic<int> runs{0};
  auto task = [&](std::size_t i) {
    ++runs;
    if (i == 3 || i == 7) throw std::runtime_error("task " + std::to_string(i));
  };
  try {
    wc::run_tasks(10, task, {1, nullptr, false});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "task 3");
  }
  CHECK(runs == 10);  // without stop_on_error every task still ran
  runs = 0;
  CHECK_THROWS_WITH(wc::run_tasks(10, task, {1, nullptr, true}), "task 3");
  CHECK(runs == 4);  // one thread: tasks 0..3, then no new task after the error
}
