#include "core/owned_files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/sha256.h"

namespace washboard::core {
namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kLedgerLimitBytes = 4u << 20;

struct Entry {
  std::string sha256;
  std::uintmax_t size = 0;
};
using Ledger = std::multimap<std::string, Entry>;  // file name -> what was written

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw OutputRefused(path + ": " + why);
}

std::string ledger_path(const fs::path& dir) {
  return (dir / kLedgerName).string();
}

// The ledger of `dir`; empty when there is none. Refused when something else has its name.
Ledger read_ledger(const fs::path& dir) {
  const std::string path = ledger_path(dir);
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return {};
  if (!S_ISREG(st.st_mode)) {
    refuse(path,
           "is not a regular file; washboard keeps the list of the files it wrote "
           "under this name: remove it or choose another --out");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kLedgerLimitBytes) {
    refuse(path, "is larger than washboard's ledger can be; remove it or choose another --out");
  }
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != kLedgerLine) {
    refuse(path, std::string("does not begin with \"") + kLedgerLine +
                     "\"; washboard keeps the list of the files it wrote under this name: "
                     "remove it or choose another --out");
  }
  Ledger ledger;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Entry e;
    std::string name;
    fields >> e.sha256 >> e.size;
    fields.get();  // the one space before the name, which may hold spaces itself
    std::getline(fields, name);
    if (!fields.fail() && e.sha256.size() == 64 && !name.empty()) ledger.emplace(name, e);
  }
  return ledger;
}

std::string ledger_text(const Ledger& ledger) {
  std::string text = std::string(kLedgerLine) + "\n" +
                     "# Files washboard wrote here, with their SHA-256 and size in bytes: it "
                     "replaces one only while both still match.\n";
  for (const auto& [name, e] : ledger) {
    text += e.sha256 + " " + std::to_string(e.size) + " " + name + "\n";
  }
  return text;
}

// Whether the regular file `file` (absolute, its links followed) is one washboard wrote.
bool is_ours(const fs::path& file, std::uintmax_t size) {
  const Ledger ledger = read_ledger(file.parent_path());
  const auto [first, last] = ledger.equal_range(file.filename().string());
  std::string sha;  // read only when a size matches
  for (auto it = first; it != last; ++it) {
    if (it->second.size != size) continue;
    if (sha.empty()) sha = sha256_of_file(file.string());
    if (it->second.sha256 == sha) return true;
  }
  return false;
}

// Where an output goes: a file of ours or none yet (`file`, absolute), or written through.
struct Target {
  std::string file;
  bool through = false;
  bool standard_output = false;
};

fs::path absolute_file(const std::string& path) {
  fs::path p = fs::absolute(path).lexically_normal();
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(p.parent_path(), ec);
  return ec ? p : dir / p.filename();
}

// Whether a target's existing file is checked against the ledger, or only where it goes.
enum class Ownership { kChecked, kNotYet };

void refuse_unless_ours(const std::string& path, const fs::path& file, std::uintmax_t size,
                        Ownership ownership) {
  if (ownership == Ownership::kNotYet || is_ours(file, size)) return;
  refuse(path, "exists and washboard did not write it, or it changed since (no entry of " +
                   ledger_path(file.parent_path()) +
                   " matches it); move it away or choose another --out");
}

// Refuses a `path` whose deepest existing directory on the way is a symbolic link to nothing:
// creating the directories below it would fail with "File exists" (exit 1) after the work.
void refuse_dangling_parent(const std::string& path) {
  std::error_code ec;
  for (fs::path p = fs::absolute(path).lexically_normal().parent_path(); p.has_relative_path();
       p = p.parent_path()) {
    const fs::file_status st = fs::symlink_status(p, ec);
    if (!fs::exists(st)) continue;
    if (fs::is_symlink(st) && !fs::exists(fs::status(p, ec))) {
      refuse(p.string(),
             "is a symbolic link to nothing; make it point at a directory or "
             "remove it");
    }
    return;
  }
}

Target absent_target(const std::string& path) {
  refuse_dangling_parent(path);
  const fs::path file = absolute_file(path);
  std::error_code ec;
  const fs::file_status dir = fs::status(file.parent_path(), ec);
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    refuse(file.parent_path().string(), "exists and is not a directory; --out names a directory");
  }
  return {file.string()};
}

Target linked_target(const std::string& path, OutputKind kind, Ownership ownership) {
  if (kind == OutputKind::kChosenName) {
    refuse(path,
           "is a symbolic link; washboard writes its outputs into --out as files of its "
           "own, never through a link: remove the link or choose another --out");
  }
  if (is_standard_output(path)) return {path, true, true};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    refuse(path, std::string("is a symbolic link to nothing (") + std::strerror(errno) +
                     "); not replaced: remove the link or choose another output");
  }
  if (S_ISDIR(st.st_mode)) refuse(path, "is a link to a directory; name a file");
  if (!S_ISREG(st.st_mode)) return {path, true};
  const fs::path file = fs::canonical(path);
  refuse_unless_ours(path, file, static_cast<std::uintmax_t>(st.st_size), ownership);
  return {file.string()};
}

