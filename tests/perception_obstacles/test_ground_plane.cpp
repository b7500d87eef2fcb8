#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "alloc_counter.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "synthetic_sweep.hpp"

using namespace footing;
using namespace footing::obstacles;
using footing::test::SweepTruth;

namespace {

struct Score {
  std::size_t ground = 0, ground_kept = 0, obstacle_high = 0, obstacle_high_rejected = 0;
};

// Ground returns kept as ground; obstacle returns higher than twice the band rejected.
Score score(const footing::test::Sweep& s, std::span<const GroundLabel> labels, float band_m) {
  Score out;
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    if (s.truth[i] == SweepTruth::ground) {
      ++out.ground;
      out.ground_kept += labels[i] == GroundLabel::ground ? 1U : 0U;
    } else if (s.cloud.z_m[i] > 2.0F * band_m) {
      ++out.obstacle_high;
      out.obstacle_high_rejected += labels[i] == GroundLabel::obstacle ? 1U : 0U;
    }
  }
  return out;
}

// Points of a sweep carried by a rigid transform (the robot pitched or raised).
PointCloud transformed(const PointCloud& c, const Eigen::Isometry3f& t) {
  PointCloud out;
  out.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    Point p = c.at(i);
    const Eigen::Vector3f q = t * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
    p.x_m = q.x();
    p.y_m = q.y();
    p.z_m = q.z();
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("RANSAC finds flat ground among boxes and grass and labels the points") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  REQUIRE(sweep.cloud.size() > 20000);
  GroundEstimator g(GroundConfig{});
  const auto fit = g.estimate(sweep.cloud);
  REQUIRE(fit.has_value());
  CHECK_FALSE(fit->from_seed);
  CHECK(fit->iterations >= 1);
  CHECK(fit->plane.tilt_rad() < 0.01F);
  CHECK(std::fabs(fit->plane.offset_m) < 0.005F);
  CHECK(fit->points == sweep.cloud.size());
  CHECK(fit->inliers == static_cast<std::size_t>(std::count(g.labels().begin(), g.labels().end(), GroundLabel::ground)));
  CHECK(fit->inlier_fraction == Approx(double(fit->inliers) / double(fit->points)));
  const Score s = score(sweep, g.labels(), g.config().inlier_band_m);
  CHECK(double(s.ground_kept) / double(s.ground) >= 0.98);
  CHECK(s.obstacle_high > 1000);
  CHECK(s.obstacle_high_rejected == s.obstacle_high);
  // Heights are signed distances to the plane.
  for (std::size_t i = 0; i < sweep.cloud.size(); i += 97)
    CHECK(g.height_m()[i] == Approx(fit->plane.height_m(sweep.cloud.x_m[i], sweep.cloud.y_m[i], sweep.cloud.z_m[i])));
  CHECK(g.counters().ransac.value() == 1);
  CHECK(g.counters().seeded.value() == 0);
}

TEST_CASE("a pitched, raised ground is found too") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  const Eigen::Isometry3f t(Eigen::Translation3f(0.0F, 0.0F, 0.1F) *
                            Eigen::AngleAxisf(0.15F, Eigen::Vector3f::UnitY()));
  const PointCloud cloud = transformed(sweep.cloud, t);
  GroundEstimator g(GroundConfig{});
  const auto fit = g.estimate(cloud);
  REQUIRE(fit.has_value());
  CHECK(fit->plane.tilt_rad() == Approx(0.15).margin(0.005));
  const Eigen::Vector3f up = t.linear() * Eigen::Vector3f::UnitZ();
  CHECK(fit->plane.normal.dot(up) > 0.9999F);
  // The ground passed through the origin; t carries the origin to (0, 0, 0.1).
  CHECK(fit->plane.height_m(0.0F, 0.0F, 0.1F) == Approx(0.0).margin(0.005));
}

TEST_CASE("the next sweep is seeded from the previous plane and needs no RANSAC") {
  auto spec = footing::test::obstacle_scene();
  const auto first = footing::test::make_sweep(spec);
  spec.seed = 99;  // new noise, same world
  const auto second = footing::test::make_sweep(spec);
  GroundEstimator g(GroundConfig{});
  REQUIRE(g.estimate(first.cloud).has_value());
  REQUIRE(g.seed_plane().has_value());
  const auto fit = g.estimate(second.cloud);
  REQUIRE(fit.has_value());
  CHECK(fit->from_seed);
  CHECK(fit->iterations == 0);
  CHECK(fit->plane.tilt_rad() < 0.01F);
  CHECK(g.counters().seeded.value() == 1);
  CHECK(g.counters().ransac.value() == 1);  // the first sweep only
  const Score s = score(second, g.labels(), g.config().inlier_band_m);
  CHECK(double(s.ground_kept) / double(s.ground) >= 0.98);
  CHECK(s.obstacle_high_rejected == s.obstacle_high);
}

TEST_CASE("a seed that no longer explains the sweep falls back to RANSAC") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundEstimator g(GroundConfig{});
  Plane stale;  // the ground 0.3 m lower than it is (the robot climbed a step)
  stale.offset_m = 0.3F;
  g.set_seed(stale, 0.8F);
  const auto fit = g.estimate(sweep.cloud);
  REQUIRE(fit.has_value());
  CHECK_FALSE(fit->from_seed);
  CHECK(std::fabs(fit->plane.offset_m) < 0.005F);
  CHECK(g.counters().seed_rejected.value() == 1);
  CHECK(g.counters().ransac.value() == 1);
}

