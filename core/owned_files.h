// Which files washboard may replace: the ones it wrote itself, proved by a ledger beside
// them that holds each file's size and SHA-256 as written (docs/architecture.md §9).
//
// `sim`, `sweep`, `fit` and `profile` write files of names they choose (DIR/phase.csv) into a
// directory that may hold anything else; `synth --out FILE` writes the one file it is
// given. Before computing, each command checks every output it will write
// (check_outputs); then it writes them with write_outputs, which checks again.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace washboard::core {

// The ledger of a directory: its first line is kLedgerLine, then one line per file washboard
// wrote there: "<sha256> <size> <name>". A name may have two lines only while a write is
// under way (the old file's and the new one's), so that a crash leaves a file that matches.
inline constexpr const char* kLedgerName = ".washboard-outputs";
inline constexpr const char* kLedgerLine = "washboard outputs, format 1";

// An output that is not ours to replace, or a ledger that is not ours to update: bad input,
// exit status 2 (it derives from std::invalid_argument). One line: the path, why, what to do.
class OutputRefused : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What an output may be beyond an absent file or a file of ours.
enum class OutputKind {
  // A name washboard chose inside --out: nothing else is accepted. A symbolic link, FIFO,
  // device or directory of that name is refused, never written through or replaced.
  kChosenName,
  // A path the user gave (`synth --out FILE`): a device, FIFO or terminal, or a link to one,
  // is written through (a pipe to a reader, /dev/null); a link to a file of ours is
  // followed and its target replaced; a link to anything else is refused.
  kNamedByUser,
};

// Throws OutputRefused unless every path may be written: absent (its directory a directory
// or not yet there), or a regular file whose size and SHA-256 are in the ledger of its
// directory, or (kNamedByUser) a sink as above. A file that is not ours is never read past
// its size.
void check_outputs(const std::vector<std::string>& paths, OutputKind kind);

// check_outputs, then the files written atomically (write_files_atomic) and recorded in
// their directories' ledgers. The ledger is updated under an exclusive lock on its
// directory, so that two commands writing into one directory do not lose each other's
// entries. OutputRefused (exit 2) as check_outputs; OutputError (exit 1) when writing fails.
void write_outputs(const std::vector<std::pair<std::string, std::string>>& files, OutputKind kind);

}  // namespace washboard::core
