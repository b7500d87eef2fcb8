#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/obstacles/point_features.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::obstacles;
using footing::test::SweepTruth;

namespace {

// A hand-made scan matrix: points at given cells, labels given.
struct Matrix {
  PointCloud cloud;
  std::vector<GroundLabel> labels;
  std::vector<float> heights;
  Matrix() { cloud.reserve(256); }
  void add(std::uint32_t row, std::uint16_t col, Eigen::Vector3f p, GroundLabel l, float range_m = 2.0F) {
    Point pt;
    pt.x_m = p.x();
    pt.y_m = p.y();
    pt.z_m = p.z();
    pt.range_m = range_m;
    pt.intensity = 1000.0F;
    pt.scan_index = 100 + row;  // the matrix starts at the sweep's first line
    pt.step_index = col;
    REQUIRE(cloud.push_back(pt));
    labels.push_back(l);
    heights.push_back(p.z());
  }
  FeatureInput input() const {
    FeatureInput in;
    in.cloud = &cloud;
    in.ground = labels;
    in.height_m = heights;
    return in;
  }
};

float median(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nanf("") : v[v.size() / 2];
}

struct SceneFeatures {
  footing::test::Sweep sweep;
  GroundEstimator ground{GroundConfig{}};
  PointFeatures features{FeatureConfig{}};
  FeatureSummary summary;
  GroundFit fit;

  explicit SceneFeatures(const footing::test::SweepSpec& spec, FeatureConfig fc = {})
      : sweep(footing::test::make_sweep(spec)), features(fc) {
    auto g = ground.estimate(sweep.cloud);
    REQUIRE(g.has_value());
    fit = *g;
    FeatureInput in;
    in.cloud = &sweep.cloud;
    in.ground = ground.labels();
    in.height_m = ground.height_m();
    in.plane = fit.plane;
    auto s = features.compute(in);
    REQUIRE(s.has_value());
    summary = *s;
  }
  // Feature f of the obstacle points of one truth class whose box is in [lo, hi].
  std::vector<float> of(Feature f, SweepTruth t, Eigen::Vector3f lo, Eigen::Vector3f hi) const {
    std::vector<float> out;
    const auto v = features.feature(f);
    for (std::size_t i = 0; i < sweep.truth.size(); ++i) {
      const Eigen::Vector3f p(sweep.cloud.x_m[i], sweep.cloud.y_m[i], sweep.cloud.z_m[i]);
      if (sweep.truth[i] != t || ground.labels()[i] != GroundLabel::obstacle) continue;
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      out.push_back(v[i]);
    }
    return out;
  }
};

}  // namespace

TEST_CASE("features are numbered as in paper 001") {
  CHECK(feature_index(Feature::red) == 0);
  CHECK(feature_index(Feature::remission) == 6);
  CHECK(feature_index(Feature::eigen_max) == 9);
  CHECK(feature_index(Feature::porosity_vertical) == 13);
  CHECK(feature_index(Feature::projected_height) == 17);
  CHECK(feature_index(Feature::distance) == kFeatureCount - 1);
}

TEST_CASE("porosity counts ground holes between obstacle cells within the eq. 10 window") {
  // One scan line at 2 m: with d = 0.02 m and 0.25 deg steps eq. 10 gives
  // w = floor(2 asin(0.02 / 4) / 0.004363 + 2) = 4 cells.
  Matrix m;
  const auto O = GroundLabel::obstacle, G = GroundLabel::ground;
  for (std::uint16_t c = 0; c < 20; ++c) {
    const bool obstacle = c == 0 || c == 4 || c == 16;
    m.add(0, static_cast<std::uint16_t>(500 + c), {2.0F, 0.01F * float(c), obstacle ? 0.3F : 0.0F}, obstacle ? O : G);
  }
  FeatureConfig fc;
  fc.hole_diameter_m = 0.02F;
  PointFeatures f(fc);
  const auto s = f.compute(m.input());
  REQUIRE(s.has_value());
  CHECK(s->scan_lines == 1);
  CHECK(s->featured == 3);
  // Holes are cells 1..3 (obstacles 4 cells away on both sides); 5..15 are too far from
  // one side. The box filter is 3w = 12 wide: +-6 cells, clipped to the matrix.
  const auto h = f.feature(Feature::porosity_horizontal);
  CHECK(h[0] == Approx(3.0 / 7.0));    // cells 0..6
  CHECK(h[4] == Approx(3.0 / 11.0));   // cells 0..10
  CHECK(h[16] == Approx(0.0));         // cells 10..19
  CHECK(std::isnan(h[1]));             // ground points get no features
  CHECK(f.feature(Feature::porosity_vertical)[0] == 0.0F);  // one line: no vertical hole
}

