// Issue 14's scene keys: relief polygons and rock obstacles, read and refused like the rest.
#include <catch2/catch.hpp>

#include <string>

#include "footing/sim/world/scene.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;

namespace {

std::string error_of(const std::string& yaml) {
  const auto s = parse_scene(yaml, "kerb.yaml");
  REQUIRE_FALSE(s.has_value());
  return s.error().message;
}

}  // namespace

TEST_CASE("relief and rocks are read with their kinds and values", "[world][scene][geometry]") {
  const Scene s = test::parse_or_die(test::flat_yaml(R"(
relief:
  - {kind: raised, height_m: 0.12, material: concrete, polygon: [[0, -1], [5, -1], [5, 1], [0, 1]]}
  - {kind: lowered, depth_m: 0.1, polygon: [[5, -1], [9, -1], [9, 1], [5, 1]]}
  - {kind: ramp, from_m: [9, 0], to_m: [12, 0], from_height_m: -0.1, to_height_m: 0.05,
     polygon: [[9, -1], [12, -1], [12, 1], [9, 1]]}
  - {kind: ditch, depth_m: 0.3, polygon: [[13, -5], [13.6, -5], [13.6, 5], [13, 5]]}
  - {kind: hole, depth_m: 0.25, material: sand, polygon: [[2, 2], [2.5, 2], [2.5, 2.5]]}
obstacles:
  - {shape: rock, material: metal, center_m: [3, -2], size_m: [0.4, 0.3, 0.15], yaw_rad: 0.5}
)"));
  REQUIRE(s.relief.size() == 5);
  CHECK(s.relief[0].kind == ReliefKind::raised);
  CHECK(s.relief[0].height_m == 0.12);
  CHECK(s.relief[0].material == TerrainClass::concrete);
  CHECK(s.relief[1].kind == ReliefKind::lowered);
  CHECK(s.relief[1].depth_m == 0.1);
  CHECK(s.relief[1].material == TerrainClass::unknown);  // the patches show through
  CHECK(s.relief[2].kind == ReliefKind::ramp);
  CHECK(s.relief[2].to_m.x == 12.0);
  CHECK(s.relief[2].from_height_m == -0.1);
  CHECK(s.relief[3].kind == ReliefKind::ditch);
  CHECK(s.relief[4].kind == ReliefKind::hole);
  CHECK(s.relief[4].polygon.size() == 3);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacles[0].shape == ObstacleShape::rock);
  CHECK(s.obstacles[0].size_m.z == 0.15);
  CHECK(validate_scene(s));
}

TEST_CASE("bad relief is refused with the file, line and column", "[world][scene][geometry][input]") {
  CHECK(error_of("relief:\n  - {kind: raised, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "kerb.yaml:2:5: relief[0].height_m: required key is missing");
  CHECK(
      error_of("relief:\n  - {kind: bump, height_m: 0.1, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
      "kerb.yaml:2:12: relief[0].kind: expected one of raised | lowered | ramp | ditch | hole, got \"bump\"");
  CHECK(error_of("relief:\n  - {height_m: 0.1, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "kerb.yaml:2:5: relief[0].kind: required key is missing");
  CHECK(error_of("relief:\n  - {kind: hole, depth_m: 0, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "kerb.yaml:2:27: relief[0].depth_m: 0 is out of range (0, 5]");
  CHECK(error_of("relief:\n  - {kind: raised, height_m: 40, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "kerb.yaml:2:30: relief[0].height_m: 40 is out of range (0, 5]");
  // The polygon checks of patches and shade: at least 3 points, simple, inside the world.
  CHECK(error_of("relief:\n  - {kind: raised, height_m: 0.1, polygon: [[0, 0], [1, 1]]}\n") ==
        "kerb.yaml:2:44: relief[0].polygon: needs at least 3 points, got 2");
  CHECK(error_of("relief:\n  - {kind: ditch, depth_m: 0.3, polygon: [[0, 0], [1, 1], [1, 0], [0, 1]]}\n") ==
        "kerb.yaml:2:42: relief[0].polygon: intersects itself (edges 0 and 2)");
  CHECK(error_of("relief:\n  - {kind: raised, height_m: 0.1, polygon: [[0, 0], [1e6, 0], [1, 1]]}\n")
            .starts_with("kerb.yaml:2:"));
  // A ramp's own checks.
  CHECK(
      error_of("relief:\n  - {kind: ramp, from_m: [1, 1], to_m: [1, 1], from_height_m: 0, to_height_m: 0.1,\n"
               "     polygon: [[0, 0], [2, 0], [2, 2]]}\n") ==
      "kerb.yaml:2:40: relief[0].to_m: must be at least 0.01 m from from_m, got 0");
  CHECK(error_of(
            "relief:\n  - {kind: ramp, from_m: [0, 0], to_m: [0.1, 0], from_height_m: 0, to_height_m: 0.5,\n"
            "     polygon: [[0, 0], [0.1, 0], [0.1, 1]]}\n")
            .starts_with("kerb.yaml:2:40: relief[0].to_m: the ramp rises 0.5 m over 0.1 m, steeper than 1"));
  CHECK(error_of("relief:\n  - {kind: ramp, from_m: [0, 0], to_m: [1, 0], from_height_m: 0}\n") ==
        "kerb.yaml:2:5: relief[0].polygon: required key is missing\n"
        "kerb.yaml:2:5: relief[0].to_height_m: required key is missing");
  CHECK(
      error_of("obstacles:\n  - {shape: rock, material: sand, center_m: [0, 0], size_m: [0.3, 0.3, 0]}\n") ==
      "kerb.yaml:2:72: obstacles[0].size_m[2]: 0 is out of range (0, 100]");
}

TEST_CASE("validate_scene checks relief built in memory", "[world][scene][geometry][input]") {
  Scene s = test::parse_or_die(test::flat_yaml());
  Relief r;
  r.kind = ReliefKind::raised;
  r.polygon = {{0, 0}, {1, 0}, {1, 1}};
  s.relief.push_back(r);
  auto v = validate_scene(s);
  REQUIRE_FALSE(v);
  CHECK(v.error().message == "relief[0].height_m: must be in (0, 5], got 0");
  s.relief[0].height_m = 0.1;
  CHECK(validate_scene(s));
  s.relief[0].polygon = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  v = validate_scene(s);
  REQUIRE_FALSE(v);
  CHECK(v.error().message == "relief[0].polygon: intersects itself (edges 0 and 2)");
  s.relief.assign(kMaxRelief + 1,
                  Relief{ReliefKind::hole, {{0, 0}, {1, 0}, {1, 1}}, TerrainClass::unknown, 0.0, 0.1});
  v = validate_scene(s);
  REQUIRE_FALSE(v);
  CHECK(v.error().message == "relief: at most 256 relief polygons");
}
