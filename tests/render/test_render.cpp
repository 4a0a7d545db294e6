// Renderer tests: golden pixel checksums, determinism, geometry, bad input.
//
// Golden checksums live in tests/golden/render_checksums.txt, one line per figure:
//   <GL renderer> | <FreeType version> <TAB> <figure name> <TAB> <pixel sha256>
// with the reference images in tests/golden/render/<name>.png. Where this machine's key
// (renderer and FreeType) has no entries, the golden test is skipped with a warning.
// To accept the current pictures as golden (after looking at them!), run
//   WASHBOARD_UPDATE_GOLDEN=1 build/tests/test_render "[golden]"
// which rewrites this key's lines, and the reference images if they are of this key
// (tests/golden_images.h). On a mismatch the test writes the new image, a difference image
// and the RMS difference to WASHBOARD_TEST_OUTPUT_DIR/render.

#include "catch.h"

#include <unistd.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "golden_images.h"
#include "render/canvas.h"
#include "render/error.h"
#include "render/figure.h"
#include "render/figures.h"
#include "render/gl_context.h"
#include "render/text.h"
#include "render/ticks.h"
#include "render_samples/render_samples.h"

namespace fs = std::filesystem;
using namespace washboard::render;

namespace {

const FigureSize kGoldenSize{800, 600, 0};

fs::path output_dir() {
  fs::path p = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / "render";
  fs::create_directories(p);
  return p;
}

fs::path golden_file() {
  return fs::path(WASHBOARD_SOURCE_DIR) / "tests/golden/render_checksums.txt";
}
fs::path golden_images() {
  return fs::path(WASHBOARD_SOURCE_DIR) / "tests/golden/render";
}
fs::path golden_image(const std::string& name) {
  return golden_images() / (name + ".png");
}

std::string golden_key() {
  return shared_gl_context().renderer() + " | " + freetype_version();
}

// key -> name -> checksum, keeping other keys' lines intact on rewrite.
std::map<std::string, std::map<std::string, std::string>> read_goldens() {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::ifstream in(golden_file());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string key, name, sum;
    if (std::getline(ss, key, '\t') && std::getline(ss, name, '\t') && std::getline(ss, sum))
      out[key][name] = sum;
  }
  return out;
}

void write_goldens(const std::map<std::string, std::map<std::string, std::string>>& g) {
  std::ofstream out(golden_file());
  out << "# Golden pixel checksums (docs/architecture.md §7): renderer | FreeType <TAB> figure "
         "<TAB> sha256.\n# Update: WASHBOARD_UPDATE_GOLDEN=1 build/tests/test_render "
         "\"[golden]\"\n";
  for (const auto& [key, names] : g)
    for (const auto& [name, sum] : names) out << key << '\t' << name << '\t' << sum << '\n';
}

int count_dark(const Image& im, int x, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) n += im.pixel(x, y)[0] < 128;
  return n;
}

}  // namespace

TEST_CASE("pixel checksum follows the contract", "[render][image]") {
  Image im(1, 1);
  CHECK(im.pixel_sha256() == "216cdac02d66fc024131ae2a2c0a341f53c5101d096b9594fd5d0cf4841651f2");
}

TEST_CASE("PNG round trip, text chunks, no timestamp", "[render][image]") {
  Image im = render_sample("consolidation", {320, 240, 0});
  const fs::path path = output_dir() / "roundtrip.png";
  im.write_png(path.string(), "round trip");
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  CHECK(read_png(path.string()).pixel_sha256() == im.pixel_sha256());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes.find("tIME") == std::string::npos);
  CHECK(bytes.find("Software") != std::string::npos);
  CHECK(bytes.find("round trip") != std::string::npos);
  CHECK_THROWS_AS(im.write_png("/nonexistent-dir/x.png", ""), washboard::core::OutputError);
}