TEST_CASE("facing a wall the estimate is refused, counted, and the seed kept") {
  // A wall 0.6 m ahead filling the view: only the strip of ground before it is seen.
  auto spec = footing::test::obstacle_scene();
  spec.boxes.clear();
  spec.boxes.push_back({{0.6F, -10.0F, -1.0F}, {1.0F, 10.0F, 3.0F}, false, 0.0F, 3000.0F});
  spec.first_pitch_rad = -0.3F;  // looking up the wall as well
  spec.last_pitch_rad = 0.4F;
  const auto sweep = footing::test::make_sweep(spec);
  GroundEstimator g(GroundConfig{});
  Plane floor;
  g.set_seed(floor, 0.9F);
  const auto fit = g.estimate(sweep.cloud);
  REQUIRE_FALSE(fit.has_value());
  CHECK(fit.error() == Error::out_of_range);
  CHECK(g.counters().refused_no_plane.value() == 1);
  REQUIRE(g.labels().size() == sweep.cloud.size());
  CHECK(std::all_of(g.labels().begin(), g.labels().end(), [](GroundLabel l) { return l == GroundLabel::unknown; }));
  CHECK(std::isnan(g.height_m()[0]));
  REQUIRE(g.seed_plane().has_value());
  CHECK(g.seed_plane()->offset_m == 0.0F);
}

TEST_CASE("too few points, too many points and a bad configuration are errors") {
  PointCloud few;
  few.reserve(10);
  for (int i = 0; i < 10; ++i) few.push_back(Point{float(i), 0.0F, 0.0F});
  GroundEstimator g(GroundConfig{});
  auto r = g.estimate(few);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::out_of_range);
  CHECK(g.counters().refused_too_few_points.value() == 1);

  GroundConfig small;
  small.max_points = 5;
  GroundEstimator tiny(small);
  r = tiny.estimate(few);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::capacity_exceeded);
  CHECK(tiny.counters().capacity_exceeded.value() == 1);

  GroundConfig bad;
  bad.inlier_band_m = 0.0F;
  GroundEstimator b(bad);
  r = b.estimate(few);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::invalid_argument);
}

TEST_CASE("the same seed gives the same plane; reset() restarts the generator") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundEstimator a(GroundConfig{}), b(GroundConfig{});
  const auto fa = a.estimate(sweep.cloud);
  const auto fb = b.estimate(sweep.cloud);
  REQUIRE(fa.has_value());
  REQUIRE(fb.has_value());
  CHECK(fa->plane.normal == fb->plane.normal);
  CHECK(fa->plane.offset_m == fb->plane.offset_m);
  CHECK(fa->iterations == fb->iterations);
  a.reset();
  CHECK_FALSE(a.seed_plane().has_value());
  const auto again = a.estimate(sweep.cloud);
  REQUIRE(again.has_value());
  CHECK_FALSE(again->from_seed);
  CHECK(again->plane.offset_m == fa->plane.offset_m);
}

TEST_CASE("local planes follow ground that bends where one plane cannot") {
  // Flat to x = 1.5 m, then rising at 15 % (a bank): one plane with a 4 cm band
  // loses the far part.
  footing::test::SweepSpec spec;
  spec.ground = [](float x, float) { return x > 1.5F ? 0.15F * (x - 1.5F) : 0.0F; };
  spec.lines = 20;
  spec.steps = 201;
  const auto sweep = footing::test::make_sweep(spec);
  GroundConfig global_only;
  GroundConfig local = global_only;
  local.local.enabled = true;
  local.local.patch_m = 0.5F;
  GroundEstimator g1(global_only), g2(local);
  const auto f1 = g1.estimate(sweep.cloud);
  const auto f2 = g2.estimate(sweep.cloud);
  REQUIRE(f1.has_value());
  REQUIRE(f2.has_value());
  CHECK(f1->local_planes == 0);
  CHECK(f2->local_planes > 4);
  CHECK(f1->inlier_fraction < 0.9F);
  CHECK(f2->inlier_fraction > 0.97F);
  CHECK(g2.patch_planes().size() == 20U * 20U);
  CHECK(g1.patch_planes().empty());
}

TEST_CASE("estimate allocates nothing, seeded or not, with local planes") {
  const auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  GroundConfig c;
  c.local.enabled = true;
  GroundEstimator g(c);
  footing::test::AllocationCounter counter;
  REQUIRE(g.estimate(sweep.cloud).has_value());  // RANSAC
  REQUIRE(g.estimate(sweep.cloud).has_value());  // seeded
  g.reset();
  REQUIRE(g.estimate(sweep.cloud).has_value());
  CHECK(counter.allocations() == 0);
}

TEST_CASE("a point with NaN coordinates is an obstacle candidate, not a ground point") {
  auto sweep = footing::test::make_sweep(footing::test::obstacle_scene());
  sweep.cloud.x_m[100] = std::numeric_limits<float>::quiet_NaN();
  sweep.cloud.z_m[200] = std::numeric_limits<float>::quiet_NaN();
  GroundConfig c;
  c.local.enabled = true;
  GroundEstimator g(c);
  const auto fit = g.estimate(sweep.cloud);
  REQUIRE(fit.has_value());
  CHECK(std::isfinite(fit->plane.offset_m));
  CHECK(g.labels()[100] == GroundLabel::obstacle);
  CHECK(g.labels()[200] == GroundLabel::obstacle);
}