TEST_CASE("connected width and height follow runs of obstacle cells; projections use the ground's axes") {
  Matrix m;
  const auto O = GroundLabel::obstacle, G = GroundLabel::ground;
  // Row 0: a run of three obstacle cells 0.1 m apart sideways, then ground.
  m.add(0, 10, {2.0F, 0.0F, 0.2F}, O);
  m.add(0, 11, {2.0F, 0.1F, 0.2F}, O);
  m.add(0, 12, {2.0F, 0.2F, 0.2F}, O);
  m.add(0, 13, {2.0F, 0.3F, 0.0F}, G);
  // Column 20: three lines up a leaning stem: 0.3 m along x and 0.4 m up.
  m.add(0, 20, {2.0F, 1.0F, 0.1F}, O);
  m.add(1, 20, {2.15F, 1.0F, 0.3F}, O);
  m.add(2, 20, {2.3F, 1.0F, 0.5F}, O);
  PointFeatures f(FeatureConfig{});
  REQUIRE(f.compute(m.input()).has_value());
  const auto w = f.feature(Feature::connected_width), pw = f.feature(Feature::projected_width);
  const auto ht = f.feature(Feature::connected_height), ph = f.feature(Feature::projected_height);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(w[i] == Approx(0.2));
    CHECK(pw[i] == Approx(0.2));
    CHECK(ht[i] == Approx(0.0));  // alone in its column
  }
  for (std::size_t i = 4; i < 7; ++i) {
    CHECK(ht[i] == Approx(0.5));
    CHECK(ph[i] == Approx(0.4));
    CHECK(w[i] == Approx(0.0));
  }
  CHECK(std::isnan(w[3]));
}

