#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "footing/sim/world/scene.hpp"
#include "world_fixtures.hpp"

using namespace footing::sim::world;
using footing::TerrainClass;

namespace {

std::string error_of(const std::string& yaml) {
  const auto s = parse_scene(yaml);
  REQUIRE_FALSE(s.has_value());
  return s.error().message;
}

constexpr const char* kPatches = R"(
patches:
  - {material: grass, polygon: [[0, 0], [1, 0], [1, 1]]}
  - {material: sand, polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]}
)";

// (std::string(kPatches) + "..." trips g++ 12's -Warray-bounds false positive.)
std::string patches_plus(const char* tail) {
  std::string s(kPatches);
  s.append(tail);
  return s;
}

}  // namespace

TEST_CASE("scene errors name the key path", "[world][scene]") {
  CHECK(error_of(patches_plus("  - {material: metal, polygon: [[0, 0], [1, 1]]}\n")) ==
        "<scene>:5:32: patches[2].polygon: needs at least 3 points, got 2");
  CHECK(error_of("patches:\n  - {material: lava, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "<scene>:2:16: patches[0].material: expected one of grass | sand | concrete | metal, got \"lava\"");
  CHECK(error_of("patches:\n  - {polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "<scene>:2:5: patches[0].material: required key is missing");
  CHECK(error_of("patches:\n  - {material: sand, polygon: [[0, 0], [1, 0, 3], [1, 1]]}\n") ==
        "<scene>:2:40: patches[0].polygon[1]: expected a list of 2 numbers, got 3 items");
  CHECK(error_of("robot: {sped_mps: 0.75}\n") ==
        "<scene>:1:9: robot.sped_mps: unknown key (did you mean speed_mps?)");
  CHECK(error_of("tilt: {period_s: fast}\n") ==
        "<scene>:1:18: tilt.period_s: expected a number, got \"fast\"");
  CHECK(error_of("tilt: {period_s: -1}\n") == "<scene>:1:18: tilt.period_s: -1 is out of range [0.2, 60]");
  CHECK(error_of("tilt: {min_rad: 0.5, max_rad: 0.2}\n") ==
        "<scene>:1:31: tilt.max_rad: 0.2 is out of range [0.5, 1.5708]");
  CHECK(error_of("ground:\n  waves:\n    - {amplitude_m: 0.01, wavelength_m: 0}\n")
            .starts_with("<scene>:3:41: ground.waves[0].wavelength_m: 0 is out of range [0.05, 1000]"));
  CHECK(error_of("obstacles:\n  - {shape: cone, material: metal, center_m: [0, 0]}\n") ==
        "<scene>:2:13: obstacles[0].shape: expected one of box | cylinder | rock | post | wall | trunk | bench | fence, got \"cone\"");
  CHECK(error_of("obstacles:\n  - {shape: cylinder, material: metal, center_m: [0, 0], radius_m: 0}\n") ==
        "<scene>:2:68: obstacles[0].radius_m: 0 is out of range (0, 100]");
  CHECK(error_of("lighting:\n  shade:\n    - {polygon: [[0, 0], [1, 0], [1, 1]], strength: 2}\n")
            .starts_with("<scene>:3:53: lighting.shade[0].strength: 2 is out of range [0, 1]"));
  CHECK(
      error_of("laser:\n  materials:\n    metal: {noise: cauchy}\n") ==
      "<scene>:3:20: laser.materials.metal.noise: expected one of normal | lognormal | gamma | weibull, got "
      "\"cauchy\"");
  CHECK(error_of("sensor:\n  camera: {distortion: {model: fisheye}}\n") ==
        "<scene>:2:32: sensor.camera.distortion.model: expected one of plumb_bob, got \"fisheye\"");
  CHECK(error_of("seed: -3\n") == "<scene>:1:7: seed: expected a non-negative integer, got \"-3\"");
  CHECK(error_of("nonsense: 1\n") == "<scene>:1:1: nonsense: unknown key");
  CHECK(error_of("tilt: {period_s: 1}\ntilt: {period_s: 2}\n") == "<scene>:2:1: tilt: duplicate key");
}

TEST_CASE("YAML syntax errors give the line and column", "[world][scene]") {
  const auto msg = error_of("name: x\npatches: [\n");
  CHECK(msg == "<scene>:3:1: YAML syntax error: end of sequence flow not found");
  CHECK(error_of("") == "<scene>: empty document");
}

TEST_CASE("a scene parses with its values and defaults", "[world][scene]") {
  const Scene s = test::parse_or_die(patches_plus(R"(
seed: 42
ground: {default_material: grass, slope: [0.01, -0.02]}
robot: {speed_mps: 0.75, bobbing: {amplitude_m: 0.01, frequency_hz: 2}}
laser:
  materials:
    sand: {intensity_at_1m: 1234, noise: gamma, noise_cv: 0.3}
)"));
  CHECK(s.seed == 42);
  CHECK(s.ground.default_material == TerrainClass::grass);
  CHECK(s.ground.slope.y == Approx(-0.02));
  REQUIRE(s.patches.size() == 2);
  CHECK(s.patches[1].material == TerrainClass::sand);
  CHECK(s.patches[1].polygon[2].x == Approx(2.0));
  CHECK(s.robot.speed_mps == Approx(0.75));
  CHECK(s.robot.bobbing.frequency_hz == Approx(2.0));
  CHECK(s.sensor.tilt_axis_m.z == Approx(0.38));  // default: the paper's 38 cm
  CHECK(s.sensor.camera.width_px == 640);
  CHECK(s.laser.of(TerrainClass::sand).intensity_at_1m == Approx(1234.0));
  CHECK(s.laser.of(TerrainClass::sand).noise == NoiseFamily::gamma);
  CHECK(s.laser.of(TerrainClass::grass).noise == NoiseFamily::gamma);  // default kept
  CHECK(s.laser.of(TerrainClass::metal).noise == NoiseFamily::weibull);
}

TEST_CASE("the five built-in scenarios load", "[world][scene]") {
  for (auto name : kBuiltinScenarios) {
    INFO(name);
    const auto s = load_scenario(std::string(name));
    if (!s) FAIL(s.error().message);
    CHECK(s->name == name);
    CHECK(s->sensor.camera.width_px == 640);
    CHECK(s->sensor.camera.height_px == 480);
    CHECK(s->sensor.tilt_axis_m.z == Approx(0.38));
    const bool standing = name.starts_with("sidewalk");
    CHECK((s->robot.speed_mps == 0.0) == standing);
    if (!standing) {
      CHECK(s->robot.speed_mps == Approx(0.75));
      CHECK(s->robot.bobbing.amplitude_m > 0.0);
    }
  }
  const auto missing = load_scenario("sidewalk9");
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().message.starts_with("no built-in scenario 'sidewalk9'"));
  const auto no_file = load_scenario("/nonexistent/scene.yaml");
  REQUIRE_FALSE(no_file.has_value());
  CHECK(no_file.error().message == "/nonexistent/scene.yaml: cannot open: No such file or directory");
}

TEST_CASE("a scene file's error names the file, line, column and key", "[world][scene]") {
  const auto path = std::filesystem::temp_directory_path() /
                    ("footing-scene-error-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "name: park\ntilt:\n  min_rad: 0.2\n  period_s: 0.01\n";
  const auto s = load_scene_file(path.string());
  std::filesystem::remove(path);
  REQUIRE_FALSE(s.has_value());
  CHECK(s.error().code == footing::Error::invalid_argument);
  REQUIRE(s.error().errors.size() == 1);
  const auto& e = s.error().errors[0];
  CHECK(e.file == path.string());
  CHECK(e.line == 4);
  CHECK(e.column == 13);
  CHECK(e.path == "tilt.period_s");
  CHECK(e.message == "0.01 is out of range [0.2, 60]");
  CHECK(s.error().message == path.string() + ":4:13: tilt.period_s: 0.01 is out of range [0.2, 60]");
}

TEST_CASE("every error of a scene is reported at once, in file order", "[world][scene]") {
  const auto s = parse_scene(
      "robot: {speed_mps: 9}\n"
      "tilt: {period_s: 0, profile: square}\n"
      "patches:\n"
      "  - {material: lava, polygon: [[0, 0], [1, 1]]}\n"
      "  - {material: sand, polygon: [[0, 0], [1, 0], [1, 1]], colour: red}\n",
      "park.yaml");
  REQUIRE_FALSE(s.has_value());
  const auto& errors = s.error().errors;
  REQUIRE(errors.size() == 6);
  CHECK(s.error().message ==
        "park.yaml:1:20: robot.speed_mps: 9 is out of range [0, 5]\n"
        "park.yaml:2:18: tilt.period_s: 0 is out of range [0.2, 60]\n"
        "park.yaml:2:30: tilt.profile: expected one of triangle | sine, got \"square\"\n"
        "park.yaml:4:16: patches[0].material: expected one of grass | sand | concrete | metal, got \"lava\"\n"
        "park.yaml:4:31: patches[0].polygon: needs at least 3 points, got 2\n"
        "park.yaml:5:57: patches[1].colour: unknown key");
  for (const auto& e : errors) CHECK(e.file == "park.yaml");
}

TEST_CASE("a built-in scenario is read by the same schema", "[world][scene]") {
  // Built-in scenarios load (above); one with a typo would say where, by its name.
  const auto s = parse_scene("tilt: {perod_s: 2}\n", "built-in scenario outdoor9");
  REQUIRE_FALSE(s.has_value());
  CHECK(s.error().message ==
        "built-in scenario outdoor9:1:8: tilt.perod_s: unknown key (did you mean period_s?)");
}
