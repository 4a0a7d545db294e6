#include "app/run_progress.h"

#include <cstdio>

namespace washboard::app {

RunProgress::RunProgress(std::vector<std::string> names, double duration_s, bool enabled,
                         std::chrono::milliseconds period, bool log_lines)
    : names_(std::move(names)),
      slots_(new Slot[names_.size()]),
      duration_s_(duration_s),
      start_(std::chrono::steady_clock::now()),
      log_lines_(log_lines) {
  if (enabled) thread_ = std::thread([this, period] { loop(period); });
}

RunProgress::~RunProgress() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  if (printed_ && !log_lines_) {
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
}

void RunProgress::loop(std::chrono::milliseconds period) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stopping_; })) print();
}

// "washboard: sim: fig9 3.2/20 s, fig10 done (12 s)": at most the first few running cases.
void RunProgress::print() {
  constexpr std::size_t kShown = 4;
  std::string line;
  std::size_t shown = 0, running = 0;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const double t = slots_[i].road_time_s.load(std::memory_order_relaxed);
    if (slots_[i].done.load(std::memory_order_relaxed)) continue;
    ++running;
    if (shown == kShown) continue;
    ++shown;
    char text[96];
    std::snprintf(text, sizeof text, "%s%s at t = %.3g of %.3g s (%.1f %%)",
                  line.empty() ? "" : ", ", names_[i].c_str(), t, duration_s_,
                  100 * t / duration_s_);
    line += text;
  }
  if (running > shown) line += ", " + std::to_string(running - shown) + " more";
  if (running == 0) line = "every case run, writing the files";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (log_lines_)
    std::fprintf(stderr, "washboard: sim: %s; %.0f s elapsed\n", line.c_str(), elapsed);
  else
    std::fprintf(stderr, "\rwashboard: sim: %s; %.0f s elapsed   ", line.c_str(), elapsed);
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace washboard::app
