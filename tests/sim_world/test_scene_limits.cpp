// Issue 18: scenes the loader accepted although nothing sensible could come of them:
// self-intersecting or 2-point polygons, 1e300-sized boxes, a 100,000-point polygon
// (more than a minute), tilt.period_s: 1e-300, and YAML that is not one document.
// Every case is refused with the file and the key path (or line:column), quickly.
// Built in every hosted build, so the asan preset runs it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "footing/sim/world/scene.hpp"

using namespace footing::sim::world;

namespace {

std::string error_of(const std::string& yaml) {
  const auto s = parse_scene(yaml);
  REQUIRE_FALSE(s.has_value());
  return s.error().message;
}

std::string patch(const std::string& polygon) {
  return "patches:\n  - {material: grass, polygon: " + polygon + "}\n";
}

std::string polygon_of(std::size_t n) {  // a regular n-gon, radius 10 m
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * static_cast<double>(i) / static_cast<double>(n);
    s += (i ? ", [" : "[") + std::to_string(10.0 * std::cos(a)) + ", " + std::to_string(10.0 * std::sin(a)) +
         "]";
  }
  return s + "]";
}

}  // namespace

TEST_CASE("scene polygons must be simple, small and inside the world", "[world][input]") {
  CHECK(error_of(patch("[[0, 0], [1, 1]]")) ==
        "<scene>:2:32: patches[0].polygon: needs at least 3 points, got 2");
  // A bow tie: edges 0 and 2 cross.
  CHECK(error_of(patch("[[0, 0], [1, 1], [1, 0], [0, 1]]")) ==
        "<scene>:2:32: patches[0].polygon: intersects itself (edges 0 and 2)");
  // A figure eight through a shared corner, and an edge folding back onto the one before.
  CHECK(error_of(patch("[[0, 0], [1, 1], [2, 0], [2, 2], [1, 1], [0, 2]]"))
            .starts_with("<scene>:2:32: patches[0].polygon: intersects"));
  CHECK(error_of(patch("[[0, 0], [2, 0], [1, 0], [1, 1]]"))
            .starts_with("<scene>:2:32: patches[0].polygon: intersects itself"));
  CHECK(error_of(patch("[[0, 0], [1, 0], [1, 0], [1, 1]]")) ==
        "<scene>:2:49: patches[0].polygon[2]: repeats the point before it");
  CHECK(error_of(patch("[[0, 0], [1, 1], [2, 2]]"))
            .starts_with("<scene>:2:32: patches[0].polygon: intersects itself"));
  CHECK(error_of(patch("[[0, 0], [1e300, 0], [0, 1]]"))
            .starts_with("<scene>:2:42: patches[0].polygon[1][0]: 1e+300 is out of range [-1000, 1000]"));
  CHECK(error_of("lighting:\n  shade:\n    - {polygon: [[0, 0], [1, 1], [1, 0], [0, 1]]}\n")
            .starts_with("<scene>:3:17: lighting.shade[0].polygon: intersects itself"));
  // 1000 points are fine; 1001 are refused by count, before the O(n^2) check.
  CHECK(parse_scene(patch(polygon_of(1000))).has_value());
  CHECK(error_of(patch(polygon_of(1001))) ==
        "<scene>:2:32: patches[0].polygon: has 1001 points, at most 1000");
}

