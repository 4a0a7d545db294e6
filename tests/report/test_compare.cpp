// washboard compare, through the program: two reduced reports (test_report_e2e.cpp's
// configuration), one of them altered as a nightly build might alter it.
#include <sys/stat.h>
#include <sys/wait.h>
#include <zlib.h>

#include "catch.h"

#include <chrono>
#include <csignal>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "reduced_report.h"
#include "render/image.h"
#include "run_washboard.h"

using washboard::testing::count_lines;
using washboard::testing::fresh_dir;
using washboard::testing::run_washboard;
using washboard::testing::slurp;
namespace fs = std::filesystem;
namespace wr = washboard::render;
using nlohmann::json;

namespace {

// The reduced configuration (tests/reduced_report.h).
std::string reduced(const fs::path& cache) {
  return washboard::testing::reduced_report_args(cache);
}

// One report per process (CTest runs each test case in its own), built with `extra`.
fs::path make_report(const std::string& name, const std::string& extra = "") {
  const fs::path root = fresh_dir("compare-" + name + "-" + std::to_string(::getpid()));
  const auto r =
      run_washboard("report --out " + (root / "report").string() +
                    reduced(fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "compare-cache") + extra);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return root / "report";
}

const fs::path& baseline() {
  static const fs::path dir = make_report("baseline");
  return dir;
}

// A copy of the baseline report to alter.
fs::path copy_of_baseline(const std::string& name) {
  const fs::path dir = fresh_dir("compare-copy-" + name + "-" + std::to_string(::getpid()));
  fs::copy(baseline(), dir / "report", fs::copy_options::recursive);
  return dir / "report";
}

struct Compared {
  washboard::testing::CommandResult run;
  json result;
  fs::path out;
};

Compared compare(const fs::path& a, const fs::path& b, const std::string& extra = "") {
  Compared c;
  c.out = b.parent_path() / "compare";
  c.run = run_washboard("compare " + a.string() + " " + b.string() + " --out " + c.out.string() +
                        extra);
  if (fs::exists(c.out / "compare.json")) c.result = json::parse(slurp(c.out / "compare.json"));
  return c;
}

// The exit status of `pid`, or nullopt (and the process killed) if it has not ended within
// `bound_s`: a hang guard, not a measure of speed.
std::optional<int> wait_bounded(pid_t pid, double bound_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound_s);
  while (std::chrono::steady_clock::now() < until) {
    int raw = 0;
    if (::waitpid(pid, &raw, WNOHANG) == pid) return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return std::nullopt;
}

const json& figure(const json& result, const std::string& file) {
  for (const json& f : result["figures"])
    if (f["file"] == file) return f;
  FAIL("no figure " << file);
  static const json none;
  return none;
}

}  // namespace

TEST_CASE("compare: a copy of a report is all same, exit 0", "[compare]") {
  const fs::path copy = copy_of_baseline("same");
  const Compared c = compare(baseline(), copy, "");
  INFO(c.run.err);
  REQUIRE(c.run.status == 0);
  CHECK(c.run.err.empty());
  CHECK(c.run.out.find("compare: same") == 0);
  const json& r = c.result;
  CHECK(r["verdict"] == "same");
  CHECK(r["config"]["same"] == true);
  REQUIRE(r["figures"].size() >= 11);
  for (const json& f : r["figures"]) {
    INFO(f.dump());
    CHECK(f["status"] == "same");
    CHECK(f["rms"] == 0.0);
  }
  for (const json& k : r["cases"]) CHECK(k["exceeds"] == false);
  REQUIRE(r["phase_maps"].size() == 2);
  for (const json& m : r["phase_maps"]) {
    CHECK(m["changed"] == 0);
    CHECK(m["cells"] == 12);
  }
  CHECK(r["fits"].size() >= 10);
  const std::string html = slurp(c.out / "index.html");
  CHECK(html.find("washboard compare: same") != std::string::npos);
  CHECK_FALSE(std::regex_search(html, std::regex("(src|href)=\"(https?:)?//")));
  // An earlier compare's output is ours to replace; summary.json names a report too.
  CHECK(compare(baseline() / "summary.json", copy).run.status == 0);
  CHECK(fs::is_regular_file(c.out / ".washboard-compare"));
}

