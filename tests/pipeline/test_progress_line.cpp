// The sweep's progress line (pipeline/progress_line.h), called directly with stderr caught in
// a file: the first update and the last are always written, the last ends the line, and in
// between at most one line per 0.2 s of the time the updates took.
#include "catch.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "pipeline/progress_line.h"

namespace fs = std::filesystem;

namespace {

// What `f` writes to stderr, caught in the file `name` (one per test: CTest runs them at once).
std::string stderr_of(const std::string& name, const std::function<void()>& f) {
  const fs::path file = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / name;
  fs::create_directories(file.parent_path());
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  REQUIRE(saved >= 0);
  REQUIRE(fd >= 0);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  f();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count_of(const std::string& text, char c) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), c));
}

}  // namespace

TEST_CASE("progress line: the first and the last update are written, the last ends the line",
          "[pipeline][progress_line]") {
  const std::string out = stderr_of("progress-line-ends.txt", [] {
    washboard::app::ProgressLine line("sweep");
    line.update(0, 3);
    line.update(3, 3);
  });
  INFO(out);
  CHECK(out.rfind("\rsweep: 0/3 cells, 0.0 cells/s, ETA 0 s   \rsweep: 3/3 cells, ", 0) == 0);
  // The last: its rate (cells done over the time taken, one decimal) and no time left.
  const std::string last = out.substr(out.rfind('\r') + 1);
  CHECK(last.rfind("sweep: 3/3 cells, ", 0) == 0);
  const std::string tail = " cells/s, ETA 0 s   \n";
  REQUIRE(last.size() > tail.size());
  CHECK(last.compare(last.size() - tail.size(), tail.size(), tail) == 0);
  const std::string rate = last.substr(18, last.size() - tail.size() - 18);
  CHECK(rate.find_first_not_of("0123456789.") == std::string::npos);
  CHECK(rate.size() >= 3);
  CHECK(rate[rate.size() - 2] == '.');
  CHECK(count_of(out, '\r') == 2);
  CHECK(count_of(out, '\n') == 1);
}

TEST_CASE("progress line: at most five lines a second in between", "[pipeline][progress_line]") {
  const std::size_t total = 2000;
  double took_s = 0;
  const std::string out = stderr_of("progress-line-rate.txt", [&] {
    const auto start = std::chrono::steady_clock::now();
    washboard::app::ProgressLine line("map");
    for (std::size_t done = 0; done < total; ++done) line.update(done, total);
    took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  // The first, then one per 0.2 s at most (however slow this machine is); no end of line.
  CHECK(count_of(out, '\r') >= 1);
  CHECK(count_of(out, '\r') <= 1 + static_cast<std::size_t>(took_s / 0.2));
  CHECK(count_of(out, '\n') == 0);
  CHECK(out.rfind("\rmap: 0/2000 cells, ", 0) == 0);
}
