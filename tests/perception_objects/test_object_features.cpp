#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "footing/objects/euclidean_clusters.hpp"
#include "footing/objects/object_features.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::objects;
using obstacles::ObstacleKind;

namespace {

// A filled rectangle of points length x width (5 cm grid) centred at (cx, cy), its length
// along yaw, at heights z0 and z0 + 0.3 m; intensity 1000.
PointCloud rectangle(float cx, float cy, float yaw, float length, float width, float z0 = 0.0F) {
  PointCloud c;
  c.reserve(4096);
  const float cu = std::cos(yaw), su = std::sin(yaw);
  const int nu = static_cast<int>(std::lround(length / 0.05F)),
            nv = static_cast<int>(std::lround(width / 0.05F));
  for (int z = 0; z < 2; ++z) {
    for (int a = 0; a <= nu; ++a) {
      for (int b = 0; b <= nv; ++b) {
        const float u = -0.5F * length + 0.05F * static_cast<float>(a);
        const float v = -0.5F * width + 0.05F * static_cast<float>(b);
        Point p;
        p.x_m = cx + cu * u - su * v;
        p.y_m = cy + su * u + cu * v;
        p.z_m = z0 + 0.3F * static_cast<float>(z);
        p.intensity = 1000.0F;
        p.range_m = std::hypot(p.x_m, p.y_m);
        c.push_back(p);
      }
    }
  }
  return c;
}

std::vector<std::uint32_t> all_of(const PointCloud& c) {
  std::vector<std::uint32_t> m(c.size());
  std::iota(m.begin(), m.end(), 0U);
  return m;
}

// The difference of two box yaws modulo pi (a box is the same turned by pi).
float yaw_error(float a, float b) {
  float d = std::fmod(a - b, std::numbers::pi_v<float>);
  if (d > 0.5F * std::numbers::pi_v<float>) d -= std::numbers::pi_v<float>;
  if (d < -0.5F * std::numbers::pi_v<float>) d += std::numbers::pi_v<float>;
  return std::fabs(d);
}

}  // namespace

TEST_CASE("the PCA box of a rotated rectangle has its yaw, length, width and centre") {
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  for (const float yaw_deg : {0.0F, 30.0F, -60.0F, 89.0F, 100.0F, 135.0F}) {
    INFO("yaw " << yaw_deg << " deg");
    const float yaw = yaw_deg * std::numbers::pi_v<float> / 180.0F;
    const PointCloud c = rectangle(2.0F, 1.0F, yaw, 1.0F, 0.4F);
    const auto m = all_of(c);
    const auto f = fx.compute({&c, m});
    REQUIRE(f.has_value());
    CHECK(yaw_error(f->box.yaw_rad, yaw) < 1e-3F);
    CHECK(f->box.yaw_rad >= -0.5F * std::numbers::pi_v<float>);
    CHECK(f->box.yaw_rad < 0.5F * std::numbers::pi_v<float>);
    CHECK(f->box.length_m == Approx(1.0F).margin(1e-3));
    CHECK(f->box.width_m == Approx(0.4F).margin(1e-3));
    CHECK(f->box.centre_x_m == Approx(2.0F).margin(1e-3));
    CHECK(f->box.centre_y_m == Approx(1.0F).margin(1e-3));
    CHECK(f->points == c.size());
  }
}

TEST_CASE("length is the longer extent even when the spread says otherwise") {
  // An L of points: most along x (a long thin line, 1 m), a few far out along y (1.5 m):
  // the covariance's main axis is x, the longer extent is y.
  PointCloud c;
  c.reserve(64);
  for (int k = 0; k <= 20; ++k) c.push_back(Point{0.05F * static_cast<float>(k), 0.0F, 0.0F});
  c.push_back(Point{0.0F, 1.5F, 0.0F});
  const auto m = all_of(c);
  const auto f = ObjectFeatureExtractor(ObjectFeatureConfig{}).compute({&c, m});
  REQUIRE(f.has_value());
  CHECK(f->box.length_m >= f->box.width_m);
}

