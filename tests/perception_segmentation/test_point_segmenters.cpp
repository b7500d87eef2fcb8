#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "footing/segmentation/point_segmenters.hpp"
#include "segment_checks.hpp"

using namespace footing;
using namespace footing::segmentation;

namespace {

constexpr int kLines = 20;
constexpr int kSteps = 30;

// A synthetic sweep: kLines scan lines (scan_index from 1000) of kSteps steps. Left half
// (steps < 15) is "grass" (intensity 1000), right half "metal" (3000), with +-0.4 jitter.
PointCloud scene() {
  PointCloud c;
  c.reserve(kLines * kSteps + 8);
  for (int line = 0; line < kLines; ++line)
    for (int step = 0; step < kSteps; ++step) {
      Point p;
      p.scan_index = static_cast<std::uint32_t>(1000 + line);
      p.step_index = static_cast<std::uint16_t>(step);
      p.intensity = (step < 15 ? 1000.0F : 3000.0F) + 0.4F * static_cast<float>((line + step) % 3 - 1);
      p.range_m = 2.0F;
      REQUIRE(c.push_back(p));
    }
  return c;
}

// Each point projects to pixel (step, line) of a kSteps x kLines image.
std::vector<std::int32_t> pixels_of(const PointCloud& c) {
  std::vector<std::int32_t> px(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    px[i] = static_cast<std::int32_t>((c.scan_index[i] - 1000) * kSteps + c.step_index[i]);
  }
  return px;
}

std::set<std::uint32_t> ids_where(const PointCloud& c, const std::vector<std::uint32_t>& out, bool left) {
  std::set<std::uint32_t> s;
  for (std::size_t i = 0; i < c.size(); ++i)
    if ((c.step_index[i] < 15) == left) s.insert(out[i]);
  return s;
}

}  // namespace

TEST_CASE("Laser: 7x7 patches of the scan grid") {
  PointSegmenter seg(1024, {64, 64});
  const PointCloud c = scene();
  std::vector<std::uint32_t> out(c.size());
  const auto r = seg.laser(c, out);
  REQUIRE(r);
  CHECK(r->segment_count == 3 * 5);  // ceil(20/7) x ceil(30/7)
  CHECK(r->unassigned == 0);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j) {
      const bool same_patch = (c.scan_index[i] - 1000) / 7 == (c.scan_index[j] - 1000) / 7 &&
                              c.step_index[i] / 7 == c.step_index[j] / 7;
      REQUIRE((out[i] == out[j]) == same_patch);
    }
  CHECK(out[0] == 0);
  // A second call gives the same ids (the work buffers are reset).
  std::vector<std::uint32_t> again(c.size());
  REQUIRE(seg.laser(c, again));
  CHECK(again == out);
  REQUIRE(seg.laser(c, again, 10));
  CHECK(std::set<std::uint32_t>(again.begin(), again.end()).size() == 2 * 3);
}

TEST_CASE("Intensity: regions of similar intensity over scan-grid neighbours") {
  PointSegmenter seg(1024, {64, 64});
  PointCloud c = scene();
  std::vector<std::uint32_t> out(c.size());
  auto r = seg.intensity(c, 1.0F, out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  const auto left = ids_where(c, out, true), right = ids_where(c, out, false);
  CHECK(left.size() == 1);
  CHECK(right.size() == 1);
  CHECK(*left.begin() != *right.begin());
  // delta below the jitter: neighbours 0.4 apart still join, 0.8 apart do not.
  r = seg.intensity(c, 0.5F, out);
  REQUIRE(r);
  CHECK(r->segment_count > 2);
  // delta across the step joins everything.
  r = seg.intensity(c, 2500.0F, out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
  // A NaN intensity gets no segment; a point off the grid neither.
  c.intensity[5] = std::nanf("");
  Point far;
  far.scan_index = 1000 + 500;
  far.step_index = 3;
  far.intensity = 1000.0F;
  REQUIRE(c.push_back(far));
  out.resize(c.size());
  r = seg.intensity(c, 1.0F, out);
  REQUIRE(r);
  CHECK(r->unassigned == 2);
  CHECK(out[5] == kNoSegment);
  CHECK(out.back() == kNoSegment);
  CHECK(r->segment_count == 2);
  CHECK(seg.intensity(c, -1.0F, out).error() == Error::invalid_argument);
}

TEST_CASE("Cloud: region growing on the RGB of the points' pixels") {
  PointSegmenter seg(1024, {64, 64});
  const PointCloud c = scene();
  ImageRgb8 img = test::solid(kSteps, kLines, 200, 30, 30);
  test::fill_rect(img, 15, 0, kSteps, kLines, 30, 30, 200);
  auto px = pixels_of(c);
  px[7] = -2;  // outside the image: no segment
  std::vector<std::uint32_t> out(c.size());
  const auto r = seg.cloud_colour(c, px, img, 10.0F, out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  CHECK(r->unassigned == 1);
  CHECK(out[7] == kNoSegment);
  CHECK(out[0] != out[c.size() - 1]);
  const auto wide = seg.cloud_colour(c, px, img, 300.0F, out);
  REQUIRE(wide);
  CHECK(wide->segment_count == 1);
}

TEST_CASE("Color: each point takes the Felzenszwalb segment of its pixel") {
  PointSegmenter seg(1024, {64, 64});
  const PointCloud c = scene();
  ImageRgb8 img = test::solid(kSteps, kLines, 200, 30, 30);
  test::fill_rect(img, 15, 0, kSteps, kLines, 30, 30, 200);
  FelzenszwalbSegmenter fh(kSteps, kLines);
  auto labels = fh.make_labels();
  REQUIRE(fh.segment(img, {0.0F, 300.0F, 10}, labels));
  REQUIRE(labels.segment_count == 2);
  auto px = pixels_of(c);
  px[3] = -3;  // occluded
  std::vector<std::uint32_t> out(c.size());
  const auto r = seg.colour(px, labels, out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  CHECK(r->unassigned == 1);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i == 3) continue;
    CHECK(out[i] == labels.label[static_cast<std::size_t>(px[i])]);
  }
}

TEST_CASE("point segmenters refuse clouds beyond their capacity") {
  PointSegmenter seg(10, {64, 64});
  const PointCloud c = scene();
  std::vector<std::uint32_t> out(c.size());
  CHECK(seg.laser(c, out).error() == Error::capacity_exceeded);
  CHECK(seg.intensity(c, 1.0F, out).error() == Error::capacity_exceeded);
  std::vector<std::uint32_t> short_out(3);
  PointSegmenter big(1024, {64, 64});
  CHECK(big.laser(c, short_out).error() == Error::invalid_argument);
}
