// Runs build/washboard as a child process, as a user would, and captures what it says.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "catch.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

// DIR/fit/fit.json from the shipped synthetic data (no Monte-Carlo refits: a second), for
// the tests that read a fit's laws (softness.source = "fit").
inline std::filesystem::path sample_fit_json(const std::filesystem::path& dir) {
  const CommandResult fit = run_washboard(
      "fit --data " WASHBOARD_SOURCE_DIR "/samples/consolidation_synthetic.csv --out " +
      (dir / "fit").string() + " --set fit.monte_carlo_realisations=0");
  INFO(fit.err);
  REQUIRE(fit.status == 0);
  return dir / "fit" / "fit.json";
}

inline std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// Without a shell, for arguments that hold spaces and quotes, and for tests that signal the
// process: build/washboard started with `args` in `cwd` (empty: this one), standard input
// /dev/null, standard output to `out_file`, standard error to `err_file`.
inline pid_t spawn_washboard(const std::vector<std::string>& args,
                             const std::filesystem::path& err_file,
                             const std::filesystem::path& out_file = "/dev/null",
                             const std::filesystem::path& cwd = {}) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The test framework's handlers of SIGINT and SIGTERM, copied by fork, dropped before the
  // exec (which drops them too, but only after the image has changed): so that a process
  // running washboard's image and catching them has installed washboard's own
  // (wait_until_catching_stop_signals). An ignored signal stays ignored, as exec keeps it.
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(signal_number, nullptr, &old) == 0 && old.sa_handler != SIG_IGN)
      ::signal(signal_number, SIG_DFL);
  }
  const int null = ::open("/dev/null", O_RDONLY);
  const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(null, 0);
  ::dup2(out, 1);
  ::dup2(err, 2);
  if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) _exit(126);
  std::vector<char*> argv{const_cast<char*>(WASHBOARD_BINARY)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(WASHBOARD_BINARY, argv.data());
  _exit(127);
}

// Waits until the process `spawn_washboard` started (or one a shell started with `exec`)
// catches SIGINT and SIGTERM, i.e. has run into main() far enough to install its stop
// handlers (core/interrupt.cpp); a signal sent before that ends it as it ends any program
// (loading its shared libraries alone takes 0.1 s on an idle machine, over a second on a
// loaded one). Reads Linux's /proc/PID: the image is washboard's and SigCgt holds both
// signals (the forked copy of the test dropped the test framework's handlers of the two
// before its exec; other signals are not looked at: on Debian 13 a library washboard loads,
// UCX's libucs, catches SIGILL, SIGSEGV, SIGBUS, SIGFPE and SIGHUP when it is loaded). False
// if the process ended first or `limit_s` passed; the process is not reaped.
inline bool wait_until_catching_stop_signals(pid_t pid, double limit_s) {
  namespace fs = std::filesystem;
  const fs::path proc = "/proc/" + std::to_string(pid);
  std::error_code ec;
  const fs::path binary = fs::canonical(WASHBOARD_BINARY, ec);
  const auto bit = [](int signal_number) { return 1ULL << (signal_number - 1); };
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < until) {
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
        info.si_pid == pid)
      return false;  // ended (or not our child)
    if (fs::read_symlink(proc / "exe", ec) == binary && !ec) {
      std::ifstream status(proc / "status");
      std::string line;
      while (std::getline(status, line)) {
        if (line.rfind("SigCgt:", 0) != 0) continue;
        const unsigned long long caught = std::strtoull(line.c_str() + 7, nullptr, 16);
        if ((caught & bit(SIGINT)) && (caught & bit(SIGTERM))) return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// The CPU time (user + system, all its threads) the running process `pid` has used so far,
// from Linux's /proc/PID/stat; nothing if it cannot be read.
inline std::optional<double> cpu_seconds(pid_t pid) {
  const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t end_of_name = stat.rfind(')');
  if (end_of_name == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(end_of_name + 1));
  // Fields 3 to 13 (state ... cmajflt) come before utime (14) and stime (15).
  std::string skipped;
  for (int i = 3; i <= 13; ++i) fields >> skipped;
  unsigned long long user = 0, system = 0;
  if (!(fields >> user >> system)) return std::nullopt;
  return static_cast<double>(user + system) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// The exit status, or -1 if the process was ended by a signal.
inline int wait_exit_status(pid_t pid) {
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

struct ArgvResult {
  int status = -1;  // exit status, -1 if killed by a signal
  std::string out, err;
  double seconds = 0;  // wall time, to spread kill times over a run (no test asserts it)
};

inline ArgvResult run_washboard_argv(const std::vector<std::string>& args,
                                     const std::filesystem::path& cwd = {}) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "argv-io";
  fs::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const fs::path out = dir / ("out-" + tag), err = dir / ("err-" + tag);
  const auto start = std::chrono::steady_clock::now();
  ArgvResult r;
  r.status = wait_exit_status(spawn_washboard(args, err, out, cwd));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

inline std::vector<std::string> with(std::vector<std::string> args,
                                     const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The one-line error contract: "washboard: error: ...\n", nothing else on stderr.
// stderr without its leading "washboard: note: " lines (a sim run estimated beyond 10 s of
// CPU says so before it starts, app/sim_command.h).
inline std::string without_notes(std::string err) {
  while (err.rfind("washboard: note: ", 0) == 0 && err.find('\n') != std::string::npos)
    err.erase(0, err.find('\n') + 1);
  return err;
}

inline void check_one_error_line(const ArgvResult& o) {
  INFO(o.err);
  CHECK(count_lines(o.err) == 1);
  CHECK(o.err.rfind("washboard: error: ", 0) == 0);
}

}  // namespace washboard::testing
