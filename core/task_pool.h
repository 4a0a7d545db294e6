// A small task runner for independent stage work (cases, checks).
#pragma once

#include <functional>
#include <vector>

namespace washboard::core {

// Runs the tasks on up to `jobs` threads (0: all cores), each task once. After all have
// finished, rethrows the first exception in task order, so that no thread outlives the
// call and the error reported does not depend on scheduling. Tasks not yet started when
// SIGINT/SIGTERM arrives are skipped, and Interrupted is thrown.
void run_parallel(std::vector<std::function<void()>>& tasks, int jobs);

}  // namespace washboard::core
