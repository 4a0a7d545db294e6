// Runs build/washboard as a child process, as a user would, and captures what it says.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace washboard::testing {

struct CommandResult {
  int status = -1;  // exit status, or -1 if it did not exit normally
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `args` is appended to the program path as shell words; quote them yourself.
inline CommandResult run_washboard(const std::string& args, const std::string& env = "") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "cli";
  fs::create_directories(dir);
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const fs::path out = dir / ("out-" + tag), err = dir / ("err-" + tag);
  const std::string command = env + " " WASHBOARD_BINARY " " + args + " >" + out.string() + " 2>" +
                              err.string() + " </dev/null";
  const int raw = std::system(command.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// A fresh, empty directory for one test's outputs.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::path(WASHBOARD_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace washboard::testing
