// Interruption: SIGINT or SIGTERM asks every long loop to stop, and the command to exit with
// status 130 having written nothing half-done (docs/architecture.md §10).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace washboard::core {

// A computation given up at a stop request (SIGINT, SIGTERM): exit status 130. Finished
// sweep cells stay in the cache, so the same command resumes.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Set by SIGINT/SIGTERM once install_interrupt_handlers() ran; long stages poll it, and
// every command looks at it once more before it writes anything (throw_if_interrupted).
const std::atomic<bool>& interrupt_flag();

// The first signal sets the flag; a second one ends the process as if no handler were
// installed (for a loop that does not poll, or a user who will not wait).
void install_interrupt_handlers();

void throw_if_interrupted();  // throws Interrupted if the flag is set

// Throws Interrupted("<what> was interrupted") when `stop` is set: for the stages that are
// given their stop request (fit, profile), so that tests can pass their own flag.
inline void throw_if_stopped(const std::atomic<bool>* stop, const char* what) {
  if (stop && stop->load(std::memory_order_relaxed)) {
    throw Interrupted(std::string(what) + " was interrupted");
  }
}

}  // namespace washboard::core
