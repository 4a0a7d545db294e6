// Reading an input file whole, with a size limit: every input reader of the program (the
// configuration and recipe TOML, the consolidation CSV, a fit.json) goes through here, so
// that /dev/zero or a runaway FIFO is refused at the limit instead of filling the memory,
// and a file that cannot be read says the system's reason.
#pragma once

#include <cstddef>
#include <string>

namespace washboard::fit {

// The limits per kind of input (docs: README, "Inputs"). A configuration or a fit.json is
// a few kilobytes; 10^6 rows of consolidation data are about 30 MB.
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
inline constexpr std::size_t kTomlLimitBytes = 16 * kMiB;
inline constexpr std::size_t kJsonLimitBytes = 16 * kMiB;
inline constexpr std::size_t kCsvLimitBytes = 512 * kMiB;

// The contents of `path`, read in chunks up to `limit_bytes`; works on pipes, FIFOs and
// devices too. Throws InputError "PATH: cannot read WHAT: <errno text>" (exit status 2),
// or "PATH: WHAT is larger than the N MiB limit" at limit + 1 bytes.
std::string read_input_file(const std::string& path, std::size_t limit_bytes,
                            const std::string& what);

}  // namespace washboard::fit
