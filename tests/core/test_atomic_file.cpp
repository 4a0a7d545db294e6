// The one safe output path (core/atomic_file.h), called directly: a file is replaced whole
// through a temporary beside it, what is not a regular file is never replaced by one
// (devices and FIFOs written through, a symbolic link kept, a directory or a dangling link
// refused and left as it was), a failed write of several files leaves all the old ones, and
// only a dead writer's temporaries are swept.
#include "catch.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "run_washboard.h"

namespace wc = washboard::core;
namespace fs = std::filesystem;
using washboard::testing::slurp;

namespace {

void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The names in `dir` (hidden ones included), sorted.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const wc::OutputError& e) {
    return e.what();
  }
  return "(no OutputError)";
}

// No process has this pid (Linux's pid_max is at most 2^22).
constexpr const char* kDeadPid = "999999999";

}  // namespace

TEST_CASE("atomic file: a file is written whole and replaced by rename, nothing left beside",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-replace");
  const std::string path = (dir / "a.txt").string();
  wc::write_file_atomic(path, "one\n");
  CHECK(slurp(path) == "one\n");
  struct stat before {};
  REQUIRE(::stat(path.c_str(), &before) == 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  CHECK((before.st_mode & 0777) == (0644 & ~mask));
  // A reader that opened the old file keeps reading the old file: a new inode, renamed in.
  std::ifstream reader(path, std::ios::binary);
  wc::write_file_atomic(path, std::string(100000, 'x'));
  struct stat after {};
  REQUIRE(::stat(path.c_str(), &after) == 0);
  CHECK(after.st_ino != before.st_ino);
  CHECK(std::string(std::istreambuf_iterator<char>(reader), {}) == "one\n");
  CHECK(slurp(path) == std::string(100000, 'x'));
  wc::write_file_atomic(path, "");
  CHECK(fs::file_size(path) == 0);
  CHECK(names_in(dir) == std::vector<std::string>{"a.txt"});
  // A cache entry the same way, without the sweep.
  wc::write_cache_entry_atomic((dir / "b.entry").string(), "entry");
  CHECK(slurp(dir / "b.entry") == "entry");
  CHECK(names_in(dir) == std::vector<std::string>{"a.txt", "b.entry"});
}

TEST_CASE("atomic file: a symbolic link to a file is kept and its target replaced",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-link");
  spit(dir / "target.txt", "old");
  fs::create_symlink("target.txt", dir / "link");
  wc::write_file_atomic((dir / "link").string(), "new");
  CHECK(fs::is_symlink(dir / "link"));
  CHECK(fs::read_symlink(dir / "link") == "target.txt");
  CHECK(slurp(dir / "target.txt") == "new");
  CHECK(names_in(dir) == std::vector<std::string>{"link", "target.txt"});
}

TEST_CASE("atomic file: a directory or a link to nothing is refused and left as it was",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-refused");
  fs::create_directory(dir / "sub");
  spit(dir / "sub" / "kept.txt", "kept");
  fs::create_symlink("sub", dir / "to-sub");
  fs::create_symlink("missing.txt", dir / "dangling");
  const std::string is_dir = std::strerror(EISDIR);
  for (const char* name : {"sub", "to-sub"}) {
    INFO(name);
    const std::string path = (dir / name).string();
    CHECK(error_of([&] { wc::write_file_atomic(path, "x"); }) ==
          path + ": cannot write: " + is_dir);
  }
  const std::string dangling = (dir / "dangling").string();
  const std::string e = error_of([&] { wc::write_file_atomic(dangling, "x"); });
  CHECK(e.rfind(dangling + ": a symbolic link to nothing (", 0) == 0);
  CHECK(e.find("; not replaced: remove the link or choose another output") != std::string::npos);
  // All as they were: the directory and its file, both links, no target made, no temporary.
  CHECK(fs::is_directory(fs::symlink_status(dir / "sub")));
  CHECK(slurp(dir / "sub" / "kept.txt") == "kept");
  CHECK(names_in(dir / "sub") == std::vector<std::string>{"kept.txt"});
  CHECK(fs::read_symlink(dir / "to-sub") == "sub");
  CHECK(fs::read_symlink(dir / "dangling") == "missing.txt");
  CHECK(names_in(dir) == std::vector<std::string>{"dangling", "sub", "to-sub"});
}

TEST_CASE("atomic file: a FIFO, a link to it and /dev/null are written through, not replaced",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-fifo");
  const std::string fifo = (dir / "pipe").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  fs::create_symlink("pipe", dir / "to-pipe");
  // A reader first, so that the writer's open does not wait; both writes fit the pipe.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(reader >= 0);
  wc::write_file_atomic(fifo, "through ");
  wc::write_files_atomic({{(dir / "to-pipe").string(), "the link"}});
  char buffer[64] = {};
  const ssize_t n = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  CHECK(std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0) == "through the link");
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  CHECK(fs::read_symlink(dir / "to-pipe") == "pipe");
  CHECK(names_in(dir) == std::vector<std::string>{"pipe", "to-pipe"});

  wc::write_file_atomic("/dev/null", "nothing");
  REQUIRE(::lstat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("atomic file: /dev/full says the disk is full", "[core][atomic_file]") {
  struct stat st {};
  if (::stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) WASHBOARD_SKIP("no /dev/full here");
  CHECK(error_of([] { wc::write_file_atomic("/dev/full", "x"); }) ==
        "/dev/full: cannot write: " + std::string(std::strerror(ENOSPC)));
  REQUIRE(::stat("/dev/full", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("atomic file: several files are all replaced, or none when one fails",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-several");
  const std::string a = (dir / "a.txt").string(), b = (dir / "b.txt").string();
  wc::write_files_atomic({{a, "a1"}, {b, "b1"}});
  CHECK(slurp(a) == "a1");
  CHECK(slurp(b) == "b1");
  fs::create_directory(dir / "sub");
  // The second cannot be written (its directory is missing; it is a directory): the first
  // keeps its old content, and no temporary of it is left.
  const std::string missing = (dir / "missing" / "c.txt").string();
  CHECK(error_of([&] {
          wc::write_files_atomic({{a, "a2"}, {missing, "c"}});
        }).rfind(missing + ": cannot write: ", 0) == 0);
  CHECK(error_of([&] {
          wc::write_files_atomic({{a, "a2"}, {(dir / "sub").string(), "c"}});
        }) == (dir / "sub").string() + ": cannot write: " + std::strerror(EISDIR));
  CHECK(slurp(a) == "a1");
  CHECK(slurp(b) == "b1");
  CHECK(names_in(dir) == std::vector<std::string>{"a.txt", "b.txt", "sub"});
  wc::write_files_atomic({{a, "a3"}, {b, "b3"}});
  CHECK(slurp(a) == "a3");
  CHECK(slurp(b) == "b3");
}

TEST_CASE("atomic file: only a dead writer's temporaries are swept, of the file written",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-stale");
  const std::string dead = kDeadPid, own = std::to_string(::getpid());
  const std::vector<std::string> made = {
      ".a.txt.tmp-" + dead + "-1",  // a killed writer of a.txt: swept by a.txt's writer
      ".a.txt.tmp-" + own + "-1",   // ours, still running: kept
      ".b.txt.tmp-" + dead + "-1",  // another file's: kept by a.txt's writer
      "a.txt.tmp-" + dead + "-1",   // not hidden: not a temporary of ours
      "notes.txt"};
  for (const std::string& name : made) spit(dir / name, "stale");
  fs::create_directory(dir / (".a.txt.old-" + dead + "-2"));  // a killed directory replace
  spit(dir / (".a.txt.old-" + dead + "-2") / "inside", "old");

  // A cache entry's write sweeps nothing.
  wc::write_cache_entry_atomic((dir / "a.txt").string(), "cached");
  CHECK(names_in(dir).size() == made.size() + 2);

  wc::write_file_atomic((dir / "a.txt").string(), "fresh");
  CHECK(slurp(dir / "a.txt") == "fresh");
  CHECK(names_in(dir) == std::vector<std::string>{".a.txt.tmp-" + own + "-1",
                                                  ".b.txt.tmp-" + dead + "-1", "a.txt",
                                                  "a.txt.tmp-" + dead + "-1", "notes.txt"});
  // The sweep of a whole directory (the cache's, once per process): every dead writer's.
  wc::remove_stale_temporaries(dir);
  CHECK(names_in(dir) == std::vector<std::string>{".a.txt.tmp-" + own + "-1", "a.txt",
                                                  "a.txt.tmp-" + dead + "-1", "notes.txt"});
}

TEST_CASE("atomic file: output directories are made or refused, and listed",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-dirs");
  wc::ensure_directory((dir / "x" / "y").string());
  CHECK(fs::is_directory(dir / "x" / "y"));
  spit(dir / "file", "a file");
  const std::string under = (dir / "file" / "out").string();
  CHECK(error_of([&] {
          wc::ensure_directory(under);
        }).rfind(under + ": cannot create the output directory: ", 0) == 0);
  CHECK(slurp(dir / "file") == "a file");

  spit(dir / "x" / "1.txt", "1");
  spit(dir / "x" / "y" / "2.txt", "2");
  fs::create_directory(dir / "x" / "empty");
  fs::create_symlink("y", dir / "x" / "to-y");  // a link is an entry, not followed
  CHECK(wc::files_below(dir / "x") == std::vector<std::string>{"1.txt", "to-y", "y/2.txt"});
  CHECK(wc::files_below(dir / "x" / "empty").empty());
  CHECK(error_of([&] {
          wc::files_below(dir / "none");
        }).rfind((dir / "none").string() + ": cannot list: ", 0) == 0);

  CHECK_FALSE(wc::is_standard_output((dir / "file").string()));
  CHECK_FALSE(wc::is_standard_output((dir / "none").string()));
  struct stat out {};
  if (::fstat(STDOUT_FILENO, &out) == 0) CHECK(wc::is_standard_output("/dev/stdout"));
}

TEST_CASE("atomic file: a failed command's new directory goes, an existing one stays",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-guard");
  const fs::path out = dir / "new" / "deeper" / "out";
  {  // Nothing written in it: the topmost new directory goes, its existing parent stays.
    wc::NewDirectoryGuard guard(out.string());
    fs::create_directories(out);
  }
  CHECK_FALSE(fs::exists(dir / "new"));
  CHECK(fs::is_directory(dir));
  {  // A file written: kept.
    wc::NewDirectoryGuard guard(out.string());
    fs::create_directories(out);
    spit(out / "result.json", "{}");
  }
  CHECK(slurp(out / "result.json") == "{}");
  {  // Every directory existed: nothing removed.
    wc::NewDirectoryGuard guard(out.string(), true);
  }
  CHECK(fs::exists(out / "result.json"));
  fs::remove_all(dir / "new");

  // A new cache: removed with its entries when the command fails, kept when it succeeds (and
  // when it was interrupted: tests/app's signal tests).
  const fs::path cache = dir / "cache";
  auto fail_with_entry = [&] {
    try {
      wc::NewDirectoryGuard guard(cache.string(), true);
      fs::create_directories(cache);
      spit(cache / "x.entry", "entry");
      throw std::runtime_error("failed");
    } catch (const std::runtime_error&) {
    }
  };
  fail_with_entry();
  CHECK_FALSE(fs::exists(cache));
  {
    wc::NewDirectoryGuard guard(cache.string(), true);
    fs::create_directories(cache);
    spit(cache / "x.entry", "entry");
  }
  CHECK(fs::exists(cache / "x.entry"));
}

TEST_CASE("atomic file: a directory is replaced whole from its staging directory",
          "[core][atomic_file]") {
  const fs::path dir = fresh("atomic-file-staging");
  const fs::path target = dir / "report";
  for (int round = 0; round < 2; ++round) {  // first no old one, then over it
    INFO("round " << round);
    const fs::path staging = wc::make_staging_directory(target.string());
    CHECK(staging.parent_path() == target.parent_path());
    CHECK(staging.filename().string().rfind(".report.tmp-" + std::to_string(::getpid()) + "-", 0) ==
          0);
    CHECK(fs::is_empty(staging));
    spit(staging / ("round" + std::to_string(round)), "r");
    wc::replace_directory(staging.string(), target.string());
    CHECK(wc::files_below(target) == std::vector<std::string>{"round" + std::to_string(round)});
    CHECK(names_in(dir) == std::vector<std::string>{"report"});
  }
}
