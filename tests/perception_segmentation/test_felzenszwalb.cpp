#include <catch2/catch.hpp>

#include <random>
#include <utility>

#include "footing/segmentation/felzenszwalb.hpp"
#include "reference_felzenszwalb.hpp"
#include "segment_checks.hpp"

using namespace footing;
using namespace footing::segmentation;
using namespace footing::segmentation::test;

namespace {

SegmentLabels run(const ImageRgb8& img, const FelzenszwalbParams& p) {
  FelzenszwalbSegmenter seg(img.width, img.height);
  auto labels = seg.make_labels();
  REQUIRE(seg.segment(img, p, labels));
  return labels;
}

// Random blocks of palette colours: edge weights take few, well separated values.
ImageRgb8 palette_blocks(int w, int h, unsigned seed) {
  static constexpr std::uint8_t kPalette[6][3] = {{0, 0, 0},     {200, 30, 30}, {30, 200, 30},
                                                  {30, 30, 200}, {120, 120, 0}, {250, 250, 250}};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, 5), side(1, 6);
  ImageRgb8 img = solid(w, h, 0, 0, 0);
  for (int i = 0; i < 60; ++i) {
    const int x0 = std::uniform_int_distribution<int>(0, w - 1)(rng);
    const int y0 = std::uniform_int_distribution<int>(0, h - 1)(rng);
    const auto* c = kPalette[pick(rng)];
    fill_rect(img, x0, y0, std::min(w, x0 + side(rng)), std::min(h, y0 + side(rng)), c[0], c[1], c[2]);
  }
  return img;
}

}  // namespace

TEST_CASE("a uniform image is one segment") {
  const auto labels = run(solid(40, 30, 90, 120, 30), {0.8F, 300.0F, 50});
  CHECK(labels.segment_count == 1);
  CHECK(labels.width == 40);
  CHECK(labels.height == 30);
  for (auto l : labels.label) CHECK(l == 0);
}

TEST_CASE("four flat quadrants of distinct colours are four segments, one per quadrant") {
  ImageRgb8 img = solid(32, 24, 0, 0, 0);
  fill_rect(img, 16, 0, 32, 12, 255, 0, 0);
  fill_rect(img, 0, 12, 16, 24, 0, 255, 0);
  fill_rect(img, 16, 12, 32, 24, 0, 0, 255);
  // Unsmoothed, the quadrants are exact; smoothed, the pixels along the borders take mixed
  // colours and form thin segments of their own unless min_size absorbs them.
  CHECK(run(img, {0.8F, 100.0F, 0}).segment_count > 4);
  CHECK(run(img, {0.8F, 100.0F, 60}).segment_count == 4);
  const auto labels = run(img, {0.0F, 100.0F, 10});
  REQUIRE(labels.segment_count == 4);
  // Numbered by first pixel in row-major order.
  CHECK(labels.at(0, 0) == 0);
  CHECK(labels.at(31, 0) == 1);
  CHECK(labels.at(0, 23) == 2);
  CHECK(labels.at(31, 23) == 3);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const std::uint32_t want = (y < 12 ? 0U : 2U) + (x < 16 ? 0U : 1U);
      CHECK(labels.at(x, y) == want);
    }
}

TEST_CASE("a small blob is kept with min_size below its area and absorbed above it") {
  ImageRgb8 img = solid(30, 30, 20, 20, 20);
  fill_rect(img, 10, 10, 14, 14, 240, 240, 240);  // 16 pixels
  CHECK(run(img, {0.0F, 50.0F, 10}).segment_count == 2);
  CHECK(run(img, {0.0F, 50.0F, 17}).segment_count == 1);
}

TEST_CASE("larger k gives fewer, larger segments") {
  const ImageRgb8 img = noisy_blocks(64, 48, 3);
  const auto fine = run(img, {0.5F, 50.0F, 0});
  const auto coarse = run(img, {0.5F, 2000.0F, 0});
  CHECK(coarse.segment_count < fine.segment_count);
}

TEST_CASE("segmentation invariants on noisy images: min_size, connectivity, numbering") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const ImageRgb8 img = noisy_blocks(64, 48, seed);
    for (int min_size : {0, 20, 50}) {
      const auto labels = run(img, {0.8F, 300.0F, min_size});
      const auto s = sizes(labels);
      REQUIRE(s.size() == labels.segment_count);
      for (auto [label, count] : s) {
        CHECK(label < labels.segment_count);
        CHECK(count >= min_size);
      }
      for (auto [label, pieces] : pieces_per_label(labels)) CHECK(pieces == 1);
      // First appearance order: each new label is the next integer.
      std::uint32_t next = 0;
      for (auto l : labels.label) {
        REQUIRE(l <= next);
        if (l == next) ++next;
      }
    }
  }
}