TEST_CASE("PNG encoder: any size, RGBA, noise; the same pixels give the same bytes",
          "[render][image]") {
  // Fewer rows than strips, one column, translucent pixels, incompressible noise.
  std::uint32_t seed = 12345;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {3, 2}, {1, 7}, {257, 131}}) {
    for (bool translucent : {false, true}) {
      Image im(w, h);
      for (auto& byte : im.rgba)
        byte = static_cast<std::uint8_t>((seed = seed * 1664525u + 1013904223u) >> 24);
      for (size_t i = 3; i < im.rgba.size(); i += 4)
        if (!translucent) im.rgba[i] = 255;
      INFO(w << "x" << h << (translucent ? " RGBA" : " RGB"));
      const fs::path a = output_dir() / "enc_a.png", b = output_dir() / "enc_b.png";
      im.write_png(a.string(), "encoder");
      im.write_png(b.string(), "encoder");
      const Image back = read_png(a.string());
      CHECK(back.width == w);
      CHECK(back.height == h);
      CHECK(back.rgba == im.rgba);
      std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
      CHECK(std::string(std::istreambuf_iterator<char>(fa), {}) ==
            std::string(std::istreambuf_iterator<char>(fb), {}));
    }
  }
}

TEST_CASE("golden checksums of every figure type", "[render][golden]") {
  const std::string key = golden_key();
  const bool update = std::getenv("WASHBOARD_UPDATE_GOLDEN") != nullptr;
  auto goldens = read_goldens();
  if (!update && goldens.find(key) == goldens.end()) {
    WASHBOARD_SKIP("no golden checksums for '" << key << "'. Known keys: " << goldens.size()
                                               << ". Add them with WASHBOARD_UPDATE_GOLDEN=1.");
  }
  const bool update_images =
      update && washboard::testing::updates_reference_images(golden_images(), key);
  for (const std::string& name : sample_names()) {
    INFO("figure " << name);
    const Image im = render_sample(name, kGoldenSize);
    const std::string sum = im.pixel_sha256();
    if (update) {
      goldens[key][name] = sum;
      if (update_images) im.write_png(golden_image(name).string(), "golden " + name);
      continue;
    }
    const auto it = goldens[key].find(name);
    if (it == goldens[key].end()) {
      FAIL_CHECK("no golden checksum for " << name);
      continue;
    }
    if (it->second == sum) continue;
    const fs::path out = output_dir();
    im.write_png((out / (name + ".new.png")).string(), "new " + name);
    std::string rms = "no reference image";
    if (fs::exists(golden_image(name))) {
      const Image ref = read_png(golden_image(name).string());
      difference_image(ref, im).write_png((out / (name + ".diff.png")).string(), "diff " + name);
      rms = std::to_string(rms_difference(ref, im)) + " against the reference image of '" +
            washboard::testing::reference_images_key(golden_images()) + "'";
    }
    FAIL_CHECK(name << ": pixel checksum " << sum << " != golden " << it->second
                    << "; RMS difference " << rms << "; new and diff images in " << out.string());
  }
  if (update) write_goldens(goldens);
}

TEST_CASE("golden: an update on another renderer's key leaves the reference images",
          "[render][image]") {
  namespace wt = washboard::testing;
  const fs::path images = output_dir() / "reference-key";
  fs::remove_all(images);
  // No key named yet: the first update names its own and rewrites the images.
  CHECK(wt::updates_reference_images(images, "llvmpipe A | FreeType 1"));
  CHECK(wt::reference_images_key(images) == "llvmpipe A | FreeType 1");
  // Another key's update keeps them, and keeps them of the first key.
  CHECK_FALSE(wt::updates_reference_images(images, "llvmpipe B | FreeType 2"));
  CHECK(wt::reference_images_key(images) == "llvmpipe A | FreeType 1");
  CHECK(wt::updates_reference_images(images, "llvmpipe A | FreeType 1"));
  // The repository's images are of a key that has checksums in the file.
  const std::string of = wt::reference_images_key(golden_images());
  CHECK(read_goldens().count(of) == 1);
}

TEST_CASE("same figure twice gives the same pixels", "[render][determinism]") {
  for (const std::string& name : {std::string("softness"), std::string("phase_shaded")}) {
    const std::string a = render_sample(name, kGoldenSize).pixel_sha256();
    const std::string b = render_sample(name, kGoldenSize).pixel_sha256();
    CHECK(a == b);
  }
}

