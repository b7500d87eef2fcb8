// FelzenszwalbParams::scale 0.5 (perception.segment_scale): the half-size segmentation is
// the full segmenter on the 2x2-box-averaged image with k and min_size / 4, mapped back.
#include <catch2/catch.hpp>

#include "footing/segmentation/felzenszwalb.hpp"
#include "segment_checks.hpp"

using namespace footing;
using namespace footing::segmentation;
using namespace footing::segmentation::test;

namespace {

// The 2x2 box average, written plainly (the last row/column of an odd size is its own box).
ImageRgb8 half_of(const ImageRgb8& img) {
  const int hw = (img.width + 1) / 2, hh = (img.height + 1) / 2;
  ImageRgb8 out;
  out.resize(hw, hh);
  for (int y = 0; y < hh; ++y)
    for (int x = 0; x < hw; ++x)
      for (int c = 0; c < 3; ++c) {
        const int x1 = std::min(2 * x + 1, img.width - 1), y1 = std::min(2 * y + 1, img.height - 1);
        const int sum = img.pixel(2 * x, 2 * y)[c] + img.pixel(x1, 2 * y)[c] + img.pixel(2 * x, y1)[c] +
                        img.pixel(x1, y1)[c] + 2;
        out.pixel(x, y)[c] = static_cast<std::uint8_t>(sum / 4);
      }
  return out;
}

}  // namespace

TEST_CASE("scale 0.5 is the full segmenter on the averaged image, each pixel taking its box's label") {
  for (auto [w, h] : {std::pair{64, 48}, std::pair{33, 17}, std::pair{1, 1}, std::pair{2, 5}}) {
    const ImageRgb8 img = noisy_blocks(w, h, 3, 6, 25);
    FelzenszwalbSegmenter seg(w, h);
    FelzenszwalbSegmenter small((w + 1) / 2, (h + 1) / 2);
    auto full = seg.make_labels();
    auto half = small.make_labels();
    const FelzenszwalbParams p{0.8F, 300.0F, 50, 0.5F};
    REQUIRE(seg.segment(img, p, full));
    REQUIRE(small.segment(half_of(img), {0.8F, 75.0F, 13}, half));
    INFO(w << "x" << h);
    REQUIRE(full.width == w);
    REQUIRE(full.height == h);
    CHECK(full.segment_count == half.segment_count);
    bool same = true;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) same = same && full.at(x, y) == half.at(x / 2, y / 2);
    CHECK(same);
    // Still numbered by first pixel in row-major order.
    std::uint32_t next = 0;
    for (auto l : full.label) {
      REQUIRE(l <= next);
      if (l == next) ++next;
    }
  }
}

TEST_CASE("scale 0.5 keeps large flat regions and allocates nothing") {
  ImageRgb8 img = solid(40, 30, 0, 0, 0);
  fill_rect(img, 20, 0, 40, 30, 250, 250, 250);
  FelzenszwalbSegmenter seg(40, 30);
  auto labels = seg.make_labels();
  const auto* data = labels.label.data();
  REQUIRE(seg.segment(img, {0.0F, 100.0F, 5, 0.5F}, labels));
  CHECK(labels.segment_count == 2);
  CHECK(labels.at(19, 10) != labels.at(20, 10));
  CHECK(labels.label.data() == data);
}

TEST_CASE("a scale other than 1 or 0.5 is refused") {
  FelzenszwalbSegmenter seg(8, 8);
  auto labels = seg.make_labels();
  const ImageRgb8 img = noisy_blocks(8, 8, 1);
  for (float s : {0.0F, 0.25F, 0.75F, 2.0F}) {
    CHECK(seg.segment(img, {0.8F, 300.0F, 50, s}, labels).error() == Error::invalid_argument);
  }
  CHECK(FelzenszwalbSegmenter::validate({0.8F, 300.0F, 50, 0.5F}));
}
