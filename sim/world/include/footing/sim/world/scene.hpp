// A simulated scene: the ground (material patches over a gentle height field, relief), obstacles,
// the sensor head's mounting, the tilt profile, the robot's path and the lighting.
// Parsed from YAML (format in bench/README.md; the geometry keys, relief and rock, in
// docs/simulation.md) on the schema layer of platform_io
// (footing/platform/yaml_schema.hpp): every error of a file at once, each with the file,
// line:column and key path ("park.yaml:12:14: patches[2].polygon: needs at least 3 points,
// got 2").
//
// Frames (all right-handed, metres, radians):
//   world  x east/forward, y left, z up; the ground is z = height(x, y).
//   robot  origin on the ground under the robot's centre (plus bobbing), x forward,
//          y left, z up; heading is the yaw of robot x from world x.
//   tilt   origin on the tilt axis (sensor.tilt_axis_m in the robot frame), rotated by
//          the tilt angle about +y: a positive tilt pitches the scan plane nose-down.
//   laser  origin at sensor.laser_offset_m in the tilt frame, x = step AFRT (front),
//          y left; the scan plane is laser z = 0.
//   camera body: position/rpy relative to the robot (positive pitch looks down);
//          optical: z along the view, x right, y down (pixel u right, v down).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/core/object_class.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/platform/config_error.hpp"
#include "footing/sim/world/laser_model.hpp"

namespace footing::sim::world {

struct Vec2 {
  double x = 0.0, y = 0.0;
};
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// One term of the height field: amplitude * sin(2 pi (d . p) / wavelength + phase), d the
// unit vector at direction_rad from world x.
struct HeightWave {
  double amplitude_m = 0.0;
  double wavelength_m = 1.0;
  double direction_rad = 0.0;
  double phase_rad = 0.0;
};

struct Ground {
  TerrainClass default_material = TerrainClass::concrete;  // where no patch covers
  double base_height_m = 0.0;
  Vec2 slope = {};                // dz/dx, dz/dy of a plane under the waves
  std::vector<HeightWave> waves;  // summed on top of the plane
  double edge_roughness_m = 0.0;  // patch boundaries wander by up to about this much
};

// A region of one material. Later patches paint over earlier ones.
struct Patch {
  TerrainClass material = TerrainClass::grass;
  std::vector<Vec2> polygon;  // world x/y, >= 3 points, either winding
};

// A region of the ground raised or lowered (issue 14): pavements, kerbs, a road below the
// pavement, a stair step, a ramp, a ditch, a hole. Inside the polygon the ground is the
// base height field (plane + waves) plus an offset; at its edges the ground steps with
// vertical faces. Offsets are relative to the base height field, not to what the polygon
// is drawn over; later relief paints over earlier (as patches do).
enum class ReliefKind : std::uint8_t {
  raised,   // offset +height_m (a pavement, a stair step)
  lowered,  // offset -depth_m (a road below the pavement)
  ramp,     // offset linear along from_m -> to_m (from_height_m .. to_height_m), signed
  ditch,    // offset -depth_m; a gap for the truth when deep and wide enough (truth.hpp)
  hole,     // as a ditch (a hole is a short ditch); separate so scenes read naturally
};

struct Relief {
  ReliefKind kind = ReliefKind::raised;
  std::vector<Vec2> polygon;  // world x/y, >= 3 points, no self-intersection
  // Paints the surface inside the polygon (riser faces included); unknown: the patches'
  // material shows through.
  TerrainClass material = TerrainClass::unknown;
  double height_m = 0.0;       // raised: > 0
  double depth_m = 0.0;        // lowered, ditch, hole: > 0
  Vec2 from_m = {};            // ramp: the height is from_height_m on the line through from_m
  Vec2 to_m = {};              //   normal to to_m - from_m, to_height_m through to_m, linear
  double from_height_m = 0.0;  // between and beyond (draw the polygon between the lines)
  double to_height_m = 0.0;

