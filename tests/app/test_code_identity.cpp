// The identities that key the cached runs and the cached fit (pipeline/code_identity.h,
// cmake/code_identity.cmake): each changes with the code that computes them and with nothing
// else, so a rebuilt program can never be served a result that older code computed.
#include "catch.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/file_cache.h"
#include "pipeline/case_cache.h"
#include "pipeline/code_identity.h"
#include "run_washboard.h"

namespace fs = std::filesystem;
namespace wa = washboard::app;
using washboard::testing::fresh_dir;
using washboard::testing::slurp;

namespace {

// The identity cmake/code_identity.cmake writes for the sources under `root` ("" when the
// script failed).
std::string identity_of(const fs::path& root, const std::string& toolchain = "test toolchain",
                        const std::string& roots = "sim") {
  const fs::path header = root / "identity.h";
  const std::string command = "\"" WASHBOARD_CMAKE_COMMAND "\" -DSOURCE_DIR=" + root.string() +
                              " \"-DROOTS=" + roots + "\" -DNAME=ID -DOUTPUT=" + header.string() +
                              " \"-DTOOLCHAIN=" + toolchain + "\" -P " +
                              (root / "cmake" / "code_identity.cmake").string() + " >/dev/null";
  if (std::system(command.c_str()) != 0) return "";
  const std::string text = slurp(header);
  const std::size_t at = text.find("#define ID \"");
  return at == std::string::npos ? "" : text.substr(at + 12, 64);
}

void append(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::app) << text;
}

}  // namespace

TEST_CASE(
    "code identity: a sim source or a header sim includes changes it, render and the page do not",
    "[identity]") {
  const fs::path root = fresh_dir("code-identity") / "tree";
  fs::create_directories(root);
  for (const char* dir : {"sim", "core", "profile", "render", "report", "cmake"}) {
    fs::copy(fs::path(WASHBOARD_SOURCE_DIR) / dir, root / dir, fs::copy_options::recursive);
  }
  const std::string before = identity_of(root);
  REQUIRE(before.size() == 64);
  CHECK(identity_of(root) == before);  // the same sources: the same identity

  // The renderer and the page: every run is reused.
  append(root / "render" / "canvas.cpp", "\n// a change to the renderer\n");
  append(root / "report" / "page.cpp", "\n// a change to the page\n");
  CHECK(identity_of(root) == before);

  // The MacCormack kernel, included by its two builds: no run is reused.
  const fs::path kernel = root / "sim" / "detail" / "maccormack_kernel.inc";
  const std::string kernel_text = slurp(kernel);
  append(kernel, "\n// a change to the kernel\n");
  const std::string changed = identity_of(root);
  CHECK(changed.size() == 64);
  CHECK(changed != before);
  std::ofstream(kernel, std::ios::trunc) << kernel_text;
  CHECK(identity_of(root) == before);

  // A core header sim includes, and the .cpp of one.
  append(root / "core" / "physical_constants.h", "\n// a changed constant\n");
  const std::string constants = identity_of(root);
  CHECK(constants != before);
  append(root / "core" / "task_pool.cpp", "\n// a changed pool\n");
  CHECK(identity_of(root) != constants);
  // A file sim starts to include is part of it from then on.
  std::ofstream(root / "core" / "new_thing.h") << "// new\n";
  const std::string without = identity_of(root);
  append(root / "sim" / "grid.cpp", "\n#include \"core/new_thing.h\"\n");
  const std::string with = identity_of(root);
  CHECK(with != without);
  append(root / "core" / "new_thing.h", "// changed\n");
  CHECK(identity_of(root) != with);

  // The compiler and its flags.
  CHECK(identity_of(root, "other toolchain") != identity_of(root));
}