Target target_of(const std::string& path, OutputKind kind, Ownership ownership) {
  if (fs::path(path).filename() == kLedgerName) {
    refuse(path, "is the name of washboard's list of the files it wrote; choose another name");
  }
  // The file system's root holds the system, not a command's outputs (report refuses it too).
  if (kind == OutputKind::kChosenName &&
      absolute_file(path).parent_path() == absolute_file(path).parent_path().root_path()) {
    refuse(path,
           "would be written into /, the root of the file system; choose a directory of "
           "its own for --out (e.g. out/sim)");
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return absent_target(path);
  if (S_ISLNK(st.st_mode)) return linked_target(path, kind, ownership);
  if (S_ISREG(st.st_mode)) {
    const fs::path file = absolute_file(path);
    refuse_unless_ours(path, file, static_cast<std::uintmax_t>(st.st_size), ownership);
    return {file.string()};
  }
  if (S_ISDIR(st.st_mode)) refuse(path, "is a directory; washboard does not replace it");
  if (kind == OutputKind::kChosenName) {
    refuse(path,
           "is a FIFO, device or socket; washboard writes its outputs into --out as "
           "files of its own: remove it or choose another --out");
  }
  return {path, true, is_standard_output(path)};
}

std::vector<Target> targets_of(const std::vector<std::string>& paths, OutputKind kind,
                               Ownership ownership = Ownership::kChecked) {
  std::vector<Target> targets;
  for (const std::string& path : paths) targets.push_back(target_of(path, kind, ownership));
  return targets;
}

// An exclusive lock on a directory, held while its ledger and files change.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir)
      : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw OutputError(dir + ": cannot open: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw OutputError(dir + ": cannot lock: " + why);
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

}  // namespace

void check_outputs(const std::vector<std::string>& paths, OutputKind kind) {
  targets_of(paths, kind);
}

void write_outputs(const std::vector<std::pair<std::string, std::string>>& files, OutputKind kind) {
  std::vector<std::string> paths;
  for (const auto& [path, content] : files) paths.push_back(path);
  // Which directories to lock; whose files are ours is decided under the locks.
  std::set<std::string> dirs;
  for (const Target& t : targets_of(paths, kind, Ownership::kNotYet)) {
    if (!t.through) dirs.insert(fs::path(t.file).parent_path().string());
  }
  for (const std::string& dir : dirs) ensure_directory(dir);
  std::vector<std::unique_ptr<DirectoryLock>> locks;  // in sorted order: no deadlock
  for (const std::string& dir : dirs) locks.push_back(std::make_unique<DirectoryLock>(dir));

  // Under the locks: checked again (files may have appeared meanwhile), then each ledger
  // lists the old and the new file before any rename, and only the new one after.
  const std::vector<Target> targets = targets_of(paths, kind);
  std::map<std::string, Ledger> ledgers;
  for (const std::string& dir : dirs) ledgers[dir] = read_ledger(dir);
  std::vector<std::pair<std::string, std::string>> to_files;
  std::map<std::string, std::map<std::string, Entry>> written;  // dir -> name -> entry
  for (std::size_t i = 0; i < files.size(); ++i) {
    const Target& t = targets[i];
    if (t.standard_output) continue;
    to_files.push_back({t.file, files[i].second});
    if (t.through) continue;
    const fs::path file(t.file);
    const Entry e{sha256_hex(files[i].second), files[i].second.size()};
    written[file.parent_path().string()][file.filename().string()] = e;
    ledgers[file.parent_path().string()].emplace(file.filename().string(), e);
  }
  for (const auto& [dir, ledger] : ledgers)
    write_file_atomic(ledger_path(dir), ledger_text(ledger));
  write_files_atomic(to_files);
  for (auto& [dir, ledger] : ledgers) {
    Ledger kept;
    std::error_code ec;
    for (const auto& [name, e] : ledger) {
      const bool new_one = written[dir].count(name) > 0;
      if (new_one ? written[dir][name].sha256 == e.sha256
                  : fs::exists(fs::symlink_status(fs::path(dir) / name, ec))) {
        if (!new_one || kept.count(name) == 0) kept.emplace(name, e);
      }
    }
    write_file_atomic(ledger_path(dir), ledger_text(kept));
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (targets[i].standard_output) write_standard_output(files[i].second);
  }
}

}  // namespace washboard::core