TEST_CASE("on a sweep, the box, run and position features tell a wall, a post and grass apart") {
  auto spec = footing::test::obstacle_scene();
  SceneFeatures s(spec);
  CHECK(s.summary.points == s.sweep.cloud.size());
  CHECK(s.summary.off_grid == 0);
  CHECK(s.summary.duplicate_cells == 0);
  CHECK(s.summary.scan_lines >= 58);
  CHECK(s.summary.vertical_resolution_rad == Approx((0.80 + 0.15) / 59.0).epsilon(0.01));
  CHECK(s.summary.featured ==
        static_cast<std::size_t>(std::count(s.ground.labels().begin(), s.ground.labels().end(), GroundLabel::obstacle)));
  CHECK(s.summary.coloured == 0);

  // The wall (x 2.5-2.7, y -1.6..-0.9, 0.6 m tall) and the post (8 cm square, 1 m tall).
  const auto wall_w = s.of(Feature::connected_width, SweepTruth::hard, {2.4F, -1.7F, 0.1F}, {2.8F, -0.8F, 1.0F});
  const auto post_w = s.of(Feature::connected_width, SweepTruth::hard, {1.9F, 0.4F, 0.1F}, {2.2F, 0.7F, 1.1F});
  REQUIRE(wall_w.size() > 50);
  REQUIRE(post_w.size() > 10);
  CHECK(median(wall_w) > 0.5F);
  CHECK(median(post_w) < 0.15F);  // two faces of an 8 cm post: up to 11 cm across, plus noise
  const auto wall_h = s.of(Feature::projected_height, SweepTruth::hard, {2.4F, -1.7F, 0.1F}, {2.8F, -0.8F, 1.0F});
  CHECK(median(wall_h) > 0.3F);
  CHECK(median(wall_h) < 0.6F);
  // Flat wall: the smallest eigenvalue is the range noise; grass is a volume.
  const auto wall_min = s.of(Feature::eigen_min, SweepTruth::hard, {2.4F, -1.7F, 0.1F}, {2.8F, -0.8F, 1.0F});
  const auto grass_min = s.of(Feature::eigen_min, SweepTruth::soft, {0.8F, 0.1F, 0.1F}, {1.6F, 1.0F, 0.5F});
  REQUIRE(grass_min.size() > 50);
  CHECK(median(wall_min) < 3e-4F);
  CHECK(median(grass_min) > 3.0F * median(wall_min));
  // Beams pass through grass to the ground behind: holes; the wall has none.
  const auto wall_p = s.of(Feature::porosity_vertical, SweepTruth::hard, {2.4F, -1.7F, 0.1F}, {2.8F, -0.8F, 1.0F});
  const auto grass_p = s.of(Feature::porosity_vertical, SweepTruth::soft, {0.8F, 0.1F, 0.1F}, {1.6F, 1.0F, 0.5F});
  CHECK(median(wall_p) == 0.0F);
  double grass_mean = 0;
  for (float v : grass_p) grass_mean += double(v);
  CHECK(grass_mean / double(grass_p.size()) > 0.01);
  // The wall faces the robot (normal along x): incidence = the beam's angle to x.
  const auto inc = s.features.feature(Feature::incidence);
  std::size_t checked = 0, close = 0;
  for (std::size_t i = 0; i < s.sweep.truth.size(); ++i) {
    const float x = s.sweep.cloud.x_m[i], y = s.sweep.cloud.y_m[i], z = s.sweep.cloud.z_m[i];
    if (s.ground.labels()[i] != GroundLabel::obstacle || x > 2.55F || y < -1.5F || y > -1.0F || z < 0.15F ||
        z > 0.5F)
      continue;
    const Eigen::Vector3f ray = Eigen::Vector3f(x, y, z) - s.features.config().sensor_origin_m;
    const float expected = std::acos(std::fabs(ray.x()) / ray.norm());
    ++checked;
    close += std::fabs(inc[i] - expected) < 0.1F ? 1U : 0U;
  }
  REQUIRE(checked > 20);
  CHECK(double(close) / double(checked) > 0.9);
  // Positions: height above the ground and range.
  for (std::size_t i = 0; i < s.sweep.truth.size(); i += 7) {
    if (s.ground.labels()[i] != GroundLabel::obstacle) {
      CHECK(std::isnan(s.features.feature(Feature::eigen_max)[i]));
      continue;
    }
    CHECK(s.features.feature(Feature::ground_z)[i] == s.ground.height_m()[i]);
    CHECK(s.features.feature(Feature::distance)[i] == s.sweep.cloud.range_m[i]);
    CHECK(s.features.feature(Feature::ground_x)[i] == Approx(s.sweep.cloud.x_m[i]).margin(0.02));
    CHECK(s.features.feature(Feature::remission)[i] == s.sweep.cloud.intensity[i]);
    CHECK(s.features.feature(Feature::density)[i] >= 1.0F / (0.2F * 0.2F * 0.2F));  // at least itself
    CHECK(s.features.feature(Feature::eigen_max)[i] >= s.features.feature(Feature::eigen_mid)[i]);
    CHECK(s.features.feature(Feature::eigen_mid)[i] >= s.features.feature(Feature::eigen_min)[i]);
  }
}

