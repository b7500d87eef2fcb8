// Issue 19's objects: the object class of every obstacle and vegetation volume (defaults by
// shape, the scene key), the bench and the fence as unions of boxes hit where their parts are,
// the per-return object class, and the object scenarios.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "footing/sim/world/world.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using Eigen::Vector3d;
using footing::ObjectClass;

namespace {

World world_with(const std::string& extra) {
  return World(test::parse_or_die(test::flat_yaml(extra)));
}

}  // namespace

TEST_CASE("every obstacle and vegetation volume has an object class, by shape unless given",
          "[world][objects][scene]") {
  const Scene s = test::parse_or_die(test::flat_yaml(R"(
obstacles:
  - {shape: post, material: metal, center_m: [2, 0]}
  - {shape: trunk, material: sand, center_m: [2, 1]}
  - {shape: wall, material: concrete, from_m: [3, -1], to_m: [3, 1]}
  - {shape: rock, material: concrete, center_m: [2, 2]}
  - {shape: box, material: concrete, center_m: [2, 3]}
  - {shape: cylinder, material: concrete, center_m: [2, 4]}
  - {shape: bench, material: sand, center_m: [2, 5]}
  - {shape: fence, material: sand, from_m: [5, -1], to_m: [5, 1]}
  - {shape: box, material: concrete, center_m: [2, 6], object_class: bench}
  - {shape: post, material: metal, center_m: [2, 7], object_class: unknown}
vegetation:
  - {kind: bush, center_m: [6, 0], height_m: 1.0, density_per_m: 3}
  - {kind: grass, center_m: [6, 2], height_m: 0.4, density_per_m: 3}
  - {kind: bush, center_m: [6, 4], height_m: 1.0, density_per_m: 3, object_class: wall}
)"));
  const std::array<ObjectClass, 10> expect = {
      ObjectClass::post,    ObjectClass::trunk, ObjectClass::wall, ObjectClass::rock,  ObjectClass::unknown,
      ObjectClass::unknown, ObjectClass::bench, ObjectClass::wall, ObjectClass::bench, ObjectClass::unknown};
  REQUIRE(s.obstacles.size() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    INFO("obstacles[" << i << "]");
    CHECK(s.obstacles[i].object_class == expect[i]);
  }
  REQUIRE(s.vegetation.size() == 3);
  CHECK(s.vegetation[0].object_class == ObjectClass::bush);
  CHECK(s.vegetation[1].object_class == ObjectClass::unknown);  // grass is terrain
  CHECK(s.vegetation[2].object_class == ObjectClass::wall);
  // The bench's and the fence's defaults.
  const Obstacle& bench = s.obstacles[6];
  CHECK(bench.length_m == 1.6);
  CHECK(bench.depth_m == 0.42);
  CHECK(bench.seat_height_m == 0.44);
  CHECK(bench.backrest);
  CHECK(bench.surface == Surface::wood);
  const Obstacle& fence = s.obstacles[7];
  CHECK(fence.height_m == 1.2);
  CHECK(fence.thickness_m == 0.03);
  CHECK(fence.post_spacing_m == 2.0);
  CHECK(fence.post_width_m == 0.1);
  CHECK(fence.rails == 2);
  CHECK(fence.surface == Surface::wood);
  // Walls keep theirs (thickness 0.2, masonry).
  CHECK(s.obstacles[2].thickness_m == 0.2);
  CHECK(s.obstacles[2].surface == Surface::masonry);
  CHECK(validate_scene(s));
}

TEST_CASE("a bench: the laser sees under the seat between the legs, the seat, the legs and the backrest",
          "[world][objects][cast]") {
  // Seat 1.6 x 0.42 m, top 0.44 m, along x at (3, 0); legs 0.12 m in from the ends
  // (x = 3 -+ 0.68) and 4 cm in from the front and back edges (y = -+0.17), 6 cm square.
  const World w = world_with(R"(
obstacles:
  - {shape: bench, material: sand, center_m: [3, 0]}
  - {shape: bench, material: metal, surface: painted, center_m: [3, 4], backrest: false,
     length_m: 1.8, depth_m: 0.45, seat_height_m: 0.46}
)");
  // Across the bench at 0.2 m, between the legs: under the seat, nothing.
  CHECK_FALSE(w.cast({3.0, -2.0, 0.2}, {0.0, 1.0, 0.0}, 3.9));
  // Along it at 0.2 m, between the front and back legs: nothing either.
  CHECK_FALSE(w.cast({0.0, 0.0, 0.2}, {1.0, 0.0, 0.0}, 6.0));
  // At the seat's height: its front face (local -y is the back: the ray comes from behind).
  auto hit = w.cast({3.0, -2.0, 0.42}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->obstacle == 0);
  CHECK(hit->range_m == Approx(2.0 - 0.21).margin(1e-12));
  CHECK(hit->normal.y() == Approx(-1.0));
  CHECK(hit->surface == Surface::wood);
  // At 0.2 m through a leg: the leg's face, 0.17 + 0.03 m from the centre line.
  hit = w.cast({3.68, -2.0, 0.2}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 - 0.20).margin(1e-12));
  // Along the bench at the seat's height: its end, 0.8 m from the centre.
  hit = w.cast({0.0, 0.0, 0.43}, {1.0, 0.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0 - 0.8).margin(1e-12));
  CHECK(hit->normal.x() == Approx(-1.0));
  // The backrest: its panel 0.08..0.40 m over the seat along the back edge (y -0.21..-0.17).
  hit = w.cast({3.0, -2.0, 0.64}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 - 0.21).margin(1e-12));
  hit = w.cast({3.0, 2.0, 0.64}, {0.0, -1.0, 0.0});  // from the front: the panel's face
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 + 0.17).margin(1e-12));
  CHECK_FALSE(w.cast({3.0, -2.0, 0.86}, {0.0, 1.0, 0.0}, 3.9));  // over the backrest (0.84)
  // Between the seat and the panel (0.44..0.52) only the uprights, 6 cm wide at x = 3 -+ 0.68.
  CHECK_FALSE(w.cast({3.0, -2.0, 0.48}, {0.0, 1.0, 0.0}, 2.5));
  hit = w.cast({2.32, -2.0, 0.48}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 - 0.21).margin(1e-12));
  // From above: the seat's top and the backrest's; the map's surface heights agree.
  hit = w.cast({3.0, 0.0, 2.0}, {0.0, 0.0, -1.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 - 0.44).margin(1e-12));
  CHECK(hit->normal.z() == Approx(1.0));
  CHECK(w.surface_height_m(3.0, 0.0) == Approx(0.44));
  CHECK(w.surface_height_m(3.0, -0.19) == Approx(0.84));
  CHECK(w.surface_height_m(3.0, 0.3) == Approx(0.0).margin(1e-12));
  // The second bench: no backrest, its own sizes and surface.
  CHECK_FALSE(w.cast({3.0, 2.0, 0.64}, {0.0, 1.0, 0.0}, 3.9));
  hit = w.cast({3.0, 2.0, 0.45}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->obstacle == 1);
  CHECK(hit->range_m == Approx(2.0 - 0.225).margin(1e-12));
  CHECK(hit->surface == Surface::painted);
  CHECK(w.surface_height_m(3.85, 4.0) == Approx(0.46));
}