  [[nodiscard]] bool lowers() const noexcept {
    return kind == ReliefKind::lowered || kind == ReliefKind::ditch || kind == ReliefKind::hole;
  }
};

// box and cylinder stand on the ground at center_m, their base below the lowest ground
// nearby. rock (issue 14) is half an ellipsoid: centred on the ground at center_m, semi-axes
// size_m.x / 2 and size_m.y / 2 (before yaw) and size_m.z up, so it rises size_m.z; with
// `irregularity` > 0 (issue 15) its radius is perturbed, deterministically from the scene seed
// and the obstacle's index, by up to that fraction (docs/simulation.md).
// Issue 15's hard obstacles: post and trunk are vertical cylinders (radius_m, height_m) as
// cylinder, with a wood or bark surface by default; wall is a box along the segment from_m ->
// to_m, thickness_m thick and height_m tall (the World turns it into a box: center_m, size_m,
// yaw_rad), with a masonry surface by default.
// Issue 19: bench is a park bench, a union of boxes (a seat slab on four legs, optionally a
// backrest along its back edge; docs/simulation.md "Benches and fences"), wood by default;
// fence is a post-and-rail fence along from_m -> to_m (square posts every post_spacing_m or
// less, `rails` boards thickness_m thick between them), wood by default.
enum class ObstacleShape : std::uint8_t { box, cylinder, rock, post, wall, trunk, bench, fence };

[[nodiscard]] constexpr bool is_round(ObstacleShape s) noexcept {  // a vertical cylinder
  return s == ObstacleShape::cylinder || s == ObstacleShape::post || s == ObstacleShape::trunk;
}
[[nodiscard]] constexpr bool is_boxlike(ObstacleShape s) noexcept {
  return s == ObstacleShape::box || s == ObstacleShape::wall;
}

struct Obstacle {
  ObstacleShape shape = ObstacleShape::box;
  TerrainClass material = TerrainClass::concrete;  // the truth's and the labels' class
  Vec2 center_m = {};
  Vec3 size_m = {0.2, 0.2, 0.2};  // box, rock: x, y, height (before yaw)
  double yaw_rad = 0.0;           // box, rock
  double radius_m = 0.1;          // cylinder, post, trunk
  double height_m = 0.2;          // cylinder, post, trunk, wall (box uses size_m.z)
  // Issue 15. The laser's and the camera's surface; none: the material's (as before).
  // Default by shape: post wood, trunk bark, wall masonry, else none.
  Surface surface = Surface::none;
  Vec2 from_m = {};           // wall: one end of its centre line
  Vec2 to_m = {};             // wall: the other end
  double thickness_m = 0.2;   // wall
  double irregularity = 0.0;  // rock: radial perturbation, a fraction of the radius, [0, 0.5]
  // Issue 19. What object this is, for the per-return truth (SimReturn::object_class). Default
  // by shape: post, trunk, wall, rock and bench their own class, fence wall, box and cylinder
  // unknown.
  ObjectClass object_class = ObjectClass::unknown;
  double length_m = 1.6;        // bench: along its seat (local x, before yaw_rad)
  double depth_m = 0.42;        // bench: the seat front to back (local y)
  double seat_height_m = 0.44;  // bench: the seat's top over the ground at center_m
  bool backrest = true;         // bench: a backrest panel along the back edge (local -y)
  double post_spacing_m = 2.0;  // fence: the most between posts (they are spaced evenly)
  double post_width_m = 0.1;    // fence: the square posts' side
  int rails = 2;                // fence: horizontal boards between the posts, 0..6
};

// Issue 19's bench and fence proportions (docs/simulation.md, "Benches and fences").
inline constexpr double kBenchSeatThicknessM = 0.05;  // the seat slab (slats together)
inline constexpr double kBenchLegWidthM = 0.06;       // square legs
inline constexpr double kBenchLegInsetM = 0.12;       // the legs' centres from the seat's ends
inline constexpr double kBenchBackrestGapM = 0.08;    // from the seat's top to the backrest panel
inline constexpr double kBenchBackrestTopM = 0.40;    // the backrest's top over the seat's top
inline constexpr double kBenchBackrestThicknessM = 0.04;
inline constexpr double kFenceRailHeightM = 0.10;  // a rail board's height

// Issue 15: tall grass, bushes and hedges as volumes the laser enters. Inside the region
// (a yawed box or a vertical cylinder over the ground, up to height_m above it) a beam
// meets stems with probability density_per_m per metre travelled (Beer-Lambert: it survives
// d metres with probability exp(-density_per_m d)); where it meets one it returns from a
// partial hit (docs/simulation.md, "Vegetation").
enum class VegetationKind : std::uint8_t { grass, bush };
enum class RegionShape : std::uint8_t { box, cylinder };

struct Vegetation {
  VegetationKind kind = VegetationKind::grass;
  RegionShape shape = RegionShape::box;
  TerrainClass material = TerrainClass::grass;  // the truth's and the labels' class
  Surface surface = Surface::stems;             // default: grass stems, bush leaves
  Vec2 center_m = {};
  Vec2 size_m = {1.0, 1.0};     // box: x, y (before yaw)
  double yaw_rad = 0.0;         // box
  double radius_m = 0.5;        // cylinder
  double height_m = 0.5;        // the top above the ground at center_m (the top follows the ground's plane)
  double density_per_m = 4.0;   // extinction coefficient (1/m): G x leaf area density
  double stem_spread_m = 0.03;  // sigma of the range about the interaction point (m)
  double min_coverage = 0.2;    // a hit covers a fraction of the beam uniform in [min_coverage, 1]
  // Issue 19: the per-return truth's object class; default bush for a bush, unknown for grass
  // (grass is terrain, not an object).
  ObjectClass object_class = ObjectClass::unknown;
};

// plumb_bob (OpenCV/ROS) distortion of normalised image coordinates.
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
};

