// `washboard sim`'s progress on stderr: the road time each running case has reached, one
// line rewritten in place every few seconds, from a thread of its own. It only reads what
// the solvers store (sim::RunControl::road_time_s), so the results never depend on it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace washboard::app {

class RunProgress {
 public:
  // One slot per case (its name and road time [s]); prints only when `enabled`. The first
  // line comes after `period`, so a run shorter than that prints nothing. `log_lines`: each
  // report a line of its own (for a log, which a line rewritten in place would fill with
  // carriage returns), instead of one line rewritten in place (for a terminal).
  RunProgress(std::vector<std::string> names, double duration_s, bool enabled,
              std::chrono::milliseconds period = std::chrono::milliseconds(2000),
              bool log_lines = false);
  ~RunProgress();  // stops the thread; a line that was printed is ended
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

  // Where case i's solver stores its road time, and that it has finished.
  std::atomic<double>* road_time(std::size_t i) { return &slots_[i].road_time_s; }
  void finished(std::size_t i) { slots_[i].done.store(true, std::memory_order_relaxed); }

 private:
  struct Slot {
    std::atomic<double> road_time_s{0};
    std::atomic<bool> done{false};
  };
  void loop(std::chrono::milliseconds period);
  void print();

  std::vector<std::string> names_;
  std::unique_ptr<Slot[]> slots_;
  double duration_s_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false, printed_ = false, log_lines_ = false;
  std::thread thread_;
};

}  // namespace washboard::app
