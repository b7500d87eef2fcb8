// Rays against issue 14's geometry: kerb risers, the shadow inside a hole, ramps and rocks.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using Eigen::Vector3d;
using footing::TerrainClass;

namespace {

World world_with(const std::string& extra) {
  return World(test::parse_or_die(test::flat_yaml(extra)));
}

}  // namespace

TEST_CASE("a ray hits a kerb's riser at the face's range, with the face's normal",
          "[world][cast][geometry]") {
  const World w = world_with(R"(
relief:
  - {kind: raised, height_m: 0.15, material: metal, polygon: [[2, -5], [10, -5], [10, 5], [2, 5]]}
)");
  // Level, 10 cm up: the face at x = 2, square on.
  auto hit = w.cast({0.0, 0.0, 0.10}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0).margin(1e-9));
  CHECK(hit->point.z() == Approx(0.10).margin(1e-9));
  CHECK(hit->normal.x() == Approx(-1.0));
  CHECK(hit->incidence_rad == Approx(0.0).margin(1e-9));
  CHECK(hit->material == TerrainClass::metal);
  CHECK(hit->obstacle == -1);
  // From the laser's height, aimed at points on the riser: they are hit there.
  const Vector3d o(0.0, 0.3, 0.38);
  for (double z : {0.01, 0.05, 0.10, 0.14}) {
    INFO("z " << z);
    const Vector3d target(2.0, 0.1, z);
    hit = w.cast(o, target - o);
    REQUIRE(hit);
    CHECK((hit->point - target).norm() < 1e-6);
    CHECK(hit->range_m == Approx((target - o).norm()).margin(1e-6));
    CHECK(std::abs(hit->normal.z()) < 1e-12);
    // The incidence is from the face's normal: the angle of the ray to -x.
    CHECK(hit->incidence_rad == Approx(std::acos((target - o).normalized().x())).margin(1e-9));
  }
  // Past the riser's top the ray lands on the pavement at z = 0.15, short of it on the road.
  hit = w.cast(o, Vector3d(3.0, 0.0, 0.15) - o);
  REQUIRE(hit);
  CHECK(hit->point.x() == Approx(3.0).margin(1e-6));
  CHECK(hit->point.z() == Approx(0.15).margin(1e-6));
  CHECK(hit->normal.z() == Approx(1.0));
  hit = w.cast(o, Vector3d(1.9, 0.0, 0.0) - o);
  REQUIRE(hit);
  CHECK(hit->point.x() == Approx(1.9).margin(1e-6));
  CHECK(hit->material == TerrainClass::concrete);
  // A kerb down: looking from the pavement onto the road, the riser faces away, unseen.
  const World down = world_with(R"(
relief:
  - {kind: lowered, depth_m: 0.12, polygon: [[2, -5], [10, -5], [10, 5], [2, 5]]}
)");
  hit = down.cast({0.0, 0.0, 0.38}, {1.0, 0.0, -0.1});
  REQUIRE(hit);
  CHECK(hit->point.z() == Approx(-0.12).margin(1e-6));
  CHECK(hit->point.x() == Approx(5.0).margin(1e-6));  // 0.38 + 0.12 down at 0.1 per metre
}

TEST_CASE("the inside of a hole is shadowed by its near edge; its far wall is seen",
          "[world][cast][geometry]") {
  const World w = world_with(R"(
relief:
  - {kind: hole, depth_m: 0.3, polygon: [[3.0, -1.0], [3.5, -1.0], [3.5, 1.0], [3.0, 1.0]]}
)");
  const Vector3d o(0.0, 0.0, 0.38);
  int far_wall = 0;
  double deepest = 0.0;
  for (int i = 0; i <= 400; ++i) {
    // Rays that would meet z = 0 between x = 2.9 and 3.6 on flat ground.
    const double x0 = 2.9 + 0.7 * i / 400.0;
    const auto hit = w.cast(o, Vector3d(x0, 0.0, 0.0) - o);
    REQUIRE(hit);
    deepest = std::min(deepest, hit->point.z());
    if (std::abs(hit->point.x() - 3.5) < 1e-9 && hit->point.z() < 0.0) {
      ++far_wall;
      CHECK(hit->normal.x() == Approx(-1.0));
    }
    // No ray reaches the floor: from 0.38 m up at 3 m, a 0.5 m hole shows at most
    // 0.5 * 0.38 / 3 of its far wall.
    CHECK(hit->point.z() > -0.5 * 0.38 / 3.0 - 1e-9);
  }
  CHECK(far_wall > 10);
  CHECK(deepest < -0.05);
  // From straight above, the floor.
  const auto down = w.cast({3.25, 0.0, 1.0}, {0.0, 0.0, -1.0});
  REQUIRE(down);
  CHECK(down->point.z() == Approx(-0.3).margin(1e-9));
}