struct CameraMount {
  Vec3 position_m = {0.10, 0.0, 0.42};  // in the robot frame
  Vec3 rpy_rad = {0.0, 0.45, 0.0};      // roll, pitch (down positive), yaw; ZYX order
  int width_px = 640;
  int height_px = 480;
  double fx = 530.0, fy = 530.0, cx = 319.5, cy = 239.5;
  Distortion distortion = {-0.12, 0.03, 0.0005, -0.0003, 0.0};
  double noise_sigma = 2.0;  // pixel noise, 8-bit units
};

struct SensorMount {
  Vec3 tilt_axis_m = {0.10, 0.0, 0.38};   // in the robot frame; the paper: 38 cm up
  Vec3 laser_offset_m = {0.0, 0.0, 0.0};  // laser origin in the tilt frame
  CameraMount camera;
};

// The shape of the simulated nod (scene key `tilt.profile`).
enum class TiltWaveShape : std::uint8_t { triangle, sine };

struct Tilt {
  double min_rad = 0.15;                          // least nose-down
  double max_rad = 0.75;                          // most nose-down
  double period_s = 2.0;                          // a full min -> max -> min cycle
  TiltWaveShape shape = TiltWaveShape::triangle;  // key: profile
};

struct Bobbing {
  double amplitude_m = 0.0;   // vertical, peak
  double frequency_hz = 0.0;  // step frequency
  double pitch_amplitude_rad = 0.0;
};

struct RobotPath {
  Vec2 start_m = {};
  double heading_rad = 0.0;
  double speed_mps = 0.0;       // 0: standing (Sidewalk sets); 0.75 (Outdoor sets)
  double yaw_rate_radps = 0.0;  // 0: straight line
  Bobbing bobbing;
};

// Ground regions without direct sun (a tree's or a building's shadow).
struct Shade {
  std::vector<Vec2> polygon;
  double strength = 0.7;  // fraction of direct sun removed, 0..1
};

struct Lighting {
  double sun_azimuth_rad = 0.8;    // from world x, counter-clockwise
  double sun_elevation_rad = 0.9;  // above the horizon, > 0
  double sun_intensity = 0.8;      // direct light on a surface facing the sun
  double ambient = 0.45;           // sky light
  double exposure = 1.0;           // camera gain
  double cloud_period_s = 0.0;     // > 0: the sun dims and returns with this period
  double cloud_depth = 0.0;        // fraction of direct sun removed at the darkest, 0..1
  std::vector<Shade> shade;
};

struct Scene {
  std::string name = "unnamed";
  std::uint64_t seed = 1;
  Ground ground;
  std::vector<Patch> patches;
  std::vector<Relief> relief;  // issue 14's geometry; empty: the ground as before
  std::vector<Obstacle> obstacles;
  std::vector<Vegetation> vegetation;  // issue 15; empty: as before
  SensorMount sensor;
  Tilt tilt;
  RobotPath robot;
  Lighting lighting;
  LaserModel laser = default_laser_model();
};