TEST_CASE("heights are above the ground plane when given, else z; densities use the box") {
  const PointCloud c = rectangle(3.0F, 0.0F, 0.0F, 1.0F, 0.5F, 0.2F);  // z 0.2 and 0.5
  const auto m = all_of(c);
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  auto f = fx.compute({&c, m});
  REQUIRE(f.has_value());
  CHECK(f->height_m == Approx(0.5F));
  CHECK(f->bottom_m == Approx(0.2F));
  const float n = static_cast<float>(c.size());
  CHECK(f->footprint_density_per_m2 == Approx(n / (1.0F * 0.5F)).epsilon(1e-3));
  CHECK(f->volume_density_per_m3 == Approx(n / (1.0F * 0.5F * 0.3F)).epsilon(1e-3));

  obstacles::Plane ground;
  ground.offset_m = -0.1F;  // z = 0.1
  ObjectFeatureInput in{&c, m};
  in.ground = &ground;
  f = fx.compute(in);
  REQUIRE(f.has_value());
  CHECK(f->height_m == Approx(0.4F));
  CHECK(f->bottom_m == Approx(0.1F));

  // A single point: every extent floored at min_extent_m.
  const std::vector<std::uint32_t> one = {0};
  f = fx.compute({&c, one});
  REQUIRE(f.has_value());
  CHECK(f->box.length_m == 0.0F);
  CHECK(f->footprint_density_per_m2 == Approx(1.0F / (0.05F * 0.05F)));
  CHECK(std::isfinite(f->volume_density_per_m3));
}

TEST_CASE("intensity statistics and the histogram") {
  PointCloud c;
  c.reserve(16);
  for (const float i : {-5.0F, 1000.0F, 1999.0F, 3000.0F, 15999.0F, 20000.0F, 3000.0F, 5000.0F}) {
    Point p;
    p.x_m = 1.0F;
    p.intensity = i;
    p.range_m = 2.0F;
    c.push_back(p);
  }
  const auto m = all_of(c);
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  const auto f = fx.compute({&c, m});
  REQUIRE(f.has_value());
  const auto& h = f->intensity_histogram;  // 16 bins of 500 over 0..8000
  CHECK(std::accumulate(h.begin(), h.end(), 0.0F) == Approx(1.0F));
  CHECK(h[0] == Approx(1.0F / 8.0F));   // -5 (below the range)
  CHECK(h[2] == Approx(1.0F / 8.0F));   // 1000
  CHECK(h[3] == Approx(1.0F / 8.0F));   // 1999
  CHECK(h[6] == Approx(2.0F / 8.0F));   // 3000 twice
  CHECK(h[10] == Approx(1.0F / 8.0F));  // 5000
  CHECK(h[15] == Approx(2.0F / 8.0F));  // 15999 and 20000 (above the range)
  CHECK(h[1] == 0.0F);
  CHECK(f->intensity_min == -5.0F);
  CHECK(f->intensity_max == 20000.0F);
  CHECK(f->intensity_median == Approx(3000.0F));  // (3000 + 3000) / 2
  double mean = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) mean += double{c.intensity[i]};
  mean /= 8.0;
  double var = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i)
    var += (double{c.intensity[i]} - mean) * (double{c.intensity[i]} - mean);
  CHECK(f->intensity_mean == Approx(mean));
  CHECK(f->intensity_std == Approx(std::sqrt(var / 8.0)));
  CHECK(f->range_m == Approx(2.0F));

  // An odd count: the middle value. Members 0..4: -5, 1000, 1999, 3000, 15999.
  const std::vector<std::uint32_t> five = {4, 0, 3, 1, 2};
  const auto g = fx.compute({&c, five});
  REQUIRE(g.has_value());
  CHECK(g->intensity_median == 1999.0F);
  CHECK(g->vector()[feature_index(ObjectFeature::intensity_range)] == Approx(15999.0F + 5.0F));
}

