#include <catch2/catch.hpp>

#include <algorithm>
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

namespace {

// A reference curve falling as r^-1.5 from 3000 at 1 m, on 1 cm bins from 0.5 m.
IntensityReference falling_reference() {
  IntensityReference ref;
  ref.range_lo_m = 0.5F;
  ref.bin_m = 0.01F;
  for (int b = 0; b < 500; ++b) {
    const float r = 0.5F + 0.01F * (static_cast<float>(b) + 0.5F);
    ref.log_mean.push_back(std::log(3000.0F * std::pow(r, -1.5F)));
  }
  return ref;
}

// kLines scan lines, line k at range 1 + 0.2 k m (1 .. 4.8 m); each point's intensity is
// ratio(line, step) x the reference at its range x a deterministic +-8 % reading noise.
template <typename Ratio>
PointCloud ranged_scene(Ratio ratio) {
  PointCloud c;
  c.reserve(kLines * kSteps);
  for (int line = 0; line < kLines; ++line)
    for (int step = 0; step < kSteps; ++step) {
      Point p;
      p.scan_index = static_cast<std::uint32_t>(1000 + line);
      p.step_index = static_cast<std::uint16_t>(step);
      p.range_m = 1.0F + 0.2F * static_cast<float>(line);
      const float noise = 1.0F + 0.04F * static_cast<float>((line * 7 + step * 3) % 5 - 2);
      p.intensity = ratio(line, step) * 3000.0F * std::pow(p.range_m, -1.5F) * noise;
      REQUIRE(c.push_back(p));
    }
  return c;
}

std::size_t distinct(const std::vector<std::uint32_t>& out) {
  return std::set<std::uint32_t>(out.begin(), out.end()).size();
}

}  // namespace

TEST_CASE("Intensity: two materials, one region each, split where the material changes") {
  PointSegmenter seg(1024, {64, 64});
  const PointCloud c = scene();  // 1000 against 3000 at one range: ln ratio 1.1
  std::vector<std::uint32_t> out(c.size());
  const IntensityReference none;
  IntensityRegionParams p;
  p.delta = 0.15F;
  auto r = seg.intensity(c, p, none, out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  CHECK(r->unassigned == 0);
  const auto left = ids_where(c, out, true), right = ids_where(c, out, false);
  CHECK(left.size() == 1);
  CHECK(right.size() == 1);
  CHECK(*left.begin() != *right.begin());
  // A delta beyond the contrast joins them.
  p.delta = 1.2F;
  r = seg.intensity(c, p, none, out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
}

TEST_CASE("Intensity: one material whose raw intensity falls with range stays one region") {
  PointSegmenter seg(1024, {64, 64});
  // Raw intensity falls from 2000 at 1 m to 190 at 4.8 m (ln ratio 2.4).
  const PointCloud c = ranged_scene([](int, int) { return 2.0F / 3.0F; });
  std::vector<std::uint32_t> out(c.size());
  const IntensityRegionParams p;  // the defaults
  auto r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
  CHECK(r->unassigned == 0);
  // Without the range normalisation the same delta cuts it into bands of range.
  r = seg.intensity(c, p, IntensityReference{}, out);
  REQUIRE(r);
  CHECK(r->segment_count > 3);
}

TEST_CASE("Intensity: two materials at different ranges split by normalised, not raw, intensity") {
  PointSegmenter seg(1024, {64, 64});
  // Lines 0..9 (1 .. 2.8 m): a dull material at 0.6 x the reference; lines 10..19 (3 .. 4.8
  // m): a bright one at 1.5 x. Raw, the bright one at 3 m (433) is as bright as the dull one
  // at 1.8 m (447): a raw threshold sees no edge there, the normalised one does (ln 2.5).
  const PointCloud c = ranged_scene([](int line, int) { return line < 10 ? 0.6F : 1.5F; });
  std::vector<std::uint32_t> out(c.size());
  auto r = seg.intensity(c, IntensityRegionParams{}, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool near = c.scan_index[i] < 1010;
    CHECK((out[i] == out[0]) == near);
  }
}

TEST_CASE("Intensity: the paper's pairwise rule chains along a gradient, region means do not") {
  PointSegmenter seg(1024, {64, 64});
  // Normalised intensity rising 5 % a step across the 30 steps: with the +-8 % reading
  // noise each neighbour is within delta = 0.2 of the next, the ends a factor 4 apart.
  const PointCloud c = ranged_scene([](int, int step) { return std::exp(0.05F * static_cast<float>(step)); });
  std::vector<std::uint32_t> out(c.size());
  IntensityRegionParams p;
  p.delta = 0.2F;
  p.smooth_lines = 0;
  p.smooth_steps = 0;
  p.min_size = 0;
  p.linkage = IntensityLinkage::points;
  auto r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
  p.linkage = IntensityLinkage::region_mean;
  r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count >= 3);
  int widest = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j)
      if (out[i] == out[j]) widest = std::max(widest, std::abs(int{c.step_index[i]} - int{c.step_index[j]}));
  UNSCOPED_INFO("widest region: " << widest << " steps");
  CHECK(widest <= 15);
}

