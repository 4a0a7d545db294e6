// Reading an input file with a size limit: every input reader of the program (the
// configuration and recipe TOML, the consolidation CSV, a fit.json, a road profile) goes
// through here, so that /dev/zero or a runaway FIFO is refused at the limit instead of
// filling the memory, and a file that cannot be read says the system's reason.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace washboard::core {

// The limits per kind of input (docs/architecture.md §6). A configuration or a fit.json is
// a few kilobytes; 10^6 rows of consolidation data are about 30 MB.
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
inline constexpr std::size_t kTomlLimitBytes = 16 * kMiB;
inline constexpr std::size_t kJsonLimitBytes = 16 * kMiB;
inline constexpr std::size_t kCsvLimitBytes = 512 * kMiB;
inline constexpr std::size_t kProfileLimitBytes = 512 * kMiB;

// `path` read in chunks of at most `chunk_bytes`, each handed to `take` as it arrives (a
// reader that keeps lines, not text, holds no more than one chunk); works on pipes, FIFOs
// and devices too. A regular file larger than `limit_bytes` is refused before a byte is
// read, anything else (/dev/zero, a FIFO) at limit + 1 bytes: one byte past the limit proves
// it too large without reading the rest, which may never end. Throws InputError (exit 2)
// "PATH: cannot read WHAT: <errno text>" (a directory: "Is a directory") or "PATH: WHAT is
// larger than the N MiB limit".
void read_input_chunks(const std::string& path, std::size_t limit_bytes, const std::string& what,
                       std::size_t chunk_bytes, const std::function<void(std::string_view)>& take);

// The whole contents of `path`, through read_input_chunks in 1 MiB chunks.
std::string read_input_file(const std::string& path, std::size_t limit_bytes,
                            const std::string& what);

}  // namespace washboard::core
