// The sweep's progress on stderr.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <utility>

namespace washboard::app {

// One line, rewritten in place: cells done, rate, ETA.
class ProgressLine {
 public:
  explicit ProgressLine(std::string stage) : stage_(std::move(stage)), start_(clock::now()) {}
  // At most five times a second, and always for the last cell (which ends the line).
  void update(std::size_t done, std::size_t total);

 private:
  using clock = std::chrono::steady_clock;
  std::string stage_;
  clock::time_point start_;
  double last_ = -1;
};

}  // namespace washboard::app