TEST_CASE("a yawed bench turns with its yaw", "[world][objects][cast]") {
  // Along world y at (0, 3): its ends at y = 3 -+ 0.8, its legs' rows at x = -+0.17.
  const World w = world_with(R"(
obstacles:
  - {shape: bench, material: sand, center_m: [0, 3], yaw_rad: 1.5707963267948966}
)");
  auto hit = w.cast({0.0, 0.0, 0.43}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0 - 0.8).margin(1e-9));
  CHECK(hit->normal.y() == Approx(-1.0));
  CHECK_FALSE(w.cast({0.0, 0.0, 0.2}, {0.0, 1.0, 0.0}, 6.0));  // under the seat, between the rows
  hit = w.cast({0.17, 0.0, 0.2}, {0.0, 1.0, 0.0});             // into the near leg
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.0 - 0.68 - 0.03).margin(1e-9));
}

TEST_CASE("a fence: posts every post_spacing_m or less, rails between, gaps below and between",
          "[world][objects][cast]") {
  // 6 m along x = 4: four posts at y = -3, -1, 1, 3 (10 cm square), two rails 3 cm thick,
  // 10 cm tall, centred at 1.14 m and 0.3 m.
  const World w = world_with(R"(
obstacles:
  - {shape: fence, material: sand, from_m: [4, -3], to_m: [4, 3]}
)");
  CHECK(w.scene().obstacles[0].object_class == ObjectClass::wall);
  CHECK_FALSE(w.cast({0.0, 0.0, 0.1}, {1.0, 0.0, 0.0}, 8.0));  // under the lower rail
  CHECK_FALSE(w.cast({0.0, 0.0, 0.7}, {1.0, 0.0, 0.0}, 8.0));  // between the rails
  auto hit = w.cast({0.0, 1.0, 0.1}, {1.0, 0.0, 0.0});         // a post
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(4.0 - 0.05).margin(1e-12));
  CHECK(hit->surface == Surface::wood);
  hit = w.cast({0.0, 0.0, 1.14}, {1.0, 0.0, 0.0});  // the top rail
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(4.0 - 0.015).margin(1e-12));
  hit = w.cast({0.0, 0.0, 0.3}, {1.0, 0.0, 0.0});  // the lower rail
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(4.0 - 0.015).margin(1e-12));
  CHECK_FALSE(w.cast({0.0, 3.2, 1.0}, {1.0, 0.0, 0.0}, 8.0));  // past the end post
  hit = w.cast({0.0, 3.04, 1.0}, {1.0, 0.0, 0.0});             // the end post's far half
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(3.95).margin(1e-12));
  // Along the fence's line, low: the first post's end face.
  hit = w.cast({4.0, -5.0, 0.1}, {0.0, 1.0, 0.0});
  REQUIRE(hit);
  CHECK(hit->range_m == Approx(2.0 - 0.05).margin(1e-12));
  CHECK(w.surface_height_m(4.0, -1.0) == Approx(1.2));
  CHECK(w.surface_height_m(4.0, 0.0) == Approx(1.19));  // the top rail's top
  CHECK(w.surface_height_m(4.1, 0.0) == Approx(0.0).margin(1e-12));
}

