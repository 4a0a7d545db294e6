// app::RunProgress: `washboard sim`'s progress line, from its own thread, on stderr.
#include "catch.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "app/run_progress.h"

namespace fs = std::filesystem;
using washboard::app::RunProgress;
using namespace std::chrono_literals;

namespace {

// What `body` writes to stderr (fd 2, redirected to a file meanwhile).
template <class Body>
std::string captured_stderr(Body body) {
  // One file per process: CTest runs this file's test cases in parallel processes.
  const fs::path file =
      fs::temp_directory_path() / ("washboard-run-progress-stderr-" + std::to_string(::getpid()));
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 2);
  ::close(fd);
  body();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  fs::remove(file);
  return text.str();
}

}  // namespace

TEST_CASE("run progress: each running case's road time, rewritten in place, ended by a newline",
          "[app][progress]") {
  const std::string err = captured_stderr([] {
    RunProgress progress({"fig9", "fig10"}, 20.0, true, 20ms);
    progress.road_time(0)->store(5.0);
    progress.road_time(1)->store(12.5);
    std::this_thread::sleep_for(150ms);
    progress.finished(1);
    std::this_thread::sleep_for(150ms);
  });
  CHECK(err.find("\rwashboard: sim: fig9 at t = 5 of 20 s (25.0 %), fig10 at t = 12.5 of 20 s "
                 "(62.5 %); ") != std::string::npos);
  // Once fig10 is done only fig9 is shown.
  CHECK(err.find("\rwashboard: sim: fig9 at t = 5 of 20 s (25.0 %); ") != std::string::npos);
  CHECK(err.back() == '\n');
  CHECK(err.find('\n') == err.size() - 1);  // one line, rewritten
}

TEST_CASE("run progress: nothing when disabled or before the first period", "[app][progress]") {
  CHECK(captured_stderr([] {
          RunProgress progress({"fig9"}, 20.0, false, 1ms);
          std::this_thread::sleep_for(50ms);
        }).empty());
  CHECK(captured_stderr([] { RunProgress progress({"fig9"}, 20.0, true, 10s); }).empty());
}

TEST_CASE("run progress: for a log, a line of its own each report, no carriage return",
          "[app][progress]") {
  const std::string err = captured_stderr([] {
    RunProgress progress({"fig9"}, 20.0, true, 20ms, true);
    progress.road_time(0)->store(5.0);
    std::this_thread::sleep_for(150ms);
  });
  INFO(err);
  CHECK(err.find('\r') == std::string::npos);
  CHECK(err.rfind("washboard: sim: fig9 at t = 5 of 20 s (25.0 %); ", 0) == 0);
  // Several reports in 150 ms at 20 ms each (at least two even on a loaded machine, at most
  // one a period), each ended by its own newline, none added at the end.
  std::size_t lines = 0;
  for (char c : err) lines += c == '\n';
  CHECK(lines >= 2);
  CHECK(lines <= 8);
  CHECK(err.back() == '\n');
  CHECK(err.find("\n\n") == std::string::npos);
}
