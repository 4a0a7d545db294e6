// The report's cached fit (pipeline/fit.h cached_fit, key "fit 1"), on the built-in data with
// a few Monte-Carlo re-fits: a hit is the fresh fit field for field (its fit.json text and its
// encoding byte for byte), only the same inputs and code are served (one data byte, one
// option, the vehicle pressure, the truth's recipe, the code identity: a miss), a damaged
// entry is computed again and replaced, and a disabled cache (--no-cache) computes every time.
#include "cache_entries.h"
#include "catch.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "core/file_cache.h"
#include "fit/report_codec.h"
#include "pipeline/code_identity.h"
#include "pipeline/fit.h"

namespace wa = washboard::app;
namespace wf = washboard::fit;
namespace fs = std::filesystem;

namespace {

using washboard::testing::entries;
using washboard::testing::fresh;
using washboard::testing::key_of;

wa::Config few_refits(const std::vector<std::string>& more = {}) {
  std::vector<std::string> overrides = {"fit.monte_carlo_realisations=4"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return wa::load_config("", overrides);
}

const std::string& builtin_text() {
  static const std::string text = wa::consolidation_text("");
  return text;
}

// The fit and whether it was served.
struct Fitted {
  wf::FitReport report;
  bool from_cache = true;
};

Fitted fit_once(const wa::Config& config, const washboard::core::FileCache& cache,
                const std::string& identity = "fit identity A",
                const std::string& text = builtin_text()) {
  Fitted out;
  out.report = wa::cached_fit(config, text, "", cache, identity, &out.from_cache);
  return out;
}

}  // namespace

TEST_CASE("fit cache: a hit is the fresh fit, byte for byte", "[pipeline][fit_cache]") {
  const fs::path dir = fresh("fit-cache-hit") / "stages";
  const washboard::core::FileCache cache(dir.string());
  const wa::Config config = few_refits();
  const Fitted first = fit_once(config, cache);
  CHECK_FALSE(first.from_cache);
  REQUIRE(first.report.truth.has_value());  // the built-in data's recipe is the truth
  REQUIRE(first.report.methods.size() == 2);
  REQUIRE(first.report.methods[0].monte_carlo.has_value());
  CHECK(first.report.methods[0].monte_carlo->realisations == 4);
  REQUIRE(entries(dir).size() == 1);
  const std::string key = key_of(entries(dir).front());
  CHECK(key.rfind("fit 1|fit identity A|data=", 0) == 0);
  CHECK(key.find("|source=23:built-in synthetic data|") != std::string::npos);
  CHECK(key.find("|truth=masses ") != std::string::npos);

  const Fitted again = fit_once(config, cache);
  CHECK(again.from_cache);
  CHECK(wf::to_json_text(again.report) == wf::to_json_text(first.report));
  // Every field, not only those fit.json shows (the readings, log10 c, the refits).
  CHECK(wf::encode_report(again.report) == wf::encode_report(first.report));
  CHECK(again.report.methods[0].wall_s == first.report.methods[0].wall_s);  // the stored fit's
  CHECK(entries(dir).size() == 1);

  // compute_fit on the same inputs: the same numbers (its times aside).
  wf::FitReport direct = wa::compute_fit(config, "");
  direct.methods[0].wall_s = first.report.methods[0].wall_s;
  direct.methods[1].wall_s = first.report.methods[1].wall_s;
  direct.methods[0].monte_carlo->wall_s = first.report.methods[0].monte_carlo->wall_s;
  if (direct.methods[1].monte_carlo)
    direct.methods[1].monte_carlo->wall_s = first.report.methods[1].monte_carlo->wall_s;
  CHECK(wf::to_json_text(direct) == wf::to_json_text(first.report));
}

TEST_CASE("fit cache: only the same inputs and code are served", "[pipeline][fit_cache]") {
  const fs::path root = fresh("fit-cache-inputs");
  const fs::path dir = root / "stages";
  const washboard::core::FileCache cache(dir.string());
  const wa::Config config = few_refits();
  const Fitted first = fit_once(config, cache);
  REQUIRE_FALSE(first.from_cache);
  REQUIRE(fit_once(config, cache).from_cache);

  // One byte of the data: the last reading's last digit.
  std::string text = builtin_text();
  REQUIRE(text.size() > 10);
  const std::size_t last = text.size() - 2;
  REQUIRE(text[last] >= '0');
  REQUIRE(text[last] <= '9');
  text[last] = text[last] == '9' ? '8' : char(text[last] + 1);
  const Fitted changed = fit_once(config, cache, "fit identity A", text);
  CHECK_FALSE(changed.from_cache);
  CHECK(changed.report.methods[0].loads.back().readings.back().settlement_mm !=
        first.report.methods[0].loads.back().readings.back().settlement_mm);
  CHECK(fit_once(config, cache, "fit identity A", text).from_cache);

  // One option at a time.
  for (const char* option :
       {"fit.right_points=9", "fit.left_points=5", "fit.monte_carlo_realisations=3",
        "fit.monte_carlo_seed=2", "fit.exclude_masses_kg=[]", "fit.methods=[\"paper\"]",
        "vehicle.mass_kg=1200"}) {
    INFO(option);
    const wa::Config other = few_refits({option});
    CHECK_FALSE(fit_once(other, cache).from_cache);
    CHECK(fit_once(other, cache).from_cache);
  }
  // Options the configuration has no key for.
  wa::Config rtol = config;
  rtol.fit.options.global_ode_rtol = 2e-9;
  CHECK_FALSE(fit_once(rtol, cache).from_cache);
  wa::Config width = config;
  width.fit.options.global_smooth_min_width_log10c = std::nextafter(0.05, 1.0);  // one ulp
  CHECK_FALSE(fit_once(width, cache).from_cache);

  // Another recipe as the truth (the same seed, so it is still taken as the data's).
  std::ifstream in(fs::path(WASHBOARD_SOURCE_DIR) / "samples" / "synthetic.toml");
  std::string recipe{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::size_t at = recipe.find("noise_sigma_mm = 0.002");
  REQUIRE(at != std::string::npos);
  recipe.replace(at, 22, "noise_sigma_mm = 0.003");
  std::ofstream(root / "recipe.toml") << recipe;
  wa::Config other_truth = config;
  other_truth.fit.synth_recipe_file = (root / "recipe.toml").string();
  const Fitted truth = fit_once(other_truth, cache);
  CHECK_FALSE(truth.from_cache);
  REQUIRE(truth.report.truth.has_value());

  // The code identity: the same inputs under another are computed again, both kept.
  CHECK_FALSE(fit_once(config, cache, "fit identity B").from_cache);
  CHECK(fit_once(config, cache, "fit identity B").from_cache);
  CHECK(fit_once(config, cache, "fit identity A").from_cache);
  CHECK_FALSE(fit_once(config, cache, wa::fit_code_identity()).from_cache);
  // The default is the program's identity.
  bool served = false;
  wa::cached_fit(config, builtin_text(), "", cache, &served);
  CHECK(served);
}

TEST_CASE("fit cache: a damaged entry is computed again and replaced", "[pipeline][fit_cache]") {
  const fs::path dir = fresh("fit-cache-damaged") / "stages";
  const washboard::core::FileCache cache(dir.string());
  const wa::Config config = few_refits();
  const Fitted first = fit_once(config, cache);
  REQUIRE(entries(dir).size() == 1);
  const std::string key = key_of(entries(dir).front());
  const std::string good = *cache.get(key);
  // Whole entries (their checksums right) that are not a fit's: no MessagePack, MessagePack of
  // something else (a case run's kind, fit.json's tree), the fit's own bytes truncated.
  const std::vector<std::uint8_t> other = nlohmann::json::to_msgpack({{"t_s", {0}}});
  const std::vector<std::uint8_t> fit_json = nlohmann::json::to_msgpack(wf::to_json(first.report));
  for (const std::string& damaged :
       {std::string("not MessagePack"), std::string(other.begin(), other.end()),
        std::string(fit_json.begin(), fit_json.end()), good.substr(0, good.size() / 2),
        good.substr(0, good.size() - 1)}) {
    INFO(damaged.size() << " bytes");
    cache.put(key, damaged);
    REQUIRE(cache.get(key) == damaged);
    const Fitted run = fit_once(config, cache);
    CHECK_FALSE(run.from_cache);
    CHECK(run.report.methods[1].vehicle.alpha.value == first.report.methods[1].vehicle.alpha.value);
    const auto replaced = cache.get(key);
    REQUIRE(replaced.has_value());
    CHECK(*replaced != damaged);
    CHECK_NOTHROW(wf::decode_report(*replaced));
    const Fitted served = fit_once(config, cache);
    CHECK(served.from_cache);
    CHECK(wf::to_json_text(served.report) == wf::to_json_text(run.report));
  }
  CHECK(entries(dir).size() == 1);
}

TEST_CASE("fit cache: a disabled cache computes every time", "[pipeline][fit_cache]") {
  const washboard::core::FileCache none("");
  const wa::Config config = few_refits();
  CHECK_FALSE(fit_once(config, none).from_cache);
  CHECK_FALSE(fit_once(config, none).from_cache);
}

TEST_CASE("fit cache: the fit's code identity is the build's, apart from sim's",
          "[pipeline][fit_cache][identity]") {
  const std::string& id = wa::fit_code_identity();
  const std::string prefix = " fit ";
  const std::size_t at = id.find(prefix);
  REQUIRE(at != std::string::npos);
  CHECK(id.rfind("washboard ", 0) == 0);
  const std::string digest = id.substr(at + prefix.size());
  CHECK(digest.size() == 64);
  CHECK(digest.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(wa::sim_code_identity().find(digest) == std::string::npos);
  // The header the build generated (pipeline/CMakeLists.txt) defines it and lists fit's and
  // law's sources, what they include, and the libraries.
  std::ifstream in(fs::path(WASHBOARD_BINARY).parent_path() / "pipeline" / "generated" /
                   "fit_code_identity.h");
  const std::string header{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(header.find("#define WASHBOARD_FIT_CODE_IDENTITY \"" + digest + "\"") != std::string::npos);
  for (const char* listed : {" fit/fit.cpp\n", " fit/report_codec.cpp\n", " fit/CMakeLists.txt\n",
                             " law/softness_law.cpp\n", " law/CMakeLists.txt\n",
                             " core/normal_deviates.cpp\n", " ceres ", " eigen "}) {
    INFO(listed);
    CHECK(header.find(listed) != std::string::npos);
  }
  for (const char* not_listed : {" sim/", " render/", " report/", " pipeline/"}) {
    INFO(not_listed);
    CHECK(header.find(not_listed) == std::string::npos);
  }
}