TEST_CASE("optional inputs: NaN without them, shares and colours with them") {
  const PointCloud c = rectangle(2.0F, 0.0F, 0.0F, 0.2F, 0.1F);  // 5 x 3 x 2 = 30 points
  REQUIRE(c.size() == 30);
  const auto m = all_of(c);
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  auto f = fx.compute({&c, m});
  REQUIRE(f.has_value());
  CHECK(std::isnan(f->soft_share));
  CHECK(std::isnan(f->red));
  CHECK(std::isnan(f->green));
  CHECK(std::isnan(f->blue));
  const auto v = f->vector();
  CHECK(std::isnan(v[feature_index(ObjectFeature::soft_share)]));
  CHECK(std::isnan(v[feature_index(ObjectFeature::blue)]));

  std::vector<ObstacleKind> kind(c.size(), ObstacleKind::soft);
  for (std::size_t i = 0; i < 10; ++i) kind[i] = ObstacleKind::hard;
  kind[10] = ObstacleKind::unknown;  // neither: not counted
  ImageRgb8 image;
  image.resize(4, 2);
  image.pixel(1, 0)[0] = 100;
  image.pixel(1, 0)[1] = 50;
  image.pixel(1, 0)[2] = 10;
  image.pixel(3, 1)[0] = 200;
  image.pixel(3, 1)[1] = 150;
  image.pixel(3, 1)[2] = 30;
  // Point 0 at pixel (1, 0), point 1 at (3, 1), point 2 outside the image (ignored).
  std::vector<std::int32_t> pixel = {1, 7, 8};
  pixel.resize(c.size(), -1);
  ObjectFeatureInput in{&c, m};
  in.kind = kind;
  in.image = &image;
  in.pixel_of_point = pixel;
  f = fx.compute(in);
  REQUIRE(f.has_value());
  CHECK(f->soft_share == Approx(19.0F / 29.0F));
  CHECK(f->red == Approx(150.0F));
  CHECK(f->green == Approx(100.0F));
  CHECK(f->blue == Approx(20.0F));

  // Kinds with neither soft nor hard: NaN; no pixel among the members: NaN.
  std::vector<ObstacleKind> none(c.size(), ObstacleKind::unknown);
  std::vector<std::int32_t> no_pixel(c.size(), -1);
  in.kind = none;
  in.pixel_of_point = no_pixel;
  f = fx.compute(in);
  REQUIRE(f.has_value());
  CHECK(std::isnan(f->soft_share));
  CHECK(std::isnan(f->red));
}

TEST_CASE("the feature vector follows the names' order") {
  const auto& names = object_feature_names();
  CHECK(names.size() == kObjectFeatureCount);
  CHECK(std::set<std::string_view>(names.begin(), names.end()).size() == kObjectFeatureCount);
  CHECK(names[feature_index(ObjectFeature::length)] == "length_m");
  CHECK(names[feature_index(ObjectFeature::intensity_bin0)] == "intensity_bin0");
  CHECK(names[feature_index(ObjectFeature::intensity_bin0) + kIntensityBins - 1] == "intensity_bin15");
  CHECK(names[feature_index(ObjectFeature::intensity_median)] == "intensity_median");
  CHECK(names[feature_index(ObjectFeature::bottom)] == "bottom_m");
  CHECK(names[feature_index(ObjectFeature::range)] == "range_m");
  CHECK(names[feature_index(ObjectFeature::soft_share)] == "soft_share");
  CHECK(names[feature_index(ObjectFeature::blue)] == "blue");
  CHECK(names[kObjectFeatureCount - 1] == "normal_z");

  const PointCloud c = rectangle(2.0F, 1.0F, 0.3F, 0.8F, 0.3F, 0.1F);
  const auto m = all_of(c);
  const auto f = ObjectFeatureExtractor(ObjectFeatureConfig{}).compute({&c, m});
  REQUIRE(f.has_value());
  const auto v = f->vector();
  CHECK(v[feature_index(ObjectFeature::length)] == f->box.length_m);
  CHECK(v[feature_index(ObjectFeature::width)] == f->box.width_m);
  CHECK(v[feature_index(ObjectFeature::height)] == f->height_m);
  CHECK(v[feature_index(ObjectFeature::bottom)] == f->bottom_m);
  CHECK(v[feature_index(ObjectFeature::points)] == static_cast<float>(f->points));
  CHECK(v[feature_index(ObjectFeature::volume_density)] == f->volume_density_per_m3);
  CHECK(v[feature_index(ObjectFeature::intensity_std)] == f->intensity_std);
  CHECK(v[feature_index(ObjectFeature::intensity_median)] == f->intensity_median);
  CHECK(v[feature_index(ObjectFeature::intensity_min)] == f->intensity_min);
  CHECK(v[feature_index(ObjectFeature::intensity_bin0)] == f->intensity_histogram[0]);
  CHECK(v[feature_index(ObjectFeature::range)] == f->range_m);
}