TEST_CASE("every return carries its object's class: a post is post, the ground unknown, a bush bush",
          "[world][objects][truth]") {
  const World w = world_with(R"(
obstacles:
  - {shape: post, material: metal, surface: painted, center_m: [2, 0], radius_m: 0.1, height_m: 1.0}
  - {shape: box, material: concrete, center_m: [2, 1.5], size_m: [0.4, 0.4, 1.0], object_class: rock}
  - {shape: bench, material: sand, center_m: [0, -2.5]}
vegetation:
  - {kind: bush, shape: cylinder, center_m: [2, -1.2], radius_m: 0.4, height_m: 1.0, density_per_m: 6}
  - {kind: grass, center_m: [-0.5, 2.2], size_m: [2, 1], height_m: 0.6, density_per_m: 6}
)");
  const ScanGeometry geometry;
  std::vector<SimReturn> steps(geometry.step_count());
  std::array<int, footing::kObjectClassCount> per_class{};
  int ground = 0;
  int soft_grass = 0;
  for (const float tilt : {0.0F, 0.05F, 0.3F}) {
    REQUIRE(w.scan(0, tilt, steps, geometry));
    for (const SimReturn& r : steps) {
      ++per_class[static_cast<std::size_t>(r.object_class)];
      switch (r.kind) {
        case ReturnKind::hard:
          REQUIRE(r.object >= 0);
          CHECK(r.object_class == w.scene().obstacles[static_cast<std::size_t>(r.object)].object_class);
          break;
        case ReturnKind::soft:
          REQUIRE(r.object >= 0);
          CHECK(r.object_class == w.scene().vegetation[static_cast<std::size_t>(r.object)].object_class);
          soft_grass += r.object == 1 ? 1 : 0;
          break;
        case ReturnKind::ground:
          ++ground;
          CHECK(r.object_class == ObjectClass::unknown);
          break;
        case ReturnKind::none: CHECK(r.object_class == ObjectClass::unknown); break;
      }
    }
  }
  CHECK(per_class[static_cast<std::size_t>(ObjectClass::post)] > 5);
  CHECK(per_class[static_cast<std::size_t>(ObjectClass::rock)] > 5);   // the box, by its key
  CHECK(per_class[static_cast<std::size_t>(ObjectClass::bench)] > 5);  // its legs, to the right
  CHECK(per_class[static_cast<std::size_t>(ObjectClass::bush)] > 5);
  CHECK(ground > 100);
  CHECK(soft_grass > 5);  // returns from the grass, whose class is unknown
  // The laser's forward step at tilt 0 (step 540, horizontal at 0.38 m) hits the post.
  REQUIRE(w.scan(0, 0.0F, steps, geometry));
  CHECK(steps[540].kind == ReturnKind::hard);
  CHECK(steps[540].object_class == ObjectClass::post);
}

TEST_CASE("issue 19's scenarios: long walks past several of every class, each returned by the laser",
          "[world][objects][scene]") {
  for (auto name : kObjectScenarios) {
    INFO(name);
    auto s = load_scenario(std::string(name));
    if (!s) FAIL(s.error().message);
    CHECK(s->name == name);
    CHECK(validate_scene(*s));
    CHECK(s->robot.speed_mps > 0.0);
    std::array<int, footing::kObjectClassCount> instances{};
    for (const Obstacle& o : s->obstacles) ++instances[static_cast<std::size_t>(o.object_class)];
    for (const Vegetation& v : s->vegetation) ++instances[static_cast<std::size_t>(v.object_class)];
    for (const ObjectClass c : footing::kObjectClasses) {
      INFO(footing::to_string(c));
      CHECK(instances[static_cast<std::size_t>(c)] >= 3);
    }
    const World w(std::move(*s));
    // Every 16th scan of the 52 m route (87 s at 0.6 m/s).
    const ScanGeometry geometry;
    std::vector<SimReturn> steps(geometry.step_count());
    std::array<int, footing::kObjectClassCount> returns{};
    for (int k = 0; k < 87 * 40; k += 16) {
      const footing::Nanoseconds t = k * geometry.scan_period_ns;
      REQUIRE(w.scan(t, static_cast<float>(w.tilt_at_rad(t)), steps, geometry));
      for (const SimReturn& r : steps) ++returns[static_cast<std::size_t>(r.object_class)];
    }
    for (const ObjectClass c : footing::kObjectClasses) {
      INFO(footing::to_string(c));
      CHECK(returns[static_cast<std::size_t>(c)] > 20);
    }
  }
}