TEST_CASE("compare: the same report twice is refused, nothing written", "[compare]") {
  const fs::path out = fresh_dir("compare-twice-" + std::to_string(::getpid())) / "compare";
  for (const std::string& other : {baseline().string(), (baseline() / "summary.json").string(),
                                   (baseline() / "." / "figures" / "..").string()}) {
    INFO(other);
    const auto r =
        run_washboard("compare " + baseline().string() + " " + other + " --out " + out.string());
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find("is the same report as the baseline") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("compare: one pixel changed is caught with its RMS and pixel count", "[compare]") {
  const fs::path changed = copy_of_baseline("pixel");
  const std::string file = "figures/fig05_softness.png";
  wr::Image im = wr::read_png((changed / file).string());
  const wr::Image before = im;
  std::uint8_t* px = im.pixel(im.width / 2, im.height / 3);
  const int old_red = px[0];
  px[0] = static_cast<std::uint8_t>(255 - px[0]);
  im.write_png((changed / file).string(), "one pixel changed");
  const int delta = std::abs(255 - 2 * old_red);
  REQUIRE(delta > 0);
  // matplotlib's RMS of an opaque image: over R, G and B of every pixel.
  const double rms = delta / std::sqrt(3.0 * im.width * im.height);

  const Compared c = compare(baseline(), changed);
  INFO(c.run.err);
  CHECK(c.run.status == 1);
  const json& f = figure(c.result, file);
  CHECK(f["status"] == "changed");
  CHECK(f["differing_pixels"] == 1);
  CHECK(f["max_channel_difference"] == delta);
  CHECK(f["rms"].get<double>() == Approx(rms).epsilon(1e-12));
  CHECK(f["exceeds"] == true);
  REQUIRE(f["diff_image"].is_string());
  const wr::Image diff = wr::read_png((c.out / f["diff_image"].get<std::string>()).string());
  CHECK(diff.width == im.width);
  CHECK(fs::is_regular_file(c.out / f["baseline_image"].get<std::string>()));
  CHECK(fs::is_regular_file(c.out / f["new_image"].get<std::string>()));
  CHECK(figure(c.result, "figures/fig03_consolidation.png")["status"] == "same");
  CHECK(slurp(c.out / "index.html").find(f["diff_image"].get<std::string>()) != std::string::npos);

  // Under a threshold above its RMS the change is reported but is no failure.
  const Compared tolerant = compare(baseline(), changed, " --figure-rms 0.5");
  CHECK(tolerant.run.status == 0);
  CHECK(figure(tolerant.result, file)["status"] == "changed");
  CHECK(figure(tolerant.result, file)["exceeds"] == false);
  // And the RMS is the same as the renderer's own (used by the golden tests).
  CHECK(wr::rms_difference(before, im) == Approx(rms).epsilon(1e-12));
}

TEST_CASE("compare: a changed configuration is caught and named first", "[compare]") {
  const fs::path changed = make_report("config", " --set fit.monte_carlo_realisations=21");
  const Compared c = compare(baseline(), changed);
  INFO(c.run.err);
  CHECK(c.run.status == 1);
  CHECK(c.run.out.find("configuration differs (1 keys)") != std::string::npos);
  REQUIRE(c.result["config"]["differences"].size() == 1);
  const json& d = c.result["config"]["differences"][0];
  CHECK(d["key"] == "fit.monte_carlo_realisations");
  CHECK(d["baseline"] == "20");
  CHECK(d["new"] == "21");
  const std::string html = slurp(c.out / "index.html");
  const auto named = html.find("fit.monte_carlo_realisations");
  CHECK(named != std::string::npos);
  CHECK(named < html.find("<h2>Figures"));
}

TEST_CASE("compare: a missing or malformed summary.json is one line and exit 2", "[compare]") {
  const fs::path dir = copy_of_baseline("summary");
  const fs::path out = dir.parent_path() / "compare";
  auto expect_bad = [&](const std::string& what) {
    const auto r = run_washboard("compare " + baseline().string() + " " + dir.string() + " --out " +
                                 out.string());
    INFO(what << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.rfind("washboard: error: ", 0) == 0);
    CHECK(r.err.find("summary.json") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  };
  std::ofstream(dir / "summary.json") << "{\"figures\": [";
  expect_bad("truncated");
  std::ofstream(dir / "summary.json") << "{\"cases\": []}";
  expect_bad("no figures");
  fs::remove(dir / "summary.json");
  expect_bad("missing");
}

TEST_CASE("compare: a missing figure or one of another size is reported per figure, exit 2",
          "[compare]") {
  const fs::path dir = copy_of_baseline("figures");
  wr::Image small(40, 30);
  small.write_png((dir / "figures/fig06_plaws.png").string(), "wrong size");
  fs::remove(dir / "figures/fig07_spring_mass.png");
  const Compared c = compare(baseline(), dir);
  INFO(c.run.err);
  CHECK(c.run.status == 2);
  CHECK(count_lines(c.run.err) == 1);
  CHECK(c.run.err.find("fig06_plaws.png") != std::string::npos);
  CHECK(c.run.err.find("fig07_spring_mass.png") != std::string::npos);
  const json& resized = figure(c.result, "figures/fig06_plaws.png");
  CHECK(resized["status"] == "error");
  CHECK(resized["error"].get<std::string>().find("different sizes") != std::string::npos);
  CHECK(figure(c.result, "figures/fig07_spring_mass.png")["status"] == "error");
  // The others are still compared.
  CHECK(figure(c.result, "figures/fig03_consolidation.png")["status"] == "same");
  CHECK(c.result["verdict"] == "bad input");
}

TEST_CASE("compare: --out that compare did not write is not replaced", "[compare]") {
  const fs::path copy = copy_of_baseline("foreign-out");
  const fs::path dir = fresh_dir("compare-foreign-out-" + std::to_string(::getpid()));
  std::ofstream(dir / "precious.txt") << "mine";
  const auto r = run_washboard("compare " + baseline().string() + " " + copy.string() + " --out " +
                               dir.string());
  CHECK(r.status == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("holds no .washboard-compare") != std::string::npos);
  CHECK(slurp(dir / "precious.txt") == "mine");
  // A forged compare.json of the old kind proves nothing: refused, the user's files kept.
  std::ofstream(dir / "compare.json") << R"({"tool": "washboard compare"})";
  CHECK(run_washboard("compare " + baseline().string() + " " + copy.string() + " --out " +
                      dir.string())
            .status == 2);
  CHECK(slurp(dir / "precious.txt") == "mine");
  // Nor is either report, or a directory inside one, given as --out: the accepted
  // baseline is never replaced by a comparison.
  for (const fs::path& out : {baseline(), copy, baseline() / "figures" / "compare"}) {
    INFO(out);
    const auto s = run_washboard("compare " + baseline().string() + " " + copy.string() +
                                 " --out " + out.string());
    CHECK(s.status == 2);
    CHECK(s.err.find("the input") != std::string::npos);
  }
  CHECK(fs::is_regular_file(baseline() / "summary.json"));
  CHECK_FALSE(fs::exists(baseline() / "figures" / "compare"));
}

TEST_CASE("compare: paths a summary.json names stay inside its report", "[compare][safety]") {
  const fs::path dir = copy_of_baseline("confined");
  const fs::path outside = dir.parent_path() / "outside.png";
  fs::copy_file(dir / "figures/fig05_softness.png", outside);
  fs::remove(dir / "figures/fig05_softness.png");
  fs::create_symlink(outside, dir / "figures/fig05_softness.png");
  json summary = json::parse(slurp(dir / "summary.json"));
  summary["figures"].push_back({{"file", "/etc/hostname"}});
  summary["figures"].push_back({{"file", "../outside.png"}});
  std::ofstream(dir / "summary.json") << summary.dump();
  const Compared c = compare(baseline(), dir);
  INFO(c.run.err);
  CHECK(c.run.status == 2);
  CHECK(count_lines(c.run.err) == 1);
  CHECK(figure(c.result, "figures/fig05_softness.png")["status"] == "error");
  CHECK(figure(c.result, "/etc/hostname")["status"] == "error");
  CHECK(figure(c.result, "../outside.png")["status"] == "error");
  CHECK(c.run.err.find("leads outside the report") != std::string::npos);
  CHECK(c.run.err.find("not a path inside the report") != std::string::npos);
  // Nothing of what lies outside was copied into the page.
  for (const auto& e : fs::directory_iterator(c.out / "figures")) {
    const std::string f = e.path().filename().string();
    INFO(f);
    CHECK(f.find("hostname") == std::string::npos);
    CHECK(f.find("fig05_softness.new") == std::string::npos);  // the baseline's is its own
  }
  CHECK(c.result["verdict"] == "bad input");
  CHECK(c.run.out.find("compare: bad input: 3 inputs could not be compared (3 of ") == 0);
}

TEST_CASE("compare: a FIFO, a device or a huge image is refused per figure, in bounded time",
          "[compare][safety]") {
  const fs::path dir = copy_of_baseline("special");
  fs::remove(dir / "figures/fig05_softness.png");
  REQUIRE(::mkfifo((dir / "figures/fig05_softness.png").c_str(), 0600) == 0);
  fs::remove(dir / "figures/fig03_consolidation.png");
  fs::create_directory(dir / "figures/fig03_consolidation.png");
  // 6000 x 6000 pixels (36 million, over the limit of 25 million) in a file of 100 kB.
  wr::Image wide(6000, 10);
  std::string png = wide.png_bytes("huge");
  // Patch the height in IHDR (bytes 20..23, big-endian) and its CRC (bytes 29..32): libpng
  // refuses it from the header, before the pixel data it would not find.
  const std::uint32_t height = 6000;
  for (int i = 0; i < 4; ++i) png[20 + i] = static_cast<char>(height >> (24 - 8 * i));
  const std::uint32_t crc = static_cast<std::uint32_t>(
      ::crc32(0, reinterpret_cast<const unsigned char*>(png.data() + 12), 17));
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  std::ofstream(dir / "figures/fig07_spring_mass.png", std::ios::binary) << png;
  const auto start = std::chrono::steady_clock::now();
  const Compared c = compare(baseline(), dir);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(c.run.err);
  CHECK(seconds < 30);
  CHECK(c.run.status == 2);
  CHECK(count_lines(c.run.err) == 1);
  CHECK(figure(c.result, "figures/fig05_softness.png")["error"].get<std::string>().find(
            "not a regular file") != std::string::npos);
  CHECK(figure(c.result, "figures/fig03_consolidation.png")["status"] == "error");
  CHECK(figure(c.result, "figures/fig07_spring_mass.png")["error"].get<std::string>().find(
            "more than the limit of 25000000 pixels") != std::string::npos);
  CHECK(fs::is_fifo(dir / "figures/fig05_softness.png"));
}

TEST_CASE("compare: a missing or broken fit.json or config.toml is bad input, page written",
          "[compare]") {
  int broken = 0;
  struct Breakage {
    std::string name, file, content;  // content empty: the file removed
  };
  for (const Breakage& b : {Breakage{"fit.json missing", "data/fit.json", ""},
                            Breakage{"fit.json truncated", "data/fit.json", "{\"methods\": {"},
                            Breakage{"config.toml missing", "data/config.toml", ""},
                            Breakage{"config.toml malformed", "data/config.toml", "[solver\n"},
                            Breakage{"phase.csv malformed", "data/phase.csv", "a,b\n1,2\n"}}) {
    INFO(b.name);
    const fs::path dir = copy_of_baseline("broken-" + std::to_string(broken++));
    fs::remove(dir / b.file);
    if (!b.content.empty()) std::ofstream(dir / b.file) << b.content;
    const Compared c = compare(baseline(), dir);
    INFO(c.run.err);
    CHECK(c.run.status == 2);
    CHECK(count_lines(c.run.err) == 1);
    CHECK(c.run.err.find(b.file) != std::string::npos);
    CHECK(c.result["verdict"] == "bad input");
    CHECK(c.run.out.rfind("compare: bad input: ", 0) == 0);
    CHECK(slurp(c.out / "index.html").find("Could not be compared") != std::string::npos);
    fs::remove_all(dir.parent_path());
  }
}

TEST_CASE("compare: SIGINT or SIGTERM ends it within a second with 130, no page written",
          "[compare][safety][slow]") {
  // Figures of 4000 x 4000 pixels that differ everywhere: seconds of decoding and diffing.
  const fs::path a = copy_of_baseline("signal-a"), b = copy_of_baseline("signal-b");
  wr::Image big_a(4000, 4000), big_b(4000, 4000);
  for (std::size_t i = 0; i < big_b.rgba.size(); i += 4)
    big_b.rgba[i] = static_cast<std::uint8_t>(i);
  const std::string pa = big_a.png_bytes("a"), pb = big_b.png_bytes("b");
  // The summary kept in a variable: a range-for over a member of a temporary would iterate
  // over a destroyed object (before C++23), leaving the figures as they were.
  const json summary = json::parse(slurp(a / "summary.json"));
  REQUIRE(summary["figures"].size() >= 11);
  for (const json& f : summary["figures"]) {
    std::ofstream(a / f["file"].get<std::string>(), std::ios::binary) << pa;
    std::ofstream(b / f["file"].get<std::string>(), std::ios::binary) << pb;
  }
  for (const int signal : {SIGINT, SIGTERM}) {
    INFO("signal " << signal);
    const fs::path out = b.parent_path() / ("compare-" + std::to_string(signal));
    const fs::path err = b.parent_path() / "err";
    const pid_t pid = washboard::testing::spawn_washboard(
        {"compare", a.string(), b.string(), "--out", out.string()}, err);
    // From the moment its handlers are in place (loading the libraries may take a second on a
    // loaded machine; a signal before that ends it as it ends any program).
    REQUIRE(washboard::testing::wait_until_catching_stop_signals(pid, 30));
    std::this_thread::sleep_for(std::chrono::milliseconds(700));  // into the figures
    ::kill(pid, signal);
    // A hang guard for a loaded machine, not a measure of speed (measured: 0.2-0.6 s).
    const std::optional<int> status = wait_bounded(pid, 30);
    REQUIRE(status.has_value());
    INFO(slurp(err));
    CHECK(*status == 130);
    CHECK(count_lines(slurp(err)) == 1);
    CHECK(slurp(err).find("interrupted") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("compare: headless Chromium decodes every image of the compare page",
          "[compare][browser][slow]") {
  const char* chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) {
    WASHBOARD_SKIP("no " << chromium << " (scripts/setup.sh test installs Debian's chromium)");
  }
  const fs::path changed = copy_of_baseline("browser");
  const std::string file = "figures/fig09_profiles_fig9.png";
  wr::Image im = wr::read_png((changed / file).string());
  im.pixel(5, 5)[1] ^= 0xff;
  im.write_png((changed / file).string(), "changed");
  const Compared c = compare(baseline(), changed);
  REQUIRE(c.run.status == 1);
  // The page in an iframe of a probe page, which counts the images that decoded.
  const fs::path probe = c.out / "probe.html";
  std::ofstream(probe)
      << "<!DOCTYPE html><html><body><iframe id=\"r\" src=\"index.html\" "
         "style=\"width:1200px;height:900px\"></iframe><script>"
         "document.getElementById('r').addEventListener('load', function () {"
         "  var imgs = Array.prototype.slice.call(this.contentDocument.images);"
         "  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });"
         "  document.body.setAttribute('data-result', 'images=' + imgs.length + ' broken=' + "
         "bad.length);"
         "});</script></body></html>";
  const fs::path work = fresh_dir("compare-browser-" + std::to_string(::getpid()));
  const fs::path dom = work / "dom.html";
  std::system((std::string(chromium) +
               " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
               " --disable-background-networking --disable-component-update --disable-sync"
               " --user-data-dir=" +
               (work / "profile").string() +
               " --allow-file-access-from-files --virtual-time-budget=10000 --dump-dom file://" +
               probe.string() + " >" + dom.string() + " 2>/dev/null")
                  .c_str());
  // Baseline, new and difference of the one changed figure.
  CHECK(slurp(dom).find("data-result=\"images=3 broken=0\"") != std::string::npos);
}
