#include "report/provenance.h"

#include <sys/utsname.h>

#include <ceres/version.h>

#include <cctype>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#include "core/input_error.h"
#include "core/version.h"
#include "render/gl_context.h"
#include "render/text.h"
#include "report/git_version.h"

namespace washboard::report {

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

std::string machine_description() {
  struct utsname u {};
  std::string os = "unknown OS";
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return cpu_model() + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores, " + os;
}

}  // namespace

long long build_epoch_s() {
  const char* env = std::getenv("SOURCE_DATE_EPOCH");
  if (env && *env) {
    const std::string text(env);
    for (char c : text) {
      if (!std::isdigit(static_cast<unsigned char>(c))) {
        throw core::InputError("SOURCE_DATE_EPOCH", 0,
                               "must be a number of seconds (got \"" + text + "\")");
      }
    }
    return std::stoll(text);
  }
  return static_cast<long long>(std::time(nullptr));
}

std::string iso8601_utc(long long epoch_s) {
  const std::time_t t = static_cast<std::time_t>(epoch_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

Provenance collect_provenance() {
  Provenance p;
  p.program_version = core::program_version();
  p.git_commit = WASHBOARD_GIT_COMMIT;
  p.git_dirty = WASHBOARD_GIT_DIRTY;
  p.ceres_version = CERES_VERSION_STRING;
  const render::GlContext& gl = render::shared_gl_context();
  p.mesa_renderer = gl.renderer();
  p.gl_version = gl.version();
  p.gl_backend = gl.backend();
  p.freetype_version = render::freetype_version();
  p.machine = machine_description();
  p.built_epoch_s = build_epoch_s();
  p.built_utc = iso8601_utc(p.built_epoch_s);
  return p;
}

}  // namespace washboard::report