TEST_CASE("the same image always gives the same labels, on one segmenter or another") {
  const ImageRgb8 img = noisy_blocks(80, 60, 11, 5, 40);
  FelzenszwalbSegmenter a(80, 60), b(160, 120);
  auto la = a.make_labels(), la2 = a.make_labels(), lb = b.make_labels();
  const FelzenszwalbParams p{0.8F, 300.0F, 20};
  REQUIRE(a.segment(img, p, la));
  REQUIRE(a.segment(noisy_blocks(80, 60, 12), p, la2));  // something else in between
  REQUIRE(a.segment(img, p, la2));
  REQUIRE(b.segment(img, p, lb));
  CHECK(la.label == la2.label);
  CHECK(la.label == lb.label);
  CHECK(la.segment_count == lb.segment_count);
}

TEST_CASE("sigma 0 gives exactly the reference program's partition") {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const ImageRgb8 img = palette_blocks(48, 36, seed);
    for (float k : {20.0F, 300.0F, 1500.0F}) {
      for (int min_size : {0, 8, 40}) {
        const auto ours = run(img, {0.0F, k, min_size});
        const auto ref = reference_segment(img, static_cast<double>(k), min_size);
        INFO("seed " << seed << " k " << k << " min_size " << min_size);
        CHECK(same_partition(ours.label, ref));
      }
    }
  }
}

TEST_CASE("images of one row, one column or one pixel give the reference program's partition") {
  // Every pixel on a border: the edges that would leave the image must never be used.
  for (auto [w, h] : {std::pair{1, 1}, std::pair{1, 9}, std::pair{9, 1}, std::pair{2, 3}, std::pair{3, 2}}) {
    const ImageRgb8 img = palette_blocks(w, h, 7);
    for (int min_size : {0, 2}) {
      const auto ours = run(img, {0.0F, 300.0F, min_size});
      INFO(w << "x" << h << " min_size " << min_size);
      CHECK(same_partition(ours.label, reference_segment(img, 300.0, min_size)));
      CHECK(ours.segment_count >= 1);
    }
  }
}

TEST_CASE("a segmenter built for large images (64-bit sort elements) gives the same labels") {
  // Up to 2^19 pixels the sort packs an edge into 32 bits; a larger construction size
  // switches to 64-bit elements for every image. Both must order edges identically.
  const ImageRgb8 img = noisy_blocks(96, 64, 21, 6, 30);
  FelzenszwalbSegmenter narrow(96, 64), wide(1024, 520);
  auto ln = narrow.make_labels(), lw = wide.make_labels();
  for (const FelzenszwalbParams& p : {FelzenszwalbParams{0.8F, 300.0F, 20}, FelzenszwalbParams{0.0F, 150.0F, 0}}) {
    REQUIRE(narrow.segment(img, p, ln));
    REQUIRE(wide.segment(img, p, lw));
    CHECK(ln.label == lw.label);
    CHECK(ln.segment_count == lw.segment_count);
  }
}

TEST_CASE("segment() refuses bad input and never grows its buffers") {
  FelzenszwalbSegmenter seg(32, 24);
  auto labels = seg.make_labels();
  const auto* data = labels.label.data();
  const auto cap = labels.label.capacity();
  const ImageRgb8 img = noisy_blocks(32, 24, 5);
  REQUIRE(seg.segment(img, {}, labels));
  CHECK(labels.label.data() == data);
  CHECK(labels.label.capacity() == cap);

  CHECK(seg.segment(noisy_blocks(33, 24, 5), {}, labels).error() == Error::capacity_exceeded);
  CHECK(seg.segment(ImageRgb8{}, {}, labels).error() == Error::invalid_argument);
  CHECK(seg.segment(img, {-1.0F, 300.0F, 50}, labels).error() == Error::invalid_argument);
  CHECK(seg.segment(img, {9.0F, 300.0F, 50}, labels).error() == Error::invalid_argument);
  CHECK(seg.segment(img, {0.8F, 0.0F, 50}, labels).error() == Error::invalid_argument);
  CHECK(seg.segment(img, {0.8F, 300.0F, -1}, labels).error() == Error::invalid_argument);
  SegmentLabels too_small;
  CHECK(seg.segment(img, {}, too_small).error() == Error::capacity_exceeded);
}

TEST_CASE("a smaller image than the capacity and a padded stride segment correctly") {
  ImageRgb8 img = solid(20, 10, 0, 0, 0);
  fill_rect(img, 10, 0, 20, 10, 255, 255, 255);
  // Re-pack with 8 bytes of padding per row.
  ImageRgb8 padded;
  padded.width = 20;
  padded.height = 10;
  padded.stride_bytes = 68;
  padded.data.assign(68 * 10, 77);
  for (int y = 0; y < 10; ++y) std::copy(img.row(y), img.row(y) + 60, padded.row(y));
  FelzenszwalbSegmenter seg(64, 64);
  auto labels = seg.make_labels();
  REQUIRE(seg.segment(padded, {0.0F, 100.0F, 5}, labels));
  CHECK(labels.segment_count == 2);
  CHECK(labels.at(9, 5) != labels.at(10, 5));
}
