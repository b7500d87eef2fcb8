// Felzenszwalb in bands of rows (FelzenszwalbParams::bands): a valid partition, the same
// labels whatever runs the bands' tasks, close to the single-band labels, refused outside
// the segmenter's capacity.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <utility>

#include "footing/core/parallel.hpp"
#include "footing/segmentation/felzenszwalb.hpp"
#include "segment_checks.hpp"

using namespace footing;
using namespace footing::segmentation;
using namespace footing::segmentation::test;

namespace {

// Runs the tasks last first: a runner that reorders tasks must not change the labels.
class ReversedRunner final : public ParallelRunner {
 public:
  [[nodiscard]] int concurrency() const noexcept override { return 1; }
  void run(int count, TaskRef task) noexcept override {
    ++runs;
    for (int i = count - 1; i >= 0; --i) task(i);
  }
  int runs = 0;
};

SegmentLabels run(const ImageRgb8& img, FelzenszwalbParams p, int bands, ParallelRunner* runner = nullptr) {
  p.bands = bands;
  FelzenszwalbSegmenter seg(img.width, img.height, bands, runner);
  auto labels = seg.make_labels();
  REQUIRE(seg.segment(img, p, labels));
  return labels;
}

// Variation of information in bits (Meila 2007): H(A|B) + H(B|A).
double variation_of_information(const SegmentLabels& a, const SegmentLabels& b) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> joint;
  std::map<std::uint32_t, double> pa, pb;
  const double n = static_cast<double>(a.label.size());
  for (std::size_t i = 0; i < a.label.size(); ++i) {
    joint[{a.label[i], b.label[i]}] += 1.0 / n;
    pa[a.label[i]] += 1.0 / n;
    pb[b.label[i]] += 1.0 / n;
  }
  double vi = 0.0;
  for (const auto& [ab, p] : joint) vi -= p * (std::log2(p / pa[ab.first]) + std::log2(p / pb[ab.second]));
  return vi;
}

}  // namespace

TEST_CASE("bands give a valid partition: min_size, connectivity, row-major numbering") {
  for (int bands : {2, 3, 5}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const ImageRgb8 img = noisy_blocks(64, 48, seed);
      for (int min_size : {0, 20, 50}) {
        const auto labels = run(img, {0.8F, 300.0F, min_size}, bands);
        for (auto [label, count] : sizes(labels)) CHECK(count >= min_size);
        for (auto [label, pieces] : pieces_per_label(labels)) CHECK(pieces == 1);
        std::uint32_t next = 0;
        for (auto l : labels.label) {
          REQUIRE(l <= next);
          if (l == next) ++next;
        }
        CHECK(next == labels.segment_count);
      }
    }
  }
}

TEST_CASE("a region that crosses a seam stays one segment") {
  ImageRgb8 img = solid(60, 40, 30, 30, 200);
  fill_rect(img, 0, 0, 30, 40, 200, 30, 30);  // left half red, right half blue, both across every seam
  for (int bands : {1, 2, 4, 8}) {
    const auto labels = run(img, {0.8F, 300.0F, 50}, bands);
    INFO("bands " << bands);
    // Away from the blurred colour edge (x 27..32, where the bands may leave a thin
    // segment of their own), each half is one segment across every seam.
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 27; ++x) REQUIRE(labels.at(x, y) == labels.at(0, 0));
      for (int x = 33; x < 60; ++x) REQUIRE(labels.at(x, y) == labels.at(59, 0));
    }
    CHECK(labels.at(0, 0) != labels.at(59, 0));
  }
}

TEST_CASE("the labels depend on the band count, not on what runs the bands") {
  const ImageRgb8 img = noisy_blocks(80, 60, 7, 5, 40);
  const FelzenszwalbParams p{0.8F, 300.0F, 20};
  ReversedRunner reversed;
  const auto serial = run(img, p, 3);
  const auto reordered = run(img, p, 3, &reversed);
  CHECK(reversed.runs == 2);  // the horizontal pass, then the bands
  CHECK(serial.label == reordered.label);
  CHECK(serial.segment_count == reordered.segment_count);
}

TEST_CASE("bands stay close to the single-band labels") {
  // On blocks of 8 pixels with noise, segments are small against the bands, so the seams
  // change few of them; docs/segmentation.md gives the agreement on photos.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const ImageRgb8 img = noisy_blocks(128, 96, seed);
    const FelzenszwalbParams p{0.8F, 300.0F, 20};
    const auto one = run(img, p, 1);
    const auto two = run(img, p, 2);
    const double vi = variation_of_information(one, two);
    INFO("seed " << seed << " VI " << vi);
    CHECK(vi < 0.1);
    CHECK(vi == Approx(variation_of_information(two, one)));
  }
}

TEST_CASE("bands outside 1..kMaxBands or above the segmenter's capacity are refused") {
  const ImageRgb8 img = noisy_blocks(32, 24, 1);
  FelzenszwalbSegmenter two(32, 24, 2);
  auto labels = two.make_labels();
  FelzenszwalbParams p{0.8F, 300.0F, 20};
  p.bands = 0;
  CHECK(two.segment(img, p, labels).error() == Error::invalid_argument);
  p.bands = kMaxBands + 1;
  CHECK(two.segment(img, p, labels).error() == Error::invalid_argument);
  p.bands = 3;
  CHECK(two.segment(img, p, labels).error() == Error::capacity_exceeded);
  p.bands = 2;
  CHECK(two.segment(img, p, labels));
}

TEST_CASE("more bands than rows, and one row, still segment") {
  const ImageRgb8 img = noisy_blocks(40, 3, 2);
  const auto one = run(img, {0.8F, 300.0F, 5}, 1);
  const auto eight = run(img, {0.8F, 300.0F, 5}, 8);  // three bands of one row
  CHECK(eight.segment_count >= 1);
  for (auto [label, pieces] : pieces_per_label(eight)) CHECK(pieces == 1);
  const ImageRgb8 row = noisy_blocks(40, 1, 3);
  CHECK(run(row, {0.8F, 300.0F, 5}, 4).label == run(row, {0.8F, 300.0F, 5}, 1).label);
  (void)one;
}