TEST_CASE("bad input is refused; compute allocates nothing") {
  const PointCloud c = rectangle(2.0F, 0.0F, 0.0F, 0.2F, 0.1F);
  const auto m = all_of(c);
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  CHECK(fx.compute({nullptr, m}).error() == Error::invalid_argument);
  CHECK(fx.compute({&c, {}}).error() == Error::invalid_argument);
  const std::vector<std::uint32_t> outside = {0, 30};
  CHECK(fx.compute({&c, outside}).error() == Error::invalid_argument);
  const std::vector<ObstacleKind> short_kind(3, ObstacleKind::soft);
  ObjectFeatureInput in{&c, m};
  in.kind = short_kind;
  CHECK(fx.compute(in).error() == Error::invalid_argument);
  ObjectFeatureConfig bad;
  bad.histogram_max = bad.histogram_min;
  CHECK(ObjectFeatureExtractor(bad).compute({&c, m}).error() == Error::invalid_argument);

  ObjectFeatureConfig small;
  small.max_points = 10;
  CHECK(ObjectFeatureExtractor(small).compute({&c, m}).error() == Error::capacity_exceeded);

  footing::test::AllocationCounter counter;
  REQUIRE(fx.compute({&c, m}).has_value());
  CHECK(counter.allocations() == 0);
}

TEST_CASE("the synthetic sweep's objects: one cluster each, with their boxes") {
  // The fixture's rock, post, wall, grass and bush (tests/perception_obstacles), clustered
  // from the ground estimator's labels as the pipeline will.
  const auto spec = footing::test::obstacle_scene();
  const auto sweep = footing::test::make_sweep(spec);
  obstacles::GroundEstimator ground(obstacles::GroundConfig{});
  const auto fit = ground.estimate(sweep.cloud);
  REQUIRE(fit.has_value());
  EuclideanClusterer clusterer(ClusterConfig{});
  const auto r = clusterer.cluster(sweep.cloud, ground.labels());
  REQUIRE(r.has_value());
  CHECK(r->clusters == spec.boxes.size());
  ObjectFeatureExtractor fx(ObjectFeatureConfig{});
  for (std::size_t b = 0; b < spec.boxes.size(); ++b) {
    const auto& box = spec.boxes[b];
    INFO("box " << b);
    std::size_t found = 0;
    for (const Cluster& cl : clusterer.clusters()) {
      ObjectFeatureInput in{&sweep.cloud, clusterer.members(cl)};
      in.ground = &fit->plane;
      const auto f = fx.compute(in);
      REQUIRE(f.has_value());
      const float cx = f->box.centre_x_m, cy = f->box.centre_y_m;
      if (cx < box.min_m.x() - 0.1F || cx > box.max_m.x() + 0.1F || cy < box.min_m.y() - 0.1F ||
          cy > box.max_m.y() + 0.1F)
        continue;
      ++found;
      // The highest line looks 0.15 rad above the horizon from 0.38 m: a tall box shows
      // up to where that line meets its far side.
      const float visible = std::min(box.max_m.z(), 0.38F + box.max_m.x() * std::tan(0.15F));
      CHECK(f->height_m == Approx(visible).margin(0.05));
      // The bottom: near the ground, except the post's, whose lower half is behind the grass.
      CHECK(f->bottom_m > -0.05F);
      CHECK(f->bottom_m < (b == 1 ? 0.6F : 0.1F));
      CHECK(f->box.length_m <=
            std::max(box.max_m.x() - box.min_m.x(), box.max_m.y() - box.min_m.y()) * 1.5F + 0.05F);
      CHECK(f->box.width_m > 0.0F);
      if (!box.porous) CHECK(f->intensity_mean == Approx(box.intensity).epsilon(0.1));
      if (b == 1) CHECK(f->box.length_m < 0.15F);  // the 8 cm post
      if (b == 2) {  // the wall, 0.7 m along y and 0.2 m deep: its box lies along y
        CHECK(std::fabs(f->box.yaw_rad) > 1.3F);
        CHECK(f->box.length_m == Approx(0.7F).margin(0.05));
      }
    }
    CHECK(found == 1);
  }
}

