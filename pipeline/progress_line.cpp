#include "pipeline/progress_line.h"

#include <cstdio>

namespace washboard::app {

void ProgressLine::update(std::size_t done, std::size_t total) {
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  if (done < total && elapsed - last_ < 0.2) return;
  last_ = elapsed;
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const double eta = rate > 0 ? (total - done) / rate : 0;
  std::fprintf(stderr, "\r%s: %zu/%zu cells, %.1f cells/s, ETA %.0f s   ", stage_.c_str(), done,
               total, rate, eta);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace washboard::app