TEST_CASE("voxel blocks give the exact boxes' shape features within a factor of 1.5 on most points") {
  FeatureConfig exact;
  exact.box_search = BoxSearch::exact;
  exact.max_box_points = 100000;
  SceneFeatures v(footing::test::obstacle_scene());
  SceneFeatures e(footing::test::obstacle_scene(), exact);
  CHECK(v.summary.voxels > 1000);
  CHECK(v.summary.voxel_table_full == 0);
  CHECK(e.summary.box_truncated == 0);
  for (Feature f : {Feature::eigen_max, Feature::eigen_mid, Feature::density}) {
    std::vector<float> log_ratio;
    for (std::size_t i = 0; i < v.sweep.truth.size(); ++i) {
      if (v.ground.labels()[i] != GroundLabel::obstacle) continue;
      const float a = v.features.feature(f)[i], b = e.features.feature(f)[i];
      if (a > 0.0F && b > 0.0F) log_ratio.push_back(std::fabs(std::log(a / b)));
    }
    REQUIRE(log_ratio.size() > 1000);
    std::sort(log_ratio.begin(), log_ratio.end());
    INFO("feature f" << int(f));
    CHECK(log_ratio[log_ratio.size() * 3 / 4] < std::log(1.5F));  // 75 % of points
  }
  // The exact boxes tell the wall from grass as well.
  const auto wall_min = e.of(Feature::eigen_min, SweepTruth::hard, {2.4F, -1.7F, 0.1F}, {2.8F, -0.8F, 1.0F});
  const auto grass_min = e.of(Feature::eigen_min, SweepTruth::soft, {0.8F, 0.1F, 0.1F}, {1.6F, 1.0F, 0.5F});
  CHECK(median(grass_min) > 3.0F * median(wall_min));
}

TEST_CASE("all_points gives ground points features too, with no porosity or structure") {
  FeatureConfig fc;
  fc.all_points = true;
  SceneFeatures s(footing::test::obstacle_scene(), fc);
  CHECK(s.summary.featured == s.sweep.cloud.size());
  std::vector<float> ground_min;
  for (std::size_t i = 0; i < s.sweep.truth.size(); i += 11) {
    if (s.ground.labels()[i] != GroundLabel::ground) continue;
    CHECK(s.features.feature(Feature::connected_width)[i] == 0.0F);
    CHECK(s.features.feature(Feature::porosity_horizontal)[i] == 0.0F);
    ground_min.push_back(s.features.feature(Feature::eigen_min)[i]);
  }
  CHECK(median(ground_min) < 1e-4F);  // flat ground in its box (near obstacles it holds them too)
}

TEST_CASE("colour features come from the point's pixel, RGB and HSI") {
  Matrix m;
  m.add(0, 1, {2.0F, 0.0F, 0.3F}, GroundLabel::obstacle);
  m.add(0, 2, {2.0F, 0.1F, 0.3F}, GroundLabel::obstacle);
  m.add(0, 3, {2.0F, 0.2F, 0.3F}, GroundLabel::obstacle);
  ImageRgb8 image;
  image.resize(4, 2);
  image.pixel(1, 0)[0] = 255;                                                  // red
  image.pixel(2, 1)[1] = 255;                                                  // green
  std::vector<std::int32_t> pixel{1, 4 + 2, -1};
  FeatureInput in = m.input();
  in.image = &image;
  in.pixel_of_point = pixel;
  PointFeatures f(FeatureConfig{});
  const auto s = f.compute(in);
  REQUIRE(s.has_value());
  CHECK(s->coloured == 2);
  CHECK(f.feature(Feature::red)[0] == 255.0F);
  CHECK(f.feature(Feature::green)[0] == 0.0F);
  CHECK(f.feature(Feature::hue)[0] == Approx(0.0).margin(1e-6));
  CHECK(f.feature(Feature::saturation)[0] == Approx(1.0));
  CHECK(f.feature(Feature::hsi_intensity)[0] == Approx(1.0 / 3.0));
  CHECK(f.feature(Feature::green)[1] == 255.0F);
  CHECK(f.feature(Feature::hue)[1] == Approx(2.0 * std::numbers::pi / 3.0));
  CHECK(std::isnan(f.feature(Feature::red)[2]));  // no pixel
  std::array<float, 3> v{};
  const std::array<Feature, 3> sel{Feature::green, Feature::distance, Feature::red};
  f.vector_of(1, sel, v);
  CHECK(v[0] == 255.0F);
  CHECK(v[1] == 2.0F);
  CHECK(v[2] == 0.0F);
}