TEST_CASE("a ramp's height is linear and its normal tilts the incidence", "[world][cast][geometry]") {
  const World w = world_with(R"(
relief:
  - {kind: ramp, from_m: [0, 0], to_m: [2, 0], from_height_m: 0.0, to_height_m: 0.2,
     polygon: [[0, -1], [2, -1], [2, 1], [0, 1]]}
)");
  CHECK(w.ground_height_m(1.0, 0.5) == Approx(0.1));
  CHECK(w.ground_height_m(-0.5, 0.0) == Approx(0.0));
  CHECK(w.ground_height_m(2.5, 0.0) == Approx(0.0));  // past the ramp's polygon: a step down
  const auto hit = w.cast({1.0, 0.0, 1.0}, {0.0, 0.0, -1.0});
  REQUIRE(hit);
  CHECK(hit->point.z() == Approx(0.1).margin(1e-9));
  CHECK(hit->incidence_rad == Approx(std::atan(0.1)).margin(1e-9));
  CHECK((w.ground_normal(1.0, 0.0) - Vector3d(-0.1, 0.0, 1.0).normalized()).norm() < 1e-12);
}

TEST_CASE("a rock is half an ellipsoid on the ground", "[world][cast][geometry]") {
  const World w = world_with(R"(
obstacles:
  - {shape: rock, material: sand, center_m: [2, 0], size_m: [0.6, 0.4, 0.2], yaw_rad: 0.0}
)");
  auto hit = w.cast({2.0, 0.0, 1.0}, {0.0, 0.0, -1.0});
  REQUIRE(hit);
  CHECK(hit->point.z() == Approx(0.2).margin(1e-9));
  CHECK(hit->material == TerrainClass::sand);
  CHECK(hit->obstacle == 0);
  CHECK(hit->normal.z() == Approx(1.0));
  // Halfway out along its length: z = 0.2 sqrt(1 - 0.5^2).
  hit = w.cast({2.15, 0.0, 1.0}, {0.0, 0.0, -1.0});
  REQUIRE(hit);
  CHECK(hit->point.z() == Approx(0.2 * std::sqrt(0.75)).margin(1e-9));
  CHECK(w.surface_height_m(2.15, 0.0) == Approx(0.2 * std::sqrt(0.75)));
  // Level at 10 cm: its side, at x = 2 - 0.3 sqrt(1 - 0.5^2).
  hit = w.cast({0.0, 0.0, 0.1}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->point.x() == Approx(2.0 - 0.3 * std::sqrt(0.75)).margin(1e-9));
  // Beside it, the ground.
  CHECK_FALSE(w.cast({0.0, 0.5, 0.1}, {1.0, 0.0, 0.0}));
}

TEST_CASE("the laser's scan returns points on a kerb's riser", "[world][laser][geometry]") {
  const World w = world_with(R"(
relief:
  - {kind: raised, height_m: 0.12, polygon: [[1.2, -5], [10, -5], [10, 5], [1.2, 5]]}
)");
  const ScanGeometry g;
  std::vector<SimReturn> out(g.step_count());
  int on_face = 0;
  for (double tilt : {0.10, 0.15, 0.2, 0.25}) {
    REQUIRE(w.scan(0, static_cast<float>(tilt), out, g));
    for (const SimReturn& r : out) {
      if (std::abs(r.x_m - 1.2F) < 1e-4F && r.z_m > 0.0F && r.z_m < 0.12F) ++on_face;
    }
  }
  CHECK(on_face > 50);
}
