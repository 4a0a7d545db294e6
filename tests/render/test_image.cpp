// render/image: the difference image and the PNG limits compare relies on.
#include "catch.h"

#include <cstdint>
#include <random>
#include <vector>

#include "render/error.h"
#include "render/image.h"

namespace wr = washboard::render;

namespace {

// The difference image as first written: a halo painted around each changed pixel in turn.
wr::Image reference_difference(const wr::Image& a, const wr::Image& b) {
  const int w = std::max(a.width, b.width), h = std::max(a.height, b.height);
  wr::Image out(w, h);
  std::vector<std::pair<int, int>> changed;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* o = out.pixel(x, y);
      if (x >= a.width || y >= a.height || x >= b.width || y >= b.height) {
        o[0] = 255, o[1] = 0, o[2] = 255;
        continue;
      }
      const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
      int diff = 0;
      for (int c = 0; c < 4; ++c) diff = std::max(diff, std::abs(int(p[c]) - int(q[c])));
      o[0] = o[1] = o[2] = static_cast<std::uint8_t>(191 + (p[0] + p[1] + p[2]) / 12);
      if (diff > 0) changed.emplace_back(x, y);
    }
  for (const auto& [x, y] : changed)
    for (int v = std::max(0, y - 4); v <= std::min(h - 1, y + 4); ++v)
      for (int u = std::max(0, x - 4); u <= std::min(w - 1, x + 4); ++u) {
        std::uint8_t* o = out.pixel(u, v);
        if (o[0] != o[1] || o[1] != o[2]) continue;
        o[0] = 255, o[1] = o[2] = 190;
      }
  for (const auto& [x, y] : changed) {
    std::uint8_t* o = out.pixel(x, y);
    o[0] = 220, o[1] = o[2] = 0;
  }
  return out;
}

}  // namespace

TEST_CASE("image: the difference image's halo is the per-pixel one, pixel for pixel",
          "[render][image]") {
  std::mt19937 random(7);
  struct Shape {
    int aw, ah, bw, bh;
    double changed;  // the fraction of pixels changed
  };
  for (const Shape s :
       {Shape{37, 23, 37, 23, 0.002}, Shape{37, 23, 37, 23, 0.3}, Shape{40, 30, 33, 35, 0.05},
        Shape{9, 1, 9, 1, 0.5}, Shape{1, 12, 3, 12, 1.0}, Shape{64, 64, 64, 64, 0.0}}) {
    INFO(s.aw << "x" << s.ah << " vs " << s.bw << "x" << s.bh << ", " << s.changed);
    wr::Image a(s.aw, s.ah), b(s.bw, s.bh);
    for (auto& v : a.rgba) v = static_cast<std::uint8_t>(random());
    for (int y = 0; y < s.bh; ++y)
      for (int x = 0; x < s.bw; ++x)
        for (int c = 0; c < 4; ++c) b.pixel(x, y)[c] = x < s.aw && y < s.ah ? a.pixel(x, y)[c] : 0;
    std::bernoulli_distribution flip(s.changed);
    for (std::size_t i = 0; i < b.rgba.size(); i += 4)
      if (flip(random)) b.rgba[i + 1] ^= 0x10;
    const wr::Image fast = wr::difference_image(a, b), slow = reference_difference(a, b);
    REQUIRE(fast.width == slow.width);
    REQUIRE(fast.height == slow.height);
    CHECK(fast.rgba == slow.rgba);
  }
}

TEST_CASE("image: a PNG over the pixel limit is refused from its header", "[render][image]") {
  const wr::Image im(300, 200);
  const std::string png = im.png_bytes("limit");
  CHECK(wr::decode_png(png, "ok.png", 60000).width == 300);
  CHECK_THROWS_AS(wr::decode_png(png, "big.png", 59999), wr::RenderError);
  CHECK_THROWS_WITH(wr::decode_png(png, "big.png", 59999),
                    Catch::Contains("300 x 200 pixels, more than the limit of 59999"));
  CHECK_THROWS_AS(wr::decode_png(png.substr(0, 40), "cut.png", 60000), wr::RenderError);
  CHECK_THROWS_AS(wr::decode_png("not a png", "text.png", 60000), wr::RenderError);
}