TEST_CASE("a 100,000-point polygon is refused at once, not after a minute", "[world][input]") {
  // As text, even written as tightly as YAML allows, it is over the scene file cap.
  std::string tight = "patches:\n  - {material: grass, polygon: [";
  for (int i = 0; i < 100'000; ++i) tight += "[0,0],";
  tight += "[1,1]]}\n";
  const auto r = parse_scene(tight);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == footing::Error::capacity_exceeded);
  CHECK(r.error().message.starts_with("<scene>: larger than the limit of 524288 bytes"));
  // Built in memory (past the YAML reader): refused by count before the O(n^2) check.
  Scene s;
  s.patches.push_back({footing::TerrainClass::sand, std::vector<Vec2>(100'000, Vec2{1.0, 2.0})});
  const auto v = validate_scene(s);
  REQUIRE_FALSE(v.has_value());
  CHECK(v.error().message == "patches[0].polygon: has 100000 points, at most 1000");
  // 21 polygons of 1000 points each are fine one by one, not together.
  Scene many;
  for (int i = 0; i < 21; ++i) many.patches.push_back({footing::TerrainClass::sand, std::vector<Vec2>(1000)});
  const auto m = validate_scene(many);
  REQUIRE_FALSE(m.has_value());
  CHECK(m.error().message == "patches: all polygons together have 21000 points, at most 20000");
}

TEST_CASE("scene obstacles and positions are bounded", "[world][input]") {
  CHECK(error_of("obstacles:\n  - {material: metal, center_m: [0, 0], size_m: [1e300, 1, 1]}\n") ==
        "<scene>:2:50: obstacles[0].size_m[0]: 1e+300 is out of range (0, 100]");
  CHECK(error_of("obstacles:\n  - {material: metal, center_m: [1e300, 0]}\n")
            .starts_with("<scene>:2:34: obstacles[0].center_m[0]: 1e+300 is out of range [-1000, 1000]"));
  CHECK(error_of("obstacles:\n  - {shape: cylinder, material: metal, center_m: [0, 0], height_m: 1e9}\n") ==
        "<scene>:2:68: obstacles[0].height_m: 1e+09 is out of range (0, 100]");
  CHECK(error_of("robot: {start_m: [5000, 0]}\n") ==
        "<scene>:1:19: robot.start_m[0]: 5000 is out of range [-1000, 1000]");
  CHECK(error_of("sensor: {laser_offset_m: [0, 1e300, 0]}\n")
            .starts_with("<scene>:1:30: sensor.laser_offset_m[1]: 1e+300 is out of range [-10, 10]"));
  CHECK(error_of("ground: {base_height_m: 1e300}\n") ==
        "<scene>:1:25: ground.base_height_m: 1e+300 is out of range [-1000, 1000]");
  CHECK(error_of("sensor:\n  camera: {fx: 1e308}\n") ==
        "<scene>:2:16: sensor.camera.fx: 1e+308 is out of range [32, 32000]");
  CHECK(error_of("lighting: {cloud_period_s: 1e-300}\n") ==
        "<scene>:1:28: lighting.cloud_period_s: must be 0 (no clouds) or in [0.1, 3600], got 1e-300");
}

TEST_CASE("tilt.period_s is a servo's period, not 1e-300", "[world][input]") {
  CHECK(error_of("tilt: {period_s: 1e-300}\n") ==
        "<scene>:1:18: tilt.period_s: 1e-300 is out of range [0.2, 60]");
  CHECK(error_of("tilt: {period_s: 1e300}\n") ==
        "<scene>:1:18: tilt.period_s: 1e+300 is out of range [0.2, 60]");
  CHECK(parse_scene("tilt: {period_s: 0.2}\n").has_value());
  CHECK(parse_scene("tilt: {period_s: 60}\n").has_value());
}

TEST_CASE("scene names are UTF-8 text without control characters", "[world][input]") {
  CHECK(error_of("name: \"caf\xC3\"\n").starts_with("<scene>:1:11: YAML syntax error: not UTF-8"));
  CHECK(error_of("name: \"a\\x01b\"\n") == "<scene>:1:7: name: must not contain control characters");
  CHECK(error_of("name: \"\"\n") == "<scene>:1:7: name: length 0 is out of range [1, 128]");
  CHECK(parse_scene("name: \"caf\xC3\xA9\"\n")->name == "caf\xC3\xA9");
}

TEST_CASE("a scene file is one complete YAML document", "[world][input]") {
  CHECK(error_of("name: a\n---\nname: b\n")
            .starts_with("<scene>:2:1: YAML syntax error: a second YAML document"));
  CHECK(error_of("name: a\n---\n[unclosed\n").starts_with("<scene>:4:1: YAML syntax error: "));
  CHECK(error_of("name: a\n--- ]]]\n").starts_with("<scene>:2:5: YAML syntax error: "));
  CHECK(error_of("seed: 3\nname: \"never closed\n").find("unterminated quoted string") != std::string::npos);
  CHECK(error_of("seed: 3\nname: 'never closed\n\n")
            .starts_with("<scene>:2:7: YAML syntax error: unterminated"));
  // Quotes that close are fine, escapes included.
  CHECK(parse_scene("name: \"a \\\" b\"\n")->name == "a \" b");
  CHECK(parse_scene("name: 'it''s'\n")->name == "it's");
}

TEST_CASE("scene files are capped in size before they are read", "[world][input]") {
  const auto path =
      std::filesystem::temp_directory_path() / ("footing-big-scene-" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream f(path, std::ios::binary);
    f << "patches:\n";
    const std::string item = "  - {material: sand, polygon: [[0, 0], [1, 0], [1, 1]]}\n";
    for (std::size_t n = 0; n < (1U << 20) / item.size(); ++n) f << item;
  }
  const auto s = load_scene_file(path.string());
  std::filesystem::remove(path);
  REQUIRE_FALSE(s.has_value());
  CHECK(s.error().code == footing::Error::capacity_exceeded);
  CHECK(s.error().message.starts_with(path.string() + ": larger than the limit of 524288 bytes"));
}

TEST_CASE("object classes are names of footing::ObjectClass; benches and fences have bounded sizes",
          "[world][input][objects]") {
  CHECK(error_of("obstacles:\n  - {shape: post, material: metal, center_m: [0, 0], object_class: lamp}\n") ==
        "<scene>:2:68: obstacles[0].object_class: expected one of unknown | post | trunk | bush | bench | "
        "wall | "
        "rock, got \"lamp\"");
  CHECK(
      error_of("vegetation:\n  - {kind: bush, center_m: [0, 0], height_m: 1, density_per_m: 3, object_class: "
               "Bush}\n") ==
      "<scene>:2:81: vegetation[0].object_class: expected one of unknown | post | trunk | bush | bench | "
      "wall | "
      "rock, got \"Bush\"");
  const std::string bench = "obstacles:\n  - {shape: bench, material: sand, center_m: [0, 0], ";
  CHECK(error_of(bench + "length_m: 10}\n") ==
        "<scene>:2:64: obstacles[0].length_m: 10 is out of range [0.5, 5]");
  CHECK(error_of(bench + "depth_m: 0.05}\n") ==
        "<scene>:2:63: obstacles[0].depth_m: 0.05 is out of range [0.2, 1]");
  CHECK(error_of(bench + "seat_height_m: 1e300}\n") ==
        "<scene>:2:69: obstacles[0].seat_height_m: 1e+300 is out of range [0.2, 1]");
  CHECK(error_of(bench + "backrest: 3}\n") ==
        "<scene>:2:64: obstacles[0].backrest: expected true or false, got \"3\"");
  // Another shape's bench keys are read but not bounded (as the other shapes' keys).
  CHECK(parse_scene("obstacles:\n  - {shape: post, material: sand, center_m: [0, 0], length_m: 10}\n"));
  const std::string fence = "obstacles:\n  - {shape: fence, material: sand, from_m: [0, 0], to_m: [4, 0], ";
  CHECK(error_of(fence + "rails: 7}\n") == "<scene>:2:73: obstacles[0].rails: 7 is out of range [0, 6]");
  CHECK(error_of(fence + "post_spacing_m: 0.1}\n") ==
        "<scene>:2:82: obstacles[0].post_spacing_m: 0.1 is out of range [0.3, 5]");
  CHECK(error_of(fence + "height_m: 10}\n") ==
        "<scene>:2:76: obstacles[0].height_m: 10 is out of range [0.3, 3]");
  CHECK(error_of("obstacles:\n  - {shape: fence, material: sand, from_m: [0, 0], to_m: [0, 0]}\n") ==
        "<scene>:2:58: obstacles[0].to_m: must differ from from_m");
  // Built in memory: validate_scene says the same.
  Scene s;
  Obstacle& o = s.obstacles.emplace_back();
  o.shape = ObstacleShape::bench;
  o.length_m = 0.1;
  auto v = validate_scene(s);
  REQUIRE_FALSE(v.has_value());
  CHECK(v.error().message == "obstacles[0].length_m: must be in [0.5, 5]");
  o.length_m = 1.6;
  o.object_class = static_cast<footing::ObjectClass>(9);
  v = validate_scene(s);
  REQUIRE_FALSE(v.has_value());
  CHECK(v.error().message == "obstacles[0].object_class: must be an object class");
  o.object_class = footing::ObjectClass::bench;
  CHECK(validate_scene(s));
  o.shape = ObstacleShape::fence;
  o.to_m = {3.0, 0.0};
  o.height_m = 1.2;
  o.rails = 9;
  v = validate_scene(s);
  REQUIRE_FALSE(v.has_value());
  CHECK(v.error().message == "obstacles[0].rails: must be in [0, 6]");
}