TEST_CASE("figures drawn on several threads at once give the serial pixels",
          "[render][determinism][threads]") {
  const std::vector<std::string> names = sample_names();
  std::map<std::string, std::string> serial;
  for (const std::string& name : names)
    serial[name] = render_sample(name, kGoldenSize).pixel_sha256();
  // Three threads draw every figure each, in different orders, at the same time.
  std::vector<std::map<std::string, std::string>> parallel(3);
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string& name = names[(i + std::size_t(t) * 3) % names.size()];
        parallel[std::size_t(t)][name] = render_sample(name, kGoldenSize).pixel_sha256();
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 3; ++t) CHECK(parallel[std::size_t(t)] == serial);
}

TEST_CASE("prepare_drawing readies contexts that draw as a fresh one", "[render][threads]") {
  Canvas canvas(64, 48);
  canvas.fill_cell({0, 0, 20, 20}, colors::grey);
  canvas.line({3, 40}, {60, 7}, {colors::black, 1.5});
  canvas.marker({30, 30}, MarkerShape::kCircle, 9, colors::black, false, 1.2);
  canvas.text({5, 44}, "t = 1 h", {});
  const std::string expected = canvas.rasterize().pixel_sha256();
  prepare_drawing(3);
  REQUIRE(gl_context_count() >= 3);
  const GlLease a, b, c;  // three contexts at once, each made and drawn in by prepare_drawing
  for (const GlLease* lease : {&a, &b, &c}) {
    lease->context().make_current();
    CHECK(canvas.rasterize(*lease).pixel_sha256() == expected);
  }
}

TEST_CASE("a context serves one lease at a time and is kept for the next", "[render][threads]") {
  {
    const GlLease a;
    const GlLease b;  // a is taken: b gets another context
    CHECK(a.slot() != b.slot());
    CHECK(&a.context() != &b.context());
    CHECK(a.context().backend() == b.context().backend());
    CHECK(a.context().renderer() == b.context().renderer());
  }
  const std::size_t made = gl_context_count();
  {
    const GlLease again;  // both are free again: the first is taken, none is made
    CHECK(again.slot() == 0);
  }
  CHECK(gl_context_count() == made);
}

// Child side of the LP_NUM_THREADS and backend tests: llvmpipe reads the variable when the
// context is made, and a process has one context, so each run needs its own process. Writes
// the backend and renderer, then one "name checksum" line per sample figure.
TEST_CASE("checksums for a child process", "[.lp_child]") {
  const char* out = std::getenv("WASHBOARD_LP_CHILD_OUT");
  if (!out) return;
  if (const char* b = std::getenv("WASHBOARD_LP_CHILD_BACKEND")) {
    const auto backend = parse_gl_backend(b);
    REQUIRE(backend);
    select_gl_backend(*backend);
  }
  std::ofstream f(out);
  f << "backend " << shared_gl_context().backend() << '\n' << "key " << golden_key() << '\n';
  for (const std::string& name : sample_names())
    f << name << ' ' << render_sample(name, kGoldenSize).pixel_sha256() << '\n';
}

