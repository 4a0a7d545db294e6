// Where a report came from: program, libraries, machine, date.
#pragma once

#include <string>

namespace washboard::report {

struct Provenance {
  std::string program_version;
  std::string git_commit;
  bool git_dirty = false;
  std::string ceres_version;
  std::string mesa_renderer;  // GL_RENDERER of the context the figures were drawn with
  std::string gl_version;
  std::string gl_backend;  // "osmesa" or "egl"
  std::string freetype_version;
  std::string machine;    // CPU model, cores, OS
  std::string built_utc;  // ISO 8601; SOURCE_DATE_EPOCH when set (reproducible builds)
  long long built_epoch_s = 0;
};

// Collects everything; makes (or reuses) the process's GL context to ask its renderer.
Provenance collect_provenance();

// The build time: SOURCE_DATE_EPOCH if set and valid, else now. Throws ConfigError if
// SOURCE_DATE_EPOCH is set but not a non-negative integer.
long long build_epoch_s();
std::string iso8601_utc(long long epoch_s);

}  // namespace washboard::report