TEST_CASE("Intensity: smoothing and min_size absorb a stray reading") {
  PointSegmenter seg(1024, {64, 64});
  PointCloud c = ranged_scene([](int, int) { return 1.0F; });
  const std::size_t odd = 5 * kSteps + 12;  // line 5, step 12
  c.intensity[odd] *= 3.0F;
  std::vector<std::uint32_t> out(c.size());
  IntensityRegionParams p;
  p.smooth_lines = 0;
  p.smooth_steps = 0;
  p.min_size = 0;
  auto r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 2);
  CHECK(out[odd] != out[0]);
  // A 3x3 median replaces it by its neighbours' level.
  p.smooth_lines = 1;
  p.smooth_steps = 1;
  r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
  // Without smoothing, min_size joins the lone point to its neighbours.
  p.smooth_lines = 0;
  p.smooth_steps = 0;
  p.min_size = 10;
  r = seg.intensity(c, p, falling_reference(), out);
  REQUIRE(r);
  CHECK(r->segment_count == 1);
  CHECK(distinct(out) == 1);
}

TEST_CASE("Intensity: unusable points get no segment; bad parameters are refused") {
  PointSegmenter seg(1024, {64, 64});
  PointCloud c = scene();
  c.intensity[5] = std::nanf("");
  c.intensity[6] = 0.0F;  // no remission: ln undefined
  c.range_m[7] = std::nanf("");
  Point far;
  far.scan_index = 1000 + 500;
  far.step_index = 3;
  far.intensity = 1000.0F;
  far.range_m = 2.0F;
  REQUIRE(c.push_back(far));
  std::vector<std::uint32_t> out(c.size());
  const IntensityReference none;
  auto r = seg.intensity(c, IntensityRegionParams{}, none, out);
  REQUIRE(r);
  CHECK(r->unassigned == 4);
  CHECK(out[5] == kNoSegment);
  CHECK(out[6] == kNoSegment);
  CHECK(out[7] == kNoSegment);
  CHECK(out.back() == kNoSegment);
  CHECK(r->segment_count == 2);
  IntensityRegionParams bad;
  bad.delta = -1.0F;
  CHECK(seg.intensity(c, bad, none, out).error() == Error::invalid_argument);
  bad = {};
  bad.delta = std::nanf("");
  CHECK(seg.intensity(c, bad, none, out).error() == Error::invalid_argument);
  bad = {};
  bad.smooth_steps = kMaxIntensitySmoothRadius + 1;
  CHECK(seg.intensity(c, bad, none, out).error() == Error::invalid_argument);
  IntensityReference zero_bins = falling_reference();
  zero_bins.bin_m = 0.0F;
  CHECK(seg.intensity(c, IntensityRegionParams{}, zero_bins, out).error() == Error::invalid_argument);
  // Repeated calls give the same ids (buffers reset).
  std::vector<std::uint32_t> again(c.size());
  REQUIRE(seg.intensity(c, IntensityRegionParams{}, none, out));
  REQUIRE(seg.intensity(c, IntensityRegionParams{}, none, again));
  CHECK(again == out);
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
  CHECK(seg.intensity(c, IntensityRegionParams{}, IntensityReference{}, out).error() == Error::capacity_exceeded);
  std::vector<std::uint32_t> short_out(3);
  PointSegmenter big(1024, {64, 64});
  CHECK(big.laser(c, short_out).error() == Error::invalid_argument);
}