namespace {

// Runs the child above; returns what it wrote ("" if it failed).
std::string child_checksums(const std::string& env, const std::string& tag) {
  char exe[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  REQUIRE(n > 0);
  const fs::path out = output_dir() / ("child_" + tag + ".txt");
  fs::remove(out);
  const std::string cmd = "env " + env + " WASHBOARD_LP_CHILD_OUT='" + out.string() + "' '" +
                          std::string(exe) + "' '[.lp_child]' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return "";
  std::ifstream in(out);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("LP_NUM_THREADS 1 and 4 give the same pixels", "[render][determinism]") {
  const std::string one = child_checksums("LP_NUM_THREADS=1", "lp1");
  const std::string four = child_checksums("LP_NUM_THREADS=4", "lp4");
  REQUIRE_FALSE(one.empty());
  CHECK(one == four);
}

// EGL and OSMesa on llvmpipe give the same pixels (measured: every sample figure, bit for
// bit), so the golden key does not name the backend; this test keeps that true.
TEST_CASE("every compiled GL backend draws the golden pixels", "[render][golden][backend]") {
  const auto backends = compiled_gl_backends();
  REQUIRE_FALSE(backends.empty());
  std::map<std::string, std::string> by_backend;
  for (GlBackend b : backends) {
    const std::string name = gl_backend_name(b);
    const std::string text = child_checksums("WASHBOARD_LP_CHILD_BACKEND=" + name, name);
    INFO("backend " << name);
    REQUIRE_FALSE(text.empty());
    REQUIRE(text.rfind("backend " + name + "\n", 0) == 0);
    by_backend[name] = text.substr(text.find('\n') + 1);  // without the backend line
  }
  // REQUIRE, not CHECK: a skip below must not hide a difference.
  for (const auto& [name, text] : by_backend) REQUIRE(text == by_backend.begin()->second);
  // Against the goldens of this key, where there are some.
  const std::string& text = by_backend.begin()->second;
  const std::string key = text.substr(4, text.find('\n') - 4);
  const auto goldens = read_goldens();
  const auto it = goldens.find(key);
  if (it == goldens.end()) {
    WASHBOARD_SKIP("no golden checksums for '" << key << "' (the backends agree with each other)");
  }
  std::istringstream lines(text.substr(text.find('\n') + 1));
  int compared = 0;
  for (std::string name, sum; lines >> name >> sum; ++compared) {
    INFO("figure " << name);
    CHECK(it->second.count(name) == 1);
    if (it->second.count(name)) CHECK(it->second.at(name) == sum);
  }
  CHECK(compared == int(sample_names().size()));
}

TEST_CASE("a GL context that cannot be made names the backend and what to do",
          "[render][backend]") {
  for (GlBackend b : compiled_gl_backends()) {
    if (b != GlBackend::kEgl) continue;
    // A device number EGL does not have: the context is refused, not crashed on, with the
    // one thing that helps (no package does), by auto as by egl: the user asked for EGL.
    setenv("WASHBOARD_EGL_DEVICE", "999", 1);
    for (GlBackend asked : {GlBackend::kEgl, GlBackend::kAuto}) {
      try {
        create_gl_context(asked);
        FAIL("made a context with WASHBOARD_EGL_DEVICE=999");
      } catch (const RenderError& e) {
        const std::string what = e.what();
        CHECK(what.find("GL backend egl") != std::string::npos);
        CHECK(what.find("unset WASHBOARD_EGL_DEVICE") != std::string::npos);
        CHECK(what.find("install") == std::string::npos);
        CHECK(what.find('\n') == std::string::npos);
      }
    }
    unsetenv("WASHBOARD_EGL_DEVICE");
  }
  // Once the process's context exists, another backend cannot be chosen for it.
  const std::string made = shared_gl_context().backend();
  for (GlBackend b : {GlBackend::kOsMesa, GlBackend::kEgl})
    if (gl_backend_name(b) != made) CHECK_THROWS_AS(select_gl_backend(b), RenderError);
  CHECK_NOTHROW(select_gl_backend(*parse_gl_backend(made)));
  CHECK_FALSE(parse_gl_backend("vulkan"));
  CHECK(parse_gl_backend("egl") == GlBackend::kEgl);
}

TEST_CASE("a horizontal line lands on its pixel row", "[render][geometry]") {
  Figure fig(800, 600);
  Panel& p = fig.panel();
  p.x_axis({"x", AxisScale::kLinear, 0, 10}).y_axis({"y", AxisScale::kLinear, 0, 10});
  p.line({0, 10}, {2.5, 2.5}, {colors::black, LineStyle::kSolid, 0.5});
  p.legend(LegendPlace::kNone);
  const Image im = fig.render();
  const Rect a = p.plot_area();
  const double expected = p.y_to_px(2.5);
  CHECK(expected == Approx(a.y1 - 0.25 * a.height()));
  const int x = int((a.x0 + a.x1) / 2);
  double sum = 0, weight = 0;
  for (int y = int(a.y0) + 10; y < int(a.y1) - 10; ++y) {
    const double dark = 255.0 - im.pixel(x, y)[0];
    sum += dark * (y + 0.5);
    weight += dark;
  }
  REQUIRE(weight > 0);
  CHECK(std::abs(sum / weight - expected) <= 1.0);
}

TEST_CASE("ticks of known axes", "[render][geometry]") {
  std::vector<double> majors, minors;
  for (const Tick& t : compute_ticks(0, 10, AxisScale::kLinear, 6))
    (t.major ? majors : minors).push_back(t.value);
  CHECK(majors == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(minors.size() == 15);  // step 2 is split in four
  std::vector<std::string> labels;
  for (const Tick& t : compute_ticks(1, 1e4, AxisScale::kLog10, 6))
    if (t.major) labels.push_back(t.label);
  CHECK(labels == std::vector<std::string>{"10^{0}", "10^{1}", "10^{2}", "10^{3}", "10^{4}"});
  CHECK(format_ticks({-0.5, 0, 0.5}) == std::vector<std::string>{"\xE2\x88\x92"
                                                                 "0.5",
                                                                 "0.0", "0.5"});

  // Tick marks drawn where the axis puts them: inward from the bottom frame.
  Figure fig(800, 600);
  Panel& p = fig.panel();
  p.x_axis({"x", AxisScale::kLinear, 0, 10}).y_axis({"y", AxisScale::kLinear, 0, 10});
  const Image im = fig.render();
  const Rect a = p.plot_area();
  for (double v : {2.0, 4.0, 6.0, 8.0}) {
    const double x = p.x_to_px(v);
    CHECK(x == Approx(a.x0 + v / 10 * a.width()));
    CHECK(count_dark(im, int(x), int(a.y1) - 6, int(a.y1) - 1) >= 3);      // tick
    CHECK(count_dark(im, int(x) + 6, int(a.y1) - 6, int(a.y1) - 1) == 0);  // beside it
  }
}

TEST_CASE("text extent and markup", "[render][text]") {
  const TextLayout plain = layout_text("10", FontFamily::kSerif, 20);
  const TextLayout power = layout_text("10^{-9}", FontFamily::kSerif, 20);
  CHECK(plain.width > 15);
  CHECK(plain.width < 30);
  CHECK(power.width > plain.width);
  CHECK(power.ascent > plain.ascent);
  CHECK(layout_text("\\delta H_c", FontFamily::kSerif, 20).descent > plain.descent);
  CHECK(layout_text("\\alpha", FontFamily::kSans, 20).glyphs.size() == 1);
  CHECK(layout_text("\\nosuch", FontFamily::kSans, 20).glyphs.size() == 7);  // drawn as written
  CHECK(layout_text("", FontFamily::kSans, 20).width == 0);

  // Ink stays inside the reported box; rotation swaps its sides.
  Canvas c(300, 200);
  const TextStyle st{FontFamily::kSerif, 24, colors::black, HAlign::kCenter, VAlign::kCenter, 0};
  const Rect box = c.text({150, 100}, "Settlement", st);
  TextStyle rot = st;
  rot.rotation = 90;
  const Rect rbox = Canvas::text_box({150, 100}, layout_text("Settlement", st.family, 24), rot);
  CHECK(rbox.width() == Approx(box.height()));
  CHECK(rbox.height() == Approx(box.width()));
  const Image im = c.rasterize();
  int outside = 0, inside = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 300; ++x) {
      if (im.pixel(x, y)[0] > 200) continue;
      (box.inset(-2).contains({x + 0.5, y + 0.5}) ? inside : outside)++;
    }
  CHECK(inside > 100);
  CHECK(outside == 0);
}

TEST_CASE("nothing is drawn outside the plot area", "[render][geometry]") {
  Figure fig(800, 600);
  Panel& p = fig.panel();
  p.x_axis({"", AxisScale::kLinear, 0, 1}).y_axis({"", AxisScale::kLinear, 0, 1});
  const Color red{1, 0, 0, 1};
  p.line({-5, 0.5, 7}, {-3, 0.5, 9}, {red, LineStyle::kSolid, 4});
  p.scatter({0.0, 1.0, 2.0}, {0.0, 1.0, 0.5}, {red, LineStyle::kNone, 1, Marker::kSquare, 12});
  p.band({-1, 2}, {-1, -1}, {2, 2}, red.with_alpha(0.3f));
  p.legend(LegendPlace::kNone);
  const Image im = fig.render();
  const Rect a = p.plot_area();
  int reddish_outside = 0, reddish_inside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* px = im.pixel(x, y);
      if (!(px[0] > 150 && px[1] < 235 && px[0] > px[1] + 20)) continue;
      (a.inset(-1.5).contains({x + 0.5, y + 0.5}) ? reddish_inside : reddish_outside)++;
    }
  CHECK(reddish_inside > 1000);
  CHECK(reddish_outside == 0);
}

TEST_CASE("a lines panel's shaded region covers its own x only", "[render][geometry]") {
  // A box over x = 4..6 beside a line over 0..10: the pixels it changes lie between the two
  // x (and its two y), not across the panel (a band that spanned the data's x would fill
  // 0..10).
  LinesPanel d;
  d.lines.push_back({"", {0, 10}, {0, 10}});
  d.x_label = "x";
  d.y_label = "y";
  Figure plain = panels_figure({d}, {800, 600});
  const Image without = plain.render();
  d.bands.push_back({"", {4, 6}, {2, 2}, {8, 8}});
  Figure fig = panels_figure({d}, {800, 600});
  const Image with = fig.render();
  const Panel& p = fig.panel();
  CHECK(p.x_min() == plain.panel().x_min());
  CHECK(p.y_max() == plain.panel().y_max());
  const double left = p.x_to_px(4), right = p.x_to_px(6);
  const double top = p.y_to_px(8), bottom = p.y_to_px(2);
  long inside = 0, outside = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      if (std::equal(with.pixel(x, y), with.pixel(x, y) + 4, without.pixel(x, y))) continue;
      const bool in_box =
          x + 0.5 > left - 1 && x + 0.5 < right + 1 && y + 0.5 > top - 1 && y + 0.5 < bottom + 1;
      (in_box ? inside : outside)++;
    }
  CHECK(inside > 0.8 * (right - left) * (bottom - top));
  CHECK(outside == 0);
}

TEST_CASE("bad input is counted, not drawn, and never crashes", "[render][bad]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  {
    Figure fig(400, 300);
    Panel& p = fig.panel();
    p.line({}, {}, {}, "empty");
    p.scatter({}, {}, {});
    p.band({}, {}, {}, colors::grey);
    const Image im = fig.render();
    CHECK(im.width == 400);
    CHECK(fig.stats().nonfinite_skipped == 0);
  }
  {
    Figure fig(400, 300);
    Panel& p = fig.panel();
    p.x_axis({"x"}).y_axis({"y", AxisScale::kLog10});
    p.line({1, 2, 3, 4, 5, 6}, {1, nan, 10, inf, -1, 0}, {}, "bad");
    p.error_bars({1, 2}, {1, 2}, {nan, 0.5}, {0.1, inf}, {});
    const Image im = fig.render();
    CHECK(fig.stats().nonfinite_skipped == 2);
    CHECK(fig.stats().nonpositive_dropped == 2);
    CHECK(fig.stats().warnings.size() == 2);
    CHECK(std::isfinite(p.y_min()));
    CHECK(p.y_min() > 0);
  }
  {
    Figure fig(400, 300);
    fig.panel().line({nan, inf}, {nan, 1}, {});
    CHECK_NOTHROW(fig.render());
    CHECK(fig.stats().nonfinite_skipped == 2);
  }
  CHECK_THROWS_AS(Figure(0, 100), RenderError);
  CHECK_THROWS_AS(Figure(100, -5), RenderError);
  CHECK_THROWS_AS(Figure(100000, 100000), RenderError);
  CHECK_THROWS_AS(Canvas(20000, 10), RenderError);
  CHECK_THROWS_AS(Figure(400, 300, 0, 1), RenderError);
  CHECK_THROWS_AS(Figure(30, 20).render(), RenderError);  // no room for the axes
  PhaseData bad;
  bad.x_centres = {1, 2};
  bad.y_centres = {1};
  bad.category = {0};
  CHECK_THROWS_AS(phase_figure(bad), RenderError);
  try {
    Figure(0, 10);
  } catch (const RenderError& e) {
    CHECK(std::string(e.what()).find("positive") != std::string::npos);
  }
}

TEST_CASE("every figure type writes a PNG", "[render][samples]") {
  const fs::path dir = output_dir() / "figures";
  fs::create_directories(dir);
  for (const std::string& name : sample_names()) {
    const Image im = render_sample(name, {1600, 1200, 0});
    im.write_png((dir / (name + ".png")).string(), "washboard sample figure: " + name);
    CHECK(fs::file_size(dir / (name + ".png")) > 10000);
  }
}