namespace {

// Points on a grid spanned by two axes a and b (n x m points, 5 cm apart) from origin o.
PointCloud grid(Eigen::Vector3f o, Eigen::Vector3f a, Eigen::Vector3f b, int n, int m) {
  PointCloud c;
  c.reserve(static_cast<std::size_t>(n * m));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3f q = o + 0.05F * (static_cast<float>(i) * a + static_cast<float>(j) * b);
      Point p;
      p.x_m = q.x();
      p.y_m = q.y();
      p.z_m = q.z();
      p.intensity = 1000.0F;
      p.range_m = q.norm();
      c.push_back(p);
    }
  }
  return c;
}

}  // namespace

TEST_CASE("the 3-D shape: a post is an upright line, a wall an upright plane, a seat a level one") {
  ObjectFeatureExtractor fx{ObjectFeatureConfig{}};
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(), z = Eigen::Vector3f::UnitZ();

  const PointCloud post = grid({2.0F, 0.0F, 0.0F}, z, x, 20, 1);  // 1 m tall, one point wide
  auto f = fx.compute({&post, all_of(post)});
  REQUIRE(f.has_value());
  CHECK(f->linearity == Approx(1.0F).margin(1e-4));
  CHECK(f->verticality == Approx(1.0F).margin(1e-4));
  CHECK(f->scattering == Approx(0.0F).margin(1e-4));

  const PointCloud wall = grid({2.0F, -1.0F, 0.0F}, y, z, 40, 16);  // 2 m along y, 0.8 m tall
  f = fx.compute({&wall, all_of(wall)});
  REQUIRE(f.has_value());
  CHECK(f->planarity == Approx(0.16F).margin(0.01));  // (l2 - l3) / l1 = 0.8^2 / 2^2, near enough
  CHECK(f->scattering == Approx(0.0F).margin(1e-4));
  CHECK(f->normal_z == Approx(0.0F).margin(1e-4));  // its normal is horizontal (x)
  CHECK(f->verticality == Approx(0.0F).margin(1e-4));  // its main axis runs along y

  const PointCloud seat = grid({2.0F, -0.8F, 0.45F}, y, x, 32, 8);  // 1.6 m x 0.4 m, level
  f = fx.compute({&seat, all_of(seat)});
  REQUIRE(f.has_value());
  CHECK(f->normal_z == Approx(1.0F).margin(1e-4));
  CHECK(f->planarity > 0.05F);

  const auto v = f->vector();
  CHECK(v[feature_index(ObjectFeature::normal_z)] == f->normal_z);
  CHECK(v[feature_index(ObjectFeature::planarity)] == f->planarity);
}