TEST_CASE("code identity: fit's changes with fit, law and what they include, not with sim",
          "[identity]") {
  // The report's cached fit (pipeline/fit.h) is keyed by the identity of roots fit and law.
  const fs::path root = fresh_dir("code-identity-fit") / "tree";
  fs::create_directories(root);
  for (const char* dir : {"fit", "law", "sim", "core", "profile", "report", "cmake"}) {
    fs::copy(fs::path(WASHBOARD_SOURCE_DIR) / dir, root / dir, fs::copy_options::recursive);
  }
  auto fit_identity = [&](const std::string& toolchain = "test toolchain") {
    return identity_of(root, toolchain, "fit|law");
  };
  const std::string before = fit_identity();
  REQUIRE(before.size() == 64);
  CHECK(identity_of(root) != before);  // sim's is another
  // sim's code: every fit is reused.
  append(root / "sim" / "grid.cpp", "\n// a change to the solver\n");
  CHECK(fit_identity() == before);
  // The fit, its codec, the law, a core file the fit includes: none is.
  for (const char* file : {"fit/fit_global.cpp", "fit/report_codec.cpp", "fit/CMakeLists.txt",
                           "law/softness_law.cpp", "core/normal_deviates.cpp"}) {
    INFO(file);
    const std::string text = slurp(root / file);
    append(root / file, "\n// a change\n");
    CHECK(fit_identity() != before);
    std::ofstream(root / file, std::ios::trunc) << text;
    CHECK(fit_identity() == before);
  }
  CHECK(fit_identity("other toolchain") != before);
}

TEST_CASE("code identity: the program's is its sources' as the build wrote it", "[identity]") {
  // The headers the build generated beside the program (pipeline/CMakeLists.txt), regenerated
  // from the sources now: the same, so the program was built from these sim and fit sources.
  const struct {
    const char *header, *define, *roots, *word;
    const std::string& identity;
  } built[] = {{"sim_code_identity.h", "WASHBOARD_SIM_CODE_IDENTITY", "sim", " sim ",
                wa::sim_code_identity()},
               {"fit_code_identity.h", "WASHBOARD_FIT_CODE_IDENTITY", "fit|law", " fit ",
                wa::fit_code_identity()}};
  for (const auto& b : built) {
    INFO(b.header);
    const fs::path generated =
        fs::path(WASHBOARD_BINARY).parent_path() / "pipeline" / "generated" / b.header;
    const std::string text = slurp(generated);
    const std::string define = std::string("#define ") + b.define + " \"";
    REQUIRE(text.find(define) != std::string::npos);
    const std::size_t at = text.find("//   toolchain ") + 15;
    const std::string toolchain = text.substr(at, text.find('\n', at) - at);
    const fs::path root = fresh_dir("code-identity-program");
    fs::create_directories(root / "cmake");
    const std::string id = text.substr(text.find(define) + define.size(), 64);
    const std::string command =
        "\"" WASHBOARD_CMAKE_COMMAND "\" -DSOURCE_DIR=" WASHBOARD_SOURCE_DIR " \"-DROOTS=" +
        std::string(b.roots) + "\" -DNAME=ID -DOUTPUT=" + (root / "id.h").string() +
        " \"-DTOOLCHAIN=" + toolchain + "\" -P " WASHBOARD_SOURCE_DIR "/cmake/code_identity.cmake";
    REQUIRE(std::system(command.c_str()) == 0);
    CHECK(slurp(root / "id.h").find("#define ID \"" + id + "\"") != std::string::npos);
    CHECK(b.identity.find(b.word + id) != std::string::npos);
  }
}

TEST_CASE("code identity: runs cached under one identity are not another's", "[identity]") {
  const wa::Config config =
      wa::load_config("", {"solver.duration_s=60", "solver.grid=\"per-wavelength\"",
                           "case.fig9.snapshots_s=[]", "case.fig10.snapshots_s=[]"});
  const washboard::core::FileCache cache((fresh_dir("code-identity-cache") / "stages").string());
  auto run = [&](const std::string& identity) {
    washboard::report::CaseRun r{"fig9", "Table 1", {}, config.solver, config.cases.front()};
    r.solver.method = washboard::sim::Method::kQuasiStatic;
    wa::run_cached(r, config, cache, identity);
    return r;
  };
  const auto a = run("washboard 0.1.0 sim aaaa");
  CHECK_FALSE(a.from_cache);
  const auto again = run("washboard 0.1.0 sim aaaa");
  CHECK(again.from_cache);
  CHECK(again.result.amplitude_m == a.result.amplitude_m);
  const auto b = run("washboard 0.1.0 sim bbbb");
  CHECK_FALSE(b.from_cache);  // computed again, although its inputs are the same
  CHECK(run("washboard 0.1.0 sim bbbb").from_cache);
  CHECK(run("washboard 0.1.0 sim aaaa").from_cache);  // both kept, each under its own
  // The program's own identity is neither.
  CHECK_FALSE(run(wa::sim_code_identity()).from_cache);
}
