#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;
using Eigen::Vector3d;

TEST_CASE("a ray hits a flat plane at the analytic range", "[world][cast]") {
  const World w(test::parse_or_die(test::flat_yaml()));
  const double h = 0.38;
  for (double dep_deg : {2.0, 5.0, 10.0, 30.0, 60.0, 90.0}) {
    const double dep = dep_deg * std::numbers::pi / 180.0;
    const Vector3d dir(std::cos(dep) * std::cos(0.3), std::cos(dep) * std::sin(0.3), -std::sin(dep));
    const auto hit = w.cast({1.0, 2.0, h}, dir);
    INFO("depression " << dep_deg << " deg");
    REQUIRE(hit);
    CHECK(hit->range_m == Approx(h / std::sin(dep)).margin(1e-6));
    CHECK(hit->point.z() == Approx(0.0).margin(1e-6));
    CHECK(hit->incidence_rad == Approx(std::numbers::pi / 2.0 - dep).margin(1e-9));
    CHECK(hit->material == TerrainClass::concrete);
    CHECK(hit->obstacle == -1);
  }
  // Up, level, and beyond the maximum range: nothing.
  CHECK_FALSE(w.cast({0, 0, h}, {1, 0, 0.1}));
  CHECK_FALSE(w.cast({0, 0, h}, {1, 0, 0}));
  CHECK_FALSE(w.cast({0, 0, h}, {1, 0, -0.001}, 30.0));  // would hit at 380 m
  CHECK_FALSE(w.cast({0, 0, -0.1}, {0, 0, -1}));          // from under the ground
  CHECK_FALSE(w.cast({0, 0, h}, {0, 0, 0}));              // no direction
}

TEST_CASE("incidence is measured from the normal of a tilted plane", "[world][cast]") {
  // Ground rising 0.2 m per metre along +x: normal (-0.2, 0, 1)/|.|.
  const World w(test::parse_or_die(test::flat_yaml("", "ground: {default_material: sand, slope: [0.2, 0.0]}")));
  const Vector3d n = Vector3d(-0.2, 0.0, 1.0).normalized();
  CHECK((w.ground_normal(3.0, -1.0) - n).norm() < 1e-12);
  // Straight down: incidence = atan(0.2).
  auto hit = w.cast({0.5, 0.0, 1.0}, {0, 0, -1});
  REQUIRE(hit);
  CHECK(hit->incidence_rad == Approx(std::atan(0.2)).margin(1e-9));
  CHECK(hit->range_m == Approx(1.0 - 0.1).margin(1e-9));
  // Along the normal: incidence 0; at 60 degrees to it in the x-z plane: 60 degrees.
  hit = w.cast({0.0, 0.0, 1.0}, -n);
  REQUIRE(hit);
  CHECK(hit->incidence_rad == Approx(0.0).margin(1e-6));
  const Vector3d tangent = Vector3d(1.0, 0.0, 0.2).normalized();
  const double a = 60.0 * std::numbers::pi / 180.0;
  hit = w.cast({0.0, 0.0, 1.0}, -std::cos(a) * n + std::sin(a) * tangent);
  REQUIRE(hit);
  CHECK(hit->incidence_rad == Approx(a).margin(1e-9));
  CHECK(hit->material == TerrainClass::sand);
}

TEST_CASE("hits on a wavy height field lie on the surface", "[world][cast]") {
  const World w(test::parse_or_die(test::flat_yaml("", R"(ground:
  default_material: grass
  waves:
    - {amplitude_m: 0.03, wavelength_m: 1.5, direction_rad: 0.4}
    - {amplitude_m: 0.01, wavelength_m: 0.4, direction_rad: 2.0, phase_rad: 1.0}
)")));
  Rng rng(5);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const double dep = rng.uniform(0.03, 1.5);
    const double az = rng.uniform(0.0, 6.28);
    const Vector3d o(rng.uniform(-5, 5), rng.uniform(-5, 5), 0.38);
    const auto hit = w.cast(o, {std::cos(dep) * std::cos(az), std::cos(dep) * std::sin(az), -std::sin(dep)});
    if (!hit) continue;
    ++hits;
    REQUIRE(std::abs(hit->point.z() - w.ground_height_m(hit->point.x(), hit->point.y())) < 1e-6);
    // No earlier crossing: the ray is above the ground at 1 mm steps before the hit.
    if (i % 50 == 0) {
      const Vector3d d = (hit->point - o).normalized();
      for (double s = 0.0; s < hit->range_m - 1e-3; s += 1e-3) {
        const Vector3d p = o + s * d;
        REQUIRE(p.z() > w.ground_height_m(p.x(), p.y()));
      }
    }
  }
  CHECK(hits > 1900);
}

TEST_CASE("obstacles are hit before the ground, with their material", "[world][cast]") {
  const World w(test::parse_or_die(test::flat_yaml(R"(obstacles:
  - {shape: box, material: metal, center_m: [2.0, 0.0], size_m: [0.5, 1.0, 0.6], yaw_rad: 0.0}
  - {shape: cylinder, material: grass, center_m: [0.0, 3.0], radius_m: 0.25, height_m: 1.0}
)")));
  auto hit = w.cast({0.0, 0.0, 0.3}, {1, 0, 0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(1.75).margin(1e-9));
  CHECK(hit->material == TerrainClass::metal);
  CHECK(hit->obstacle == 0);
  CHECK(hit->incidence_rad == Approx(0.0).margin(1e-9));
  hit = w.cast({0.0, 0.0, 0.3}, {0, 1, 0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.75).margin(1e-9));
  CHECK(hit->material == TerrainClass::grass);
  // Over the box's top (0.6 m): the ground beyond.
  hit = w.cast({0.0, 0.0, 0.7}, Vector3d(1, 0, -0.03));
  REQUIRE(hit);
  CHECK(hit->obstacle == -1);
  CHECK(hit->material == TerrainClass::concrete);
}
