// Issue 15's vegetation volumes: the span a ray spends inside one is exact; the laser's returns
// follow Beer-Lambert (the fraction passing through to the surface behind, the depth of the
// first stem), partial hits are weaker and scattered in range, everything is deterministic, the
// per-return truth says ground / soft / hard and which object, and the camera sees them.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using Eigen::Vector3d;
using footing::TerrainClass;

namespace {

World world_with(const std::string& extra) { return World(test::parse_or_die(test::flat_yaml(extra))); }

}  // namespace

TEST_CASE("a ray's span inside a vegetation volume is exact", "[world][vegetation]") {
  const World w = world_with(R"(
vegetation:
  - {kind: grass, center_m: [5, 0], size_m: [2, 2], height_m: 0.5, density_per_m: 3.0}
  - {kind: bush, shape: cylinder, center_m: [0, 4], radius_m: 0.5, height_m: 1.0, density_per_m: 8.0}
)");
  auto sp = w.vegetation_span(0, {0.0, 0.0, 0.25}, {1.0, 0.0, 0.0}, 30.0);
  REQUIRE(sp);
  CHECK(sp->enter_m == Approx(4.0).margin(1e-12));
  CHECK(sp->exit_m == Approx(6.0).margin(1e-12));
  CHECK_FALSE(w.vegetation_span(0, {0.0, 0.0, 0.6}, {1.0, 0.0, 0.0}, 30.0));  // over the top
  CHECK_FALSE(w.vegetation_span(0, {0.0, 1.1, 0.25}, {1.0, 0.0, 0.0}, 30.0));  // beside it
  // Coming down from 0.55 m: enters through the side at x = 4 (z 0.47), leaves at x = 6.
  const Vector3d d = Vector3d(5.0, 0.0, -0.1).normalized();
  sp = w.vegetation_span(0, {0.0, 0.0, 0.55}, d, 30.0);
  REQUIRE(sp);
  CHECK(sp->enter_m == Approx(4.0 / d.x()).margin(1e-12));
  CHECK(sp->exit_m == Approx(6.0 / d.x()).margin(1e-12));
  // Steeper: enters through the top (z = 0.5).
  const Vector3d e = Vector3d(1.0, 0.0, -0.1).normalized();
  sp = w.vegetation_span(0, {0.0, 0.0, 0.9}, e, 30.0);
  REQUIRE(sp);
  CHECK(sp->enter_m == Approx(4.0 / e.x()).margin(1e-12));  // z at x = 4 is 0.5: the corner
  sp = w.vegetation_span(0, {0.0, 0.0, 0.95}, e, 30.0);
  REQUIRE(sp);
  CHECK(sp->enter_m == Approx(4.5 / e.x()).margin(1e-12));  // through the top at x = 4.5
  CHECK(sp->exit_m == Approx(6.0 / e.x()).margin(1e-12));
  // The cylinder, through its axis: 1 m of bush.
  sp = w.vegetation_span(1, {0.0, 0.0, 0.5}, {0.0, 1.0, 0.0}, 30.0);
  REQUIRE(sp);
  CHECK(sp->enter_m == Approx(3.5).margin(1e-12));
  CHECK(sp->exit_m == Approx(4.5).margin(1e-12));
  CHECK(w.transmittance({0.0, 0.0, 0.5}, {0.0, 1.0, 0.0}, 30.0) == Approx(std::exp(-8.0)));
  CHECK(w.transmittance({0.0, 0.0, 0.5}, {0.0, 1.0, 0.0}, 4.0) == Approx(std::exp(-4.0)));
  // The volume ends at the surface the caller gives (max range).
  sp = w.vegetation_span(0, {0.0, 0.0, 0.25}, {1.0, 0.0, 0.0}, 5.0);
  REQUIRE(sp);
  CHECK(sp->exit_m == Approx(5.0));
}