TEST_CASE("bad inputs are refused") {
  Matrix m;
  m.add(0, 1, {2.0F, 0.0F, 0.3F}, GroundLabel::obstacle);
  PointFeatures f(FeatureConfig{});
  FeatureInput in = m.input();
  in.cloud = nullptr;
  CHECK(f.compute(in).error() == Error::invalid_argument);
  in = m.input();
  in.height_m = {};
  CHECK(f.compute(in).error() == Error::invalid_argument);
  FeatureConfig bad;
  bad.hash_buckets = 1000;
  PointFeatures b(bad);
  CHECK(b.compute(m.input()).error() == Error::invalid_argument);
  FeatureConfig small;
  small.max_points = 0;
  PointFeatures s(small);
  CHECK(s.compute(m.input()).error() == Error::capacity_exceeded);
}

TEST_CASE("a point off the grid keeps its point-wise features and is counted") {
  Matrix m;
  m.add(0, 1, {2.0F, 0.0F, 0.3F}, GroundLabel::obstacle);
  m.add(0, 2, {2.0F, 0.1F, 0.3F}, GroundLabel::obstacle);
  FeatureConfig fc;
  fc.grid.columns = 2;  // step 2 is off the grid
  PointFeatures f(fc);
  const auto s = f.compute(m.input());
  REQUIRE(s.has_value());
  CHECK(s->off_grid == 1);
  CHECK(std::isnan(f.feature(Feature::connected_width)[1]));
  CHECK(f.feature(Feature::distance)[1] == 2.0F);
  CHECK(f.feature(Feature::density)[1] > 0.0F);
}

TEST_CASE("compute allocates nothing after construction") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundEstimator g(GroundConfig{});
  REQUIRE(g.estimate(sweep.cloud).has_value());
  PointFeatures f(FeatureConfig{});
  FeatureInput in;
  in.cloud = &sweep.cloud;
  in.ground = g.labels();
  in.height_m = g.height_m();
  footing::test::AllocationCounter counter;
  REQUIRE(f.compute(in).has_value());
  REQUIRE(f.compute(in).has_value());
  CHECK(counter.allocations() == 0);
}

TEST_CASE("a sweep's features do not leak into the next sweep's") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundEstimator g(GroundConfig{});
  REQUIRE(g.estimate(sweep.cloud).has_value());
  PointFeatures f(FeatureConfig{});
  FeatureInput in;
  in.cloud = &sweep.cloud;
  in.ground = g.labels();
  in.height_m = g.height_m();
  REQUIRE(f.compute(in).has_value());
  REQUIRE(!std::isnan(f.feature(Feature::eigen_max)[static_cast<std::size_t>(
      std::find(g.labels().begin(), g.labels().end(), GroundLabel::obstacle) - g.labels().begin())]));
  const std::vector<GroundLabel> all_ground(sweep.cloud.size(), GroundLabel::ground);
  in.ground = all_ground;
  const auto s = f.compute(in);
  REQUIRE(s.has_value());
  CHECK(s->featured == 0);
  for (std::size_t k = 1; k <= kFeatureCount; ++k) {
    const auto col = f.feature(static_cast<Feature>(k));
    CHECK(std::all_of(col.begin(), col.end(), [](float v) { return std::isnan(v); }));
  }
}

TEST_CASE("a point with NaN coordinates does not disturb the others' features") {
  auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundEstimator g(GroundConfig{});
  REQUIRE(g.estimate(sweep.cloud).has_value());
  PointFeatures clean(FeatureConfig{});
  FeatureInput in;
  in.cloud = &sweep.cloud;
  in.ground = g.labels();
  in.height_m = g.height_m();
  REQUIRE(clean.compute(in).has_value());
  const std::vector<float> before(clean.feature(Feature::eigen_max).begin(), clean.feature(Feature::eigen_max).end());
  const auto obstacle = static_cast<std::size_t>(
      std::find(g.labels().begin(), g.labels().end(), GroundLabel::obstacle) - g.labels().begin());
  sweep.cloud.x_m[obstacle] = std::numeric_limits<float>::quiet_NaN();
  PointFeatures f(FeatureConfig{});
  REQUIRE(f.compute(in).has_value());
  std::size_t same = 0, compared = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (std::isnan(before[i]) || i == obstacle) continue;
    ++compared;
    same += f.feature(Feature::eigen_max)[i] == before[i] ? 1U : 0U;
  }
  CHECK(double(same) / double(compared) > 0.99);  // only its own box's neighbours change
}
