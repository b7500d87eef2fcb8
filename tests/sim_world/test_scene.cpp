#include <catch2/catch.hpp>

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

}  // namespace

TEST_CASE("scene errors name the key path", "[world][scene]") {
  CHECK(error_of(std::string(kPatches) + "  - {material: metal, polygon: [[0, 0], [1, 1]]}\n") ==
        "patches[2].polygon: needs at least 3 points, got 2");
  CHECK(error_of("patches:\n  - {material: lava, polygon: [[0, 0], [1, 0], [1, 1]]}\n") ==
        "patches[0].material: unknown material 'lava' (expected grass, sand, concrete or metal)");
  CHECK(error_of("patches:\n  - {polygon: [[0, 0], [1, 0], [1, 1]]}\n") == "patches[0].material: is required");
  CHECK(error_of("patches:\n  - {material: sand, polygon: [[0, 0], [1, 0, 3], [1, 1]]}\n") ==
        "patches[0].polygon[1]: must be a list of 2 numbers");
  CHECK(error_of("robot: {sped_mps: 0.75}\n").starts_with("robot.sped_mps: unknown key"));
  CHECK(error_of("tilt: {period_s: fast}\n") == "tilt.period_s: must be a number");
  CHECK(error_of("tilt: {period_s: -1}\n") == "tilt.period_s: must be in [0.2, 60]");
  CHECK(error_of("tilt: {min_rad: 0.5, max_rad: 0.2}\n").starts_with("tilt.max_rad: must be in"));
  CHECK(error_of("ground:\n  waves:\n    - {amplitude_m: 0.01, wavelength_m: 0}\n")
            .starts_with("ground.waves[0].wavelength_m: must be in"));
  CHECK(error_of("obstacles:\n  - {shape: cone, material: metal, center_m: [0, 0]}\n") ==
        "obstacles[0].shape: unknown shape 'cone' (expected box or cylinder)");
  CHECK(error_of("obstacles:\n  - {shape: cylinder, material: metal, center_m: [0, 0], radius_m: 0}\n") ==
        "obstacles[0].radius_m: must be > 0 and <= 100");
  CHECK(error_of("lighting:\n  shade:\n    - {polygon: [[0, 0], [1, 0], [1, 1]], strength: 2}\n")
            .starts_with("lighting.shade[0].strength: must be in"));
  CHECK(error_of("laser:\n  materials:\n    metal: {noise: cauchy}\n") ==
        "laser.materials.metal.noise: unknown noise family 'cauchy' (expected normal, lognormal, gamma or weibull)");
  CHECK(error_of("sensor:\n  camera: {distortion: {model: fisheye}}\n") ==
        "sensor.camera.distortion.model: only plumb_bob is supported");
  CHECK(error_of("seed: -3\n") == "seed: must be a non-negative integer");
  CHECK(error_of("nonsense: 1\n").starts_with("nonsense: unknown key"));
  CHECK(error_of("tilt: {period_s: 1}\ntilt: {period_s: 2}\n") == "tilt: duplicate key");
}

TEST_CASE("YAML syntax errors give the line", "[world][scene]") {
  const auto msg = error_of("name: x\npatches: [\n");
  CHECK(msg.starts_with("line "));
  CHECK(error_of("") == "(top level): empty document");
}

TEST_CASE("a scene parses with its values and defaults", "[world][scene]") {
  const Scene s = test::parse_or_die(std::string(kPatches) + R"(
seed: 42
ground: {default_material: grass, slope: [0.01, -0.02]}
robot: {speed_mps: 0.75, bobbing: {amplitude_m: 0.01, frequency_hz: 2}}
laser:
  materials:
    sand: {intensity_at_1m: 1234, noise: gamma, noise_cv: 0.3}
)");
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
  CHECK(s.laser.of(TerrainClass::grass).noise == NoiseFamily::gamma);   // default kept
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