TEST_CASE("the laser passes through vegetation with the Beer-Lambert probability", "[world][vegetation][laser]") {
  // Grass 1 m tall in front of a wall; the scan plane level at 0.38 m.
  const World w = world_with(R"(
vegetation:
  - {kind: grass, center_m: [3, 0], size_m: [2, 6], height_m: 1.0, density_per_m: 0.8, stem_spread_m: 0.02, min_coverage: 0.3}
obstacles:
  - {shape: wall, material: concrete, from_m: [4.5, -4], to_m: [4.5, 4], thickness_m: 0.2, height_m: 2.0}
)");
  const ScanGeometry geometry;
  std::vector<SimReturn> steps(geometry.step_count());
  double expected_pass = 0.0, var_pass = 0.0, passed = 0.0;
  double depth_sum = 0.0, depth_expected = 0.0;
  double cover_sum = 0.0;
  double scatter2 = 0.0;
  int soft = 0;
  const LaserModel& laser = w.scene().laser;
  for (int k = 0; k < 60; ++k) {
    const footing::Nanoseconds t = k * geometry.scan_period_ns;
    REQUIRE(w.scan(t, 0.0F, steps, geometry));
    const Eigen::Isometry3d pose = w.laser_pose(t, 0.0);  // the robot stands still
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const double a = geometry.step_angle_rad(static_cast<std::uint32_t>(i));
      const Vector3d dir = pose.linear() * Vector3d(std::cos(a), std::sin(a), 0.0);
      const auto span = w.vegetation_span(0, pose.translation(), dir, 30.0);
      if (!span) continue;
      const auto surface = w.cast(pose.translation(), dir, 30.5);  // the wall, or nothing
      const double len = std::min(span->exit_m, surface ? surface->range_m : 30.5) - span->enter_m;
      const double tr = std::exp(-0.8 * len);
      expected_pass += tr;
      var_pass += tr * (1.0 - tr);
      const SimReturn& r = steps[i];
      if (r.kind == ReturnKind::hard || r.kind == ReturnKind::none) {
        passed += 1.0;
        CHECK(r.object == (surface ? 0 : -1));
        continue;
      }
      REQUIRE(r.kind == ReturnKind::soft);
      CHECK(r.object == 0);
      CHECK(r.truth == TerrainClass::grass);
      ++soft;
      const double depth = static_cast<double>(r.true_range_m) - span->enter_m;
      CHECK(depth >= 0.0);
      CHECK(depth <= len + 1e-4);
      depth_sum += depth;
      // The mean of an exponential (mean 1 / mu) truncated to [0, len].
      depth_expected += 1.0 / 0.8 - len * tr / (1.0 - tr);
      cover_sum += r.intensity / mean_intensity(laser, laser.of(Surface::stems), r.true_range_m, r.incidence_rad);
      if (r.range_mm_or_code >= kScipDminMm) {
        const double e = r.range_mm_or_code * 1e-3 - static_cast<double>(r.true_range_m);
        scatter2 += e * e;
      }
    }
  }
  REQUIRE(soft > 1000);
  INFO("passed " << passed << " expected " << expected_pass);
  CHECK(std::abs(passed - expected_pass) < 4.0 * std::sqrt(var_pass));
  CHECK(depth_sum / soft == Approx(depth_expected / soft).epsilon(0.05));
  // Partial hits: the intensity scaled by a coverage uniform in [0.3, 1] (mean 0.65).
  CHECK(cover_sum / soft == Approx(0.65).epsilon(0.05));
  // Range scattered by the stems (2 cm) and the sensor (1 cm).
  CHECK(std::sqrt(scatter2 / soft) == Approx(std::hypot(0.02, 0.01)).epsilon(0.1));
}

TEST_CASE("vegetation returns are deterministic given the scene seed", "[world][vegetation]") {
  const std::string yaml = R"(
vegetation:
  - {kind: bush, shape: cylinder, center_m: [2, 0], radius_m: 0.6, height_m: 1.0, density_per_m: 2.0}
)";
  const World a = world_with(yaml);
  const World b = world_with(yaml);
  const ScanGeometry geometry;
  std::vector<SimReturn> ra(geometry.step_count()), rb(geometry.step_count()), rc(geometry.step_count());
  REQUIRE(a.scan(12345, 0.1F, ra, geometry));
  REQUIRE(b.scan(12345, 0.1F, rb, geometry));
  REQUIRE(a.scan(12345 + geometry.scan_period_ns, 0.1F, rc, geometry));
  int same = 0, differ = 0, soft = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    CHECK(ra[i].range_mm_or_code == rb[i].range_mm_or_code);
    CHECK(ra[i].intensity == rb[i].intensity);
    CHECK(ra[i].kind == rb[i].kind);
    if (ra[i].kind == ReturnKind::soft) ++soft;
    (ra[i].range_mm_or_code == rc[i].range_mm_or_code ? same : differ) += 1;
  }
  CHECK(soft > 20);
  CHECK(differ > 20);  // another scan, other draws
}

TEST_CASE("tall grass hides a rock that some beams still reach", "[world][vegetation][truth]") {
  const World w = world_with(R"(
vegetation:
  - {kind: grass, center_m: [3, 0], size_m: [3, 3], height_m: 0.6, density_per_m: 2.5}
obstacles:
  - {shape: rock, material: concrete, center_m: [3.5, 0], size_m: [0.6, 0.5, 0.3], irregularity: 0.2, surface: stone}
)");
  const ScanGeometry geometry;
  std::vector<SimReturn> steps(geometry.step_count());
  int ground = 0, soft = 0, rock = 0;
  for (int k = 0; k < 200; ++k) {
    const footing::Nanoseconds t = k * geometry.scan_period_ns;
    REQUIRE(w.scan(t, static_cast<float>(0.05 + 0.002 * k), steps, geometry));
    for (const SimReturn& r : steps) {
      if (r.kind == ReturnKind::ground) {
        ++ground;
        CHECK(r.object == -1);
      }
      if (r.kind == ReturnKind::soft) {
        ++soft;
        CHECK(r.z_m <= 0.6F + 1e-4F);
      }
      if (r.kind == ReturnKind::hard) {
        ++rock;
        CHECK(r.object == 0);
      }
      if (r.kind == ReturnKind::none) CHECK(r.range_mm_or_code == kScipNoObject);
    }
  }
  CHECK(ground > 0);
  CHECK(soft > 10 * rock);  // mostly hidden
  CHECK(rock > 0);          // but not entirely
}

