// The measured longitudinal profile, read strictly (docs/architecture.md §6.8).
//
// Two numeric columns per line: distance along the road and height, separated by spaces,
// tabs or commas. '#' starts a comment (to the end of the line); blank lines are skipped;
// the first line that is not a comment may be a header of any text (it is recognised by
// its first field not being a number). Distance must increase strictly and be evenly
// spaced to within 1 % (or be resampled onto an even grid on request).
#pragma once

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/input_error.h"
#include "core/input_file.h"

namespace washboard::profile {

// Bad profile data: the program's one input error (core/input_error.h), exit status 2;
// what() is "FILE:LINE: msg", or "FILE: msg" when no single line is to blame (line 0).
using InputError = core::InputError;

// Units of the two columns as the file gives them.
enum class LengthUnit { kMetre, kMillimetre };
double metres_per(LengthUnit unit);
// "m" or "mm"; throws std::invalid_argument for anything else.
LengthUnit parse_length_unit(std::string_view text);

struct ProfileReadOptions {
  LengthUnit x_unit = LengthUnit::kMetre;       // distance column
  LengthUnit z_unit = LengthUnit::kMillimetre;  // height column, as profilometers write it
  bool resample = false;  // uneven spacing: interpolate linearly instead of refusing
  // How the caller's user asks for `resample`, for the refusal of uneven spacing: each
  // command has its own option or key.
  std::string resample_hint = "--resample interpolates onto an even grid";
  // Polled every 64 KiB read (a 512 MiB file takes the better part of a minute): when set,
  // core::Interrupted.
  const std::atomic<bool>* stop = nullptr;
};

// Limits of what the reader takes: a line longer than kMaxLineBytes is refused at that line
// without reading the rest (a 1 GB line, /dev/zero), a file larger than kMaxFileBytes at its
// size; fewer than kMinPoints points cannot give a spectrum.
inline constexpr std::size_t kMaxLineBytes = 4096;
inline constexpr std::size_t kMaxFileBytes = core::kProfileLimitBytes;
inline constexpr std::size_t kMinPoints = 64;
// The largest deviation of a step from the median step that counts as evenly spaced (the
// grid is then the mean spacing, from the first point to the last).
inline constexpr double kSpacingTolerance = 0.01;

// Heights on an even grid, in metres.
struct ProfileData {
  std::string source;            // file name, for messages
  double spacing_m = 0;          // distance between successive points
  double start_m = 0;            // distance of the first point
  std::vector<double> height_m;  // at start_m + i * spacing_m
  bool resampled = false;        // the file was unevenly spaced and was interpolated
};

// Reads `path` in chunks through core::read_input_chunks (files, pipes, FIFOs). Throws
// InputError naming the file and line.
ProfileData read_profile(const std::string& path, const ProfileReadOptions& options = {});
// The same for text already in memory, named `name` in messages.
ProfileData parse_profile(std::string_view text, const std::string& name,
                          const ProfileReadOptions& options = {});

}  // namespace washboard::profile