// What validate_scene accepts beyond each field's own range (docs/reliability.md): a
// scene is a patch of the world around the robot, not the planet, and its polygons are
// drawn by hand or a tool, not sampled. Files are at most 512 KiB (the YAML reader's cap).
inline constexpr double kSceneExtentM = 1000.0;                // |x|, |y| of points, centres, start
inline constexpr std::size_t kMaxPolygonPoints = 1000;         // per patch or shade polygon
inline constexpr std::size_t kMaxScenePolygonPoints = 20'000;  // all polygons together
inline constexpr std::size_t kMaxPatches = 256;
inline constexpr std::size_t kMaxShades = 64;
inline constexpr std::size_t kMaxObstacles = 256;
inline constexpr double kMaxObstacleSizeM = 100.0;  // box sides, cylinder height and radius
inline constexpr std::size_t kMaxSceneNameBytes = 128;
inline constexpr std::size_t kMaxRelief = 256;
// Relief offsets (height_m, depth_m, ramp heights at the polygon's corners): a small robot's
// world of kerbs, steps and ditches; anything taller is a wall (an obstacle).
inline constexpr double kMaxReliefM = 5.0;
inline constexpr double kMaxRampSlope = 1.0;     // 45 degrees: steeper is a step
inline constexpr double kMinRampLengthM = 0.01;  // from_m to to_m
inline constexpr std::size_t kMaxVegetation = 256;
inline constexpr double kMaxIrregularity = 0.5;             // a rock's radial perturbation
inline constexpr double kMaxVegetationDensityPerM = 200.0;  // a solid hedge is ~20 per m
// Issue 19: a bench's dimensions (wide enough for any bench, a picnic table's seat included;
// the scenarios draw from the narrower physical ranges of docs/simulation.md), a fence's.
inline constexpr double kMinBenchLengthM = 0.5, kMaxBenchLengthM = 5.0;
inline constexpr double kMinBenchDepthM = 0.2, kMaxBenchDepthM = 1.0;
inline constexpr double kMinBenchSeatHeightM = 0.2, kMaxBenchSeatHeightM = 1.0;
inline constexpr double kMinFencePostSpacingM = 0.3, kMaxFencePostSpacingM = 5.0;
inline constexpr double kMaxFencePostWidthM = 0.5;
inline constexpr double kMinFenceHeightM = 0.3, kMaxFenceHeightM = 3.0;
inline constexpr int kMaxFenceRails = 6;

// A scene error: a DetailedError (code: parse_error for YAML syntax, invalid_argument for
// values, io_error, capacity_exceeded; message: every error, one per line,
// "file:line:column: key.path[i]: what is wrong") with the errors one entry each (empty
// for validate_scene's and an unknown built-in name's, which have no file).
using SceneError = platform::FileErrors;
template <typename T>
using SceneResult = std::expected<T, SceneError>;

// Parses YAML text; `source_name` is the file name in messages. Unknown keys are errors
// (typos do not silently fall back to defaults); every value is checked against its
// range where it is read, and the scene as a whole as validate_scene does. Allocates;
// not for the real-time loop.
SceneResult<Scene> parse_scene(std::string_view yaml_text, std::string_view source_name = "<scene>");

// Reads and parses a file; errors name the path.
SceneResult<Scene> load_scene_file(const std::string& path);

// For a scene built in memory: what parse_scene checks beyond each key's own range (the
// counts, the polygons' shape, the name, the materials). The first problem, with its key
// path ("patches[0].polygon: has 100000 points, at most 1000").
SceneResult<void> validate_scene(const Scene& scene);

// A built-in scenario: sim/scenarios/<name>.yaml, compiled into the program, so that
// it needs no source tree at run time (an installed or cross-built footingd).
struct BuiltinScenario {
  std::string_view name;
  std::string_view yaml;
};
std::span<const BuiltinScenario> builtin_scenarios() noexcept;

// A name without '/' or ".yaml" is a built-in scenario; anything else is a path.
SceneResult<Scene> load_scenario(const std::string& name_or_path);

// The built-in scenario names: sidewalk1, sidewalk2, outdoor1, outdoor2, outdoor3 (the
// papers' sets; footing-bench --scenario all runs these).
inline constexpr std::array<std::string_view, 5> kBuiltinScenarios = {"sidewalk1", "sidewalk2", "outdoor1",
                                                                      "outdoor2", "outdoor3"};
// Issue 14's walking scenarios with geometry (kerbs, a ditch, a hole, rocks, a stair step,
// a ramp), built in as well; not in kBuiltinScenarios, so the papers' figures keep their rows.
inline constexpr std::array<std::string_view, 3> kGeometryScenarios = {"kerb_road", "park_ditch",
                                                                       "step_ramp"};
// Issue 15's scenarios with vegetation (soft obstacles) and posts, walls, trunks and
// irregular rocks (hard): a list of their own, so that footing-bench's geometry rows are
// unchanged.
inline constexpr std::array<std::string_view, 3> kObstacleScenarios = {"park_edge", "hedge_path",
                                                                       "meadow_posts"};
// Issue 19's walking routes with every object class (posts, trunks, bushes, benches, walls
// and fences, rocks) along the path: a list of their own, so footing-bench's obstacle rows are
// unchanged.
inline constexpr std::array<std::string_view, 2> kObjectScenarios = {"object_park", "object_street"};

}  // namespace footing::sim::world