TEST_CASE("the camera sees vegetation green over concrete, labelled with its material",
          "[world][vegetation][camera]") {
  const std::string grass = R"(
vegetation:
  - {kind: grass, center_m: [2.0, 0], size_m: [1.5, 3], height_m: 0.5, density_per_m: 6.0}
)";
  const World w = world_with(grass);
  const World bare = world_with("");
  footing::ImageRgb8 image, bare_image;
  LabelImage labels;
  w.render(0, image, &labels);
  bare.render(0, bare_image);
  long grass_px = 0;
  double g_minus_r = 0.0, bare_g_minus_r = 0.0;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      if (labels.at(u, v) != TerrainClass::grass) continue;
      ++grass_px;
      const std::uint8_t* p = image.row(v) + 3 * u;
      const std::uint8_t* q = bare_image.row(v) + 3 * u;
      g_minus_r += static_cast<double>(p[1]) - p[0];
      bare_g_minus_r += static_cast<double>(q[1]) - q[0];
    }
  }
  REQUIRE(grass_px > 1000);
  CHECK(g_minus_r / static_cast<double>(grass_px) > 10.0);
  CHECK(bare_g_minus_r / static_cast<double>(grass_px) < 3.0);
}

TEST_CASE("vegetation keys are checked and named", "[world][vegetation][scene]") {
  auto s = parse_scene(test::flat_yaml(R"(
vegetation:
  - {kind: grass, center_m: [3, 0], height_m: 0.5}
  - {kind: moss, center_m: [3, 0], height_m: 0.5, density_per_m: 2}
  - {kind: bush, center_m: [3, 0], height_m: 0.5, density_per_m: -1}
)"));
  REQUIRE_FALSE(s);
  const std::string m = s.error().message;
  INFO(m);
  CHECK(m.find("vegetation[0].density_per_m: required key is missing") != std::string::npos);
  CHECK(m.find("vegetation[1].kind: expected one of grass | bush, got \"moss\"") != std::string::npos);
  CHECK(m.find("vegetation[2].density_per_m") != std::string::npos);
  auto ok = parse_scene(test::flat_yaml(R"(
vegetation:
  - {kind: bush, shape: cylinder, center_m: [3, 0], radius_m: 0.4, height_m: 0.8, density_per_m: 5}
)"));
  REQUIRE(ok);
  REQUIRE(ok->vegetation.size() == 1);
  CHECK(ok->vegetation[0].surface == Surface::leaves);
  CHECK(ok->vegetation[0].material == TerrainClass::grass);
  CHECK(validate_scene(*ok));
  ok->vegetation[0].density_per_m = 0.0;
  CHECK_FALSE(validate_scene(*ok));
}

TEST_CASE("issue 15's scenarios load, walk or stand, and return ground, soft and hard",
          "[world][vegetation][scene]") {
  int standing = 0, walking = 0;
  for (auto name : kObstacleScenarios) {
    INFO(name);
    auto s = load_scenario(std::string(name));
    if (!s) FAIL(s.error().message);
    CHECK(s->name == name);
    CHECK(validate_scene(*s));
    CHECK_FALSE(s->vegetation.empty());
    (s->robot.speed_mps > 0.0 ? walking : standing) += 1;
    const World w(std::move(*s));
    const ScanGeometry geometry;
    std::vector<SimReturn> steps(geometry.step_count());
    std::array<int, 4> kinds{};
    for (int k = 0; k < 80; ++k) {  // 2 s from where the robot is 10 s in
      const footing::Nanoseconds t = (400 + k) * geometry.scan_period_ns;
      REQUIRE(w.scan(t, static_cast<float>(w.tilt_at_rad(t)), steps, geometry));
      for (const SimReturn& r : steps) ++kinds[static_cast<std::size_t>(r.kind)];
    }
    CHECK(kinds[static_cast<std::size_t>(ReturnKind::ground)] > 1000);
    CHECK(kinds[static_cast<std::size_t>(ReturnKind::soft)] > 1000);
    CHECK(kinds[static_cast<std::size_t>(ReturnKind::hard)] > 50);
  }
  CHECK(standing >= 1);
  CHECK(walking >= 2);
  // park_edge's rock is hidden: under the tongue of grass that crosses the path.
  auto s = load_scenario("park_edge");
  REQUIRE(s);
  const World w(std::move(*s));
  const Obstacle& rock = w.scene().obstacles[0];
  CHECK(rock.shape == ObstacleShape::rock);
  const Vector3d top(rock.center_m.x, rock.center_m.y, w.surface_height_m(rock.center_m.x, rock.center_m.y));
  CHECK(w.vegetation_span(1, top - Vector3d(0.0, 0.0, 0.01), {0.0, 0.0, 1.0}, 1.0).has_value());
}
