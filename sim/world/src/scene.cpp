// Scene YAML on the schema layer (footing/platform/yaml_schema.hpp): every key declared
// with its type and range where it is read, so that a scene file's errors come all at
// once, each with the file, line:column and key path. What no single key can say (the
// polygons' shape, the counts over the whole scene) is checked here, after reading, and
// by validate_scene for scenes built in memory.
#include "footing/sim/world/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "footing/platform/read_file.hpp"
#include "footing/platform/yaml_document.hpp"
#include "footing/platform/yaml_schema.hpp"

namespace footing::sim::world {
namespace {

using platform::schema::kAnyNumber;
using platform::schema::Range;
using platform::schema::Requirement;
using platform::schema::Section;

constexpr double kHalfPi = std::numbers::pi / 2.0;
constexpr std::size_t kMaxWaves = 16;
constexpr Range kInWorld{-kSceneExtentM, kSceneExtentM};  // points, centres, the start
constexpr Range kOnRobot{-10.0, 10.0};                    // mounting offsets
constexpr Range kObstacleSize = Range::above(0.0, kMaxObstacleSizeM);

std::string index(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

// Orientation of c relative to the line a->b: > 0 left, < 0 right, 0 on it. Exact
// enough: coordinates are bounded by kSceneExtentM, so the products cannot overflow.
double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& c) {  // c, collinear with a-b
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

// Closed segments a-b and c-d share a point.
bool segments_touch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) ||
         (d3 == 0 && on_segment(a, b, c)) || (d4 == 0 && on_segment(a, b, d));
}

// Neighbouring edges a-b and c-d (sharing one corner) fold back onto each other.
bool collinear_overlap(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (cross(a, b, c) != 0 || cross(a, b, d) != 0) return false;
  // On one line: they overlap in more than the shared corner when the far ends point the
  // same way from it.
  const Vec2& shared = (b.x == c.x && b.y == c.y) ? b : a;
  const Vec2& e1 = (&shared == &b) ? a : b;
  const Vec2& e2 = (c.x == shared.x && c.y == shared.y) ? d : c;
  return (e1.x - shared.x) * (e2.x - shared.x) + (e1.y - shared.y) * (e2.y - shared.y) > 0;
}

// The shape of one polygon, past its points' own ranges: 3..kMaxPolygonPoints points, no
// repeated consecutive point, no two edges crossing or touching (other than neighbours
// at their shared corner), so inside/outside is well defined. O(n^2) on <= 1000 points;
// `shape` false checks the count only.
struct PolygonProblem {
  std::optional<std::size_t> point;  // the point it is about, if one
  std::string message;
};

std::optional<PolygonProblem> polygon_problem(const std::vector<Vec2>& p, bool shape) {
  if (p.size() < 3) return PolygonProblem{{}, "needs at least 3 points, got " + std::to_string(p.size())};
  if (p.size() > kMaxPolygonPoints) {
    return PolygonProblem{
        {}, "has " + std::to_string(p.size()) + " points, at most " + std::to_string(kMaxPolygonPoints)};
  }
  if (!shape) return std::nullopt;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    if (a.x == b.x && a.y == b.y) return PolygonProblem{(i + 1) % n, "repeats the point before it"};
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
      if (neighbours ? collinear_overlap(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])
                     : segments_touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) {
        return PolygonProblem{
            {}, "intersects itself (edges " + std::to_string(i) + " and " + std::to_string(j) + ")"};
      }
    }
  }
  double twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) twice_area += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
  if (twice_area == 0.0) return PolygonProblem{{}, "has no area (all points on a line)"};
  return std::nullopt;
}

// What no single key of a ramp can say: its two lines apart, not steeper than a step, and
// its height at the polygon's corners (the extremes of a linear height) within the limit.
std::optional<std::string> ramp_problem(const Relief& r) {
  const double dx = r.to_m.x - r.from_m.x;
  const double dy = r.to_m.y - r.from_m.y;
  const double length = std::hypot(dx, dy);
  if (!(length >= kMinRampLengthM)) {
    return "must be at least " + platform::schema::format_real(kMinRampLengthM) + " m from from_m, got " +
           platform::schema::format_real(length);
  }
  const double rise = std::abs(r.to_height_m - r.from_height_m);
  if (rise > kMaxRampSlope * length) {
    return "the ramp rises " + platform::schema::format_real(rise) + " m over " +
           platform::schema::format_real(length) + " m, steeper than " +
           platform::schema::format_real(kMaxRampSlope) + " (a step is a raised or lowered polygon)";
  }
  for (const Vec2& p : r.polygon) {
    const double u = ((p.x - r.from_m.x) * dx + (p.y - r.from_m.y) * dy) / (length * length);
    const double h = r.from_height_m + (r.to_height_m - r.from_height_m) * u;
    if (std::abs(h) > kMaxReliefM) {
      return "the ramp's height at the polygon's corner (" + platform::schema::format_real(p.x) + ", " +
             platform::schema::format_real(p.y) + ") is " + platform::schema::format_real(h) +
             " m, at most " + platform::schema::format_real(kMaxReliefM) + " either way";
    }
  }
  return std::nullopt;
}

// The kind's own value: raised needs height_m, the lowering kinds depth_m, in (0, kMaxReliefM].
std::optional<std::pair<std::string, std::string>> relief_value_problem(const Relief& r) {
  const auto bad = [](double v) { return !(v > 0.0 && v <= kMaxReliefM); };
  const std::string range = "must be in (0, " + platform::schema::format_real(kMaxReliefM) + "], got ";
  if (r.kind == ReliefKind::raised && bad(r.height_m)) {
    return std::pair{std::string("height_m"), range + platform::schema::format_real(r.height_m)};
  }
  if (r.lowers() && bad(r.depth_m))
    return std::pair{std::string("depth_m"), range + platform::schema::format_real(r.depth_m)};
  if (r.kind == ReliefKind::ramp) {
    if (auto p = ramp_problem(r)) return std::pair{std::string("to_m"), *p};
  }
  return std::nullopt;
}

std::optional<std::string> name_problem(const std::string& name) {
  if (name.empty() || name.size() > kMaxSceneNameBytes) {
    return "must be 1.." + std::to_string(kMaxSceneNameBytes) + " bytes";
  }
  if (std::any_of(name.begin(), name.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20; })) {
    return "must not contain control characters";
  }
  return std::nullopt;
}

// --- reading ---------------------------------------------------------------------------

void vec(Section& s, std::string_view key, Vec2& out, Range range,
         Requirement req = platform::schema::optional) {
  std::array<double, 2> v{out.x, out.y};
  s.reals(key, v, range, req);
  out = {v[0], v[1]};
}

void vec(Section& s, std::string_view key, Vec3& out, Range range) {
  std::array<double, 3> v{out.x, out.y, out.z};
  s.reals(key, v, range);
  out = {v[0], v[1], v[2]};
}

void material(Section& s, std::string_view key, TerrainClass& out, Requirement req) {
  s.choice(key, out,
           {{"grass", TerrainClass::grass},
            {"sand", TerrainClass::sand},
            {"concrete", TerrainClass::concrete},
            {"metal", TerrainClass::metal}},
           req);
}

// Reads the polygons of the scene and counts their points: the shape of a polygon is
// checked while all of them together are within kMaxScenePolygonPoints (the O(n^2) checks
// stay bounded; past it, the total is the error).
class Polygons {
 public:
  void read(Section& s, std::vector<Vec2>& out) {
    std::vector<double> xy;
    if (!s.real_rows("polygon", 2, kInWorld, xy, platform::schema::required)) return;
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2) out.push_back({xy[i], xy[i + 1]});
    points_ += out.size();
    if (auto p = polygon_problem(out, points_ <= kMaxScenePolygonPoints)) {
      if (p->point) {
        s.error_at_item("polygon", *p->point, std::move(p->message));
      } else {
        s.error_at("polygon", std::move(p->message));
      }
    }
  }
  void finish(Section& top) const {
    if (points_ > kMaxScenePolygonPoints) {
      top.error_at("patches", "all polygons together have " + std::to_string(points_) + " points, at most " +
                                  std::to_string(kMaxScenePolygonPoints));
    }
  }

 private:
  std::size_t points_ = 0;
};

void read_ground(Section g, Ground& out) {
  material(g, "default_material", out.default_material, platform::schema::optional);
  g.real("base_height_m", out.base_height_m, kInWorld);
  vec(g, "slope", out.slope, {-0.5, 0.5});
  g.real("edge_roughness_m", out.edge_roughness_m, 0.0, 0.5);
  for (Section& w : g.sections("waves", kMaxWaves)) {
    HeightWave& hw = out.waves.emplace_back();
    w.real("amplitude_m", hw.amplitude_m, 0.0, 1.0);
    w.real("wavelength_m", hw.wavelength_m, 0.05, 1000.0);
    w.real("direction_rad", hw.direction_rad, kAnyNumber);
    w.real("phase_rad", hw.phase_rad, kAnyNumber);
  }
}

void surface(Section& s, std::string_view key, Surface& out) {
  s.choice(key, out,
           {{"none", Surface::none},
            {"stone", Surface::stone},
            {"bark", Surface::bark},
            {"wood", Surface::wood},
            {"masonry", Surface::masonry},
            {"painted", Surface::painted},
            {"leaves", Surface::leaves},
            {"stems", Surface::stems}});
}

// Issue 19: the object class a shape or vegetation kind is unless the scene says otherwise.
ObjectClass default_object_class(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::post: return ObjectClass::post;
    case ObstacleShape::trunk: return ObjectClass::trunk;
    case ObstacleShape::wall:
    case ObstacleShape::fence: return ObjectClass::wall;
    case ObstacleShape::rock: return ObjectClass::rock;
    case ObstacleShape::bench: return ObjectClass::bench;
    case ObstacleShape::box:
    case ObstacleShape::cylinder: break;
  }
  return ObjectClass::unknown;
}

void object_class(Section& s, ObjectClass& out) {
  s.choice("object_class", out,
           {{"unknown", ObjectClass::unknown},
            {"post", ObjectClass::post},
            {"trunk", ObjectClass::trunk},
            {"bush", ObjectClass::bush},
            {"bench", ObjectClass::bench},
            {"wall", ObjectClass::wall},
            {"rock", ObjectClass::rock}});
}

// A bench's sizes within their limits, for scenes built in memory (the reader checks each
// key's range; with them the legs stand apart under the seat and the slab above the ground).
std::optional<std::pair<std::string, std::string>> bench_problem(const Obstacle& o) {
  if (o.shape != ObstacleShape::bench) return std::nullopt;
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  const auto range = [](double lo, double hi) {
    return "must be in [" + platform::schema::format_real(lo) + ", " + platform::schema::format_real(hi) +
           "]";
  };
  if (!in(o.length_m, kMinBenchLengthM, kMaxBenchLengthM))
    return std::pair{std::string("length_m"), range(kMinBenchLengthM, kMaxBenchLengthM)};
  if (!in(o.depth_m, kMinBenchDepthM, kMaxBenchDepthM))
    return std::pair{std::string("depth_m"), range(kMinBenchDepthM, kMaxBenchDepthM)};
  if (!in(o.seat_height_m, kMinBenchSeatHeightM, kMaxBenchSeatHeightM))
    return std::pair{std::string("seat_height_m"), range(kMinBenchSeatHeightM, kMaxBenchSeatHeightM)};
  return std::nullopt;
}

// The same for a fence: its sizes within their limits.
std::optional<std::pair<std::string, std::string>> fence_problem(const Obstacle& o) {
  if (o.shape != ObstacleShape::fence) return std::nullopt;
  const auto fmt = platform::schema::format_real;
  const double length = std::hypot(o.to_m.x - o.from_m.x, o.to_m.y - o.from_m.y);
  if (!(length > 0.0 && length <= kMaxObstacleSizeM))
    return std::pair{std::string("to_m"),
                     "the fence's length must be in (0, " + fmt(kMaxObstacleSizeM) + "]"};
  if (!(o.height_m >= kMinFenceHeightM && o.height_m <= kMaxFenceHeightM)) {
    return std::pair{std::string("height_m"),
                     "must be in [" + fmt(kMinFenceHeightM) + ", " + fmt(kMaxFenceHeightM) + "]"};
  }
  if (!(o.post_spacing_m >= kMinFencePostSpacingM && o.post_spacing_m <= kMaxFencePostSpacingM)) {
    return std::pair{std::string("post_spacing_m"),
                     "must be in [" + fmt(kMinFencePostSpacingM) + ", " + fmt(kMaxFencePostSpacingM) + "]"};
  }
  if (!(o.post_width_m > 0.0 && o.post_width_m <= kMaxFencePostWidthM))
    return std::pair{std::string("post_width_m"), "must be in (0, " + fmt(kMaxFencePostWidthM) + "]"};
  if (!(o.thickness_m > 0.0 && o.thickness_m <= kMaxFencePostWidthM))
    return std::pair{std::string("thickness_m"), "must be in (0, " + fmt(kMaxFencePostWidthM) + "]"};
  if (o.rails < 0 || o.rails > kMaxFenceRails)
    return std::pair{std::string("rails"), "must be in [0, " + std::to_string(kMaxFenceRails) + "]"};
  return std::nullopt;
}

void read_obstacle(Section& o, Obstacle& out) {
  o.choice("shape", out.shape,
           {{"box", ObstacleShape::box},
            {"cylinder", ObstacleShape::cylinder},
            {"rock", ObstacleShape::rock},
            {"post", ObstacleShape::post},
            {"wall", ObstacleShape::wall},
            {"trunk", ObstacleShape::trunk},
            {"bench", ObstacleShape::bench},
            {"fence", ObstacleShape::fence}});
  material(o, "material", out.material, platform::schema::required);
  // Each shape's own sizes are bounded; the other shapes' keys are read but unused. A rock
  // takes a box's keys (size_m, yaw_rad); post and trunk a cylinder's; a wall its ends,
  // thickness_m and height_m.
  using platform::schema::optional;
  using platform::schema::required;
  const bool fence = out.shape == ObstacleShape::fence;
  const bool wall = out.shape == ObstacleShape::wall;
  const bool line = wall || fence;  // along from_m -> to_m
  const bool bench = out.shape == ObstacleShape::bench;
  const bool box = out.shape == ObstacleShape::box || out.shape == ObstacleShape::rock;
  const bool round = is_round(out.shape);
  if (fence) {  // a fence's own defaults: 1.2 m high, rails 3 cm thick
    out.height_m = 1.2;
    out.thickness_m = 0.03;
  }
  vec(o, "center_m", out.center_m, kInWorld, line ? optional : required);
  vec(o, "size_m", out.size_m, box ? kObstacleSize : kAnyNumber);
  o.real("yaw_rad", out.yaw_rad, kAnyNumber);
  o.real("radius_m", out.radius_m, round ? kObstacleSize : kAnyNumber);
  o.real("height_m", out.height_m,
         fence           ? Range{kMinFenceHeightM, kMaxFenceHeightM}
         : round || wall ? kObstacleSize
                         : kAnyNumber);
  vec(o, "from_m", out.from_m, kInWorld, line ? required : optional);
  vec(o, "to_m", out.to_m, kInWorld, line ? required : optional);
  o.real("thickness_m", out.thickness_m,
         wall    ? kObstacleSize
         : fence ? Range::above(0.0, kMaxFencePostWidthM)
                 : kAnyNumber);
  o.real("irregularity", out.irregularity, 0.0, kMaxIrregularity);
  // Issue 19: the bench's and the fence's keys, bounded for their own shape only.
  o.real("length_m", out.length_m, bench ? Range{kMinBenchLengthM, kMaxBenchLengthM} : kAnyNumber);
  o.real("depth_m", out.depth_m, bench ? Range{kMinBenchDepthM, kMaxBenchDepthM} : kAnyNumber);
  o.real("seat_height_m", out.seat_height_m,
         bench ? Range{kMinBenchSeatHeightM, kMaxBenchSeatHeightM} : kAnyNumber);
  o.boolean("backrest", out.backrest);
  o.real("post_spacing_m", out.post_spacing_m,
         fence ? Range{kMinFencePostSpacingM, kMaxFencePostSpacingM} : kAnyNumber);
  o.real("post_width_m", out.post_width_m, fence ? Range::above(0.0, kMaxFencePostWidthM) : kAnyNumber);
  o.integer("rails", out.rails, 0, kMaxFenceRails);
  if (out.shape == ObstacleShape::post) out.surface = Surface::wood;
  if (out.shape == ObstacleShape::trunk) out.surface = Surface::bark;
  if (wall) out.surface = Surface::masonry;
  if (bench || fence) out.surface = Surface::wood;
  surface(o, "surface", out.surface);
  out.object_class = default_object_class(out.shape);
  object_class(o, out.object_class);
  if (line && std::hypot(out.to_m.x - out.from_m.x, out.to_m.y - out.from_m.y) > kMaxObstacleSizeM) {
    o.error_at("to_m", std::string(wall ? "the wall" : "the fence") + " is longer than " +
                           platform::schema::format_real(kMaxObstacleSizeM) + " m");
  }
  if (line && out.to_m.x == out.from_m.x && out.to_m.y == out.from_m.y) {
    o.error_at("to_m", "must differ from from_m");
  }
}

void read_vegetation(Section& v, Vegetation& out) {
  v.choice("kind", out.kind, {{"grass", VegetationKind::grass}, {"bush", VegetationKind::bush}},
           platform::schema::required);
  v.choice("shape", out.shape, {{"box", RegionShape::box}, {"cylinder", RegionShape::cylinder}});
  out.surface = out.kind == VegetationKind::bush ? Surface::leaves : Surface::stems;
  material(v, "material", out.material, platform::schema::optional);
  surface(v, "surface", out.surface);
  out.object_class = out.kind == VegetationKind::bush ? ObjectClass::bush : ObjectClass::unknown;
  object_class(v, out.object_class);
  const bool box = out.shape == RegionShape::box;
  vec(v, "center_m", out.center_m, kInWorld, platform::schema::required);
  std::array<double, 2> size{out.size_m.x, out.size_m.y};
  v.reals("size_m", size, box ? kObstacleSize : kAnyNumber);
  out.size_m = {size[0], size[1]};
  v.real("yaw_rad", out.yaw_rad, kAnyNumber);
  v.real("radius_m", out.radius_m, box ? kAnyNumber : kObstacleSize);
  v.real("height_m", out.height_m, Range::above(0.0, 20.0), platform::schema::required);
  v.real("density_per_m", out.density_per_m, Range::above(0.0, kMaxVegetationDensityPerM),
         platform::schema::required);
  v.real("stem_spread_m", out.stem_spread_m, 0.0, 1.0);
  v.real("min_coverage", out.min_coverage, Range::above(0.0, 1.0));
}

void read_relief(Section& r, Relief& out, Polygons& polygons) {
  r.choice("kind", out.kind,
           {{"raised", ReliefKind::raised},
            {"lowered", ReliefKind::lowered},
            {"ramp", ReliefKind::ramp},
            {"ditch", ReliefKind::ditch},
            {"hole", ReliefKind::hole}},
           platform::schema::required);
  polygons.read(r, out.polygon);
  material(r, "material", out.material, platform::schema::optional);
  // Each kind's own keys are required and bounded; another kind's keys are read but unused
  // (as the obstacles' shapes).
  const Range offset = Range::above(0.0, kMaxReliefM);
  const bool raised = out.kind == ReliefKind::raised;
  const bool lowers = out.lowers();
  const bool ramp = out.kind == ReliefKind::ramp;
  using platform::schema::optional;
  using platform::schema::required;
  r.real("height_m", out.height_m, raised ? offset : kAnyNumber, raised ? required : optional);
  r.real("depth_m", out.depth_m, lowers ? offset : kAnyNumber, lowers ? required : optional);
  vec(r, "from_m", out.from_m, kInWorld, ramp ? required : optional);
  vec(r, "to_m", out.to_m, kInWorld, ramp ? required : optional);
  const Range ramp_height = ramp ? Range{-kMaxReliefM, kMaxReliefM} : kAnyNumber;
  r.real("from_height_m", out.from_height_m, ramp_height, ramp ? required : optional);
  r.real("to_height_m", out.to_height_m, ramp_height, ramp ? required : optional);
  if (ramp && out.polygon.size() >= 3) {
    if (auto p = ramp_problem(out)) r.error_at("to_m", std::move(*p));
  }
}

void read_camera(Section c, CameraMount& cam) {
  vec(c, "position_m", cam.position_m, kOnRobot);
  vec(c, "rpy_rad", cam.rpy_rad, kAnyNumber);
  c.integer("width_px", cam.width_px, 8, 4096);
  c.integer("height_px", cam.height_px, 8, 4096);
  c.real("fx", cam.fx, kAnyNumber);
  c.real("fy", cam.fy, kAnyNumber);
  c.real("cx", cam.cx, kAnyNumber);
  c.real("cy", cam.cy, kAnyNumber);
  // Focal lengths relative to the image (as camera_info): 0.05..50 times its larger side;
  // the principal point on the image. Checked with the values read (or the defaults).
  const double side = std::max(cam.width_px, cam.height_px);
  c.check("fx", cam.fx, {0.05 * side, 50.0 * side});
  c.check("fy", cam.fy, {0.05 * side, 50.0 * side});
  c.check("cx", cam.cx, {0.0, static_cast<double>(cam.width_px)});
  c.check("cy", cam.cy, {0.0, static_cast<double>(cam.height_px)});
  c.real("noise_sigma", cam.noise_sigma, 0.0, 64.0);
  Section d = c.section("distortion");
  bool plumb_bob = true;
  d.choice("model", plumb_bob, {{"plumb_bob", true}});
  d.real("k1", cam.distortion.k1, -1.0, 1.0);
  d.real("k2", cam.distortion.k2, -1.0, 1.0);
  d.real("k3", cam.distortion.k3, -1.0, 1.0);
  d.real("p1", cam.distortion.p1, -0.1, 0.1);
  d.real("p2", cam.distortion.p2, -0.1, 0.1);
}

void read_sensor(Section s, SensorMount& out) {
  vec(s, "tilt_axis_m", out.tilt_axis_m, kOnRobot);
  s.check_item("tilt_axis_m", 2, out.tilt_axis_m.z, {0.02, 5.0}, "the height");
  vec(s, "laser_offset_m", out.laser_offset_m, kOnRobot);
  read_camera(s.section("camera"), out.camera);
}

void read_tilt(Section s, Tilt& t) {
  s.real("min_rad", t.min_rad, -kHalfPi, kHalfPi);
  s.real("max_rad", t.max_rad, kAnyNumber);
  s.check("max_rad", t.max_rad, {t.min_rad, kHalfPi});
  // The tilt model's range (perception/tilt TiltWave::kMinPeriodNs..kMaxPeriodNs), as the
  // configuration's tilt.period_s: 1e-300 became a zero period that overflowed later.
  s.real("period_s", t.period_s, 0.2, 60.0);
  s.choice("profile", t.shape, {{"triangle", TiltWaveShape::triangle}, {"sine", TiltWaveShape::sine}});
}

void read_robot(Section s, RobotPath& r) {
  vec(s, "start_m", r.start_m, kInWorld);
  s.real("heading_rad", r.heading_rad, kAnyNumber);
  s.real("speed_mps", r.speed_mps, 0.0, 5.0);
  s.real("yaw_rate_radps", r.yaw_rate_radps, -3.0, 3.0);
  Section b = s.section("bobbing");
  b.real("amplitude_m", r.bobbing.amplitude_m, 0.0, 0.2);
  b.real("frequency_hz", r.bobbing.frequency_hz, 0.0, 20.0);
  b.real("pitch_amplitude_rad", r.bobbing.pitch_amplitude_rad, 0.0, 0.5);
}

void read_lighting(Section s, Lighting& l, Polygons& polygons) {
  s.real("sun_azimuth_rad", l.sun_azimuth_rad, kAnyNumber);
  s.real("sun_elevation_rad", l.sun_elevation_rad, 0.01, kHalfPi);
  s.real("sun_intensity", l.sun_intensity, 0.0, 10.0);
  s.real("ambient", l.ambient, 0.0, 10.0);
  s.real("exposure", l.exposure, 0.01, 100.0);
  s.real("cloud_period_s", l.cloud_period_s, kAnyNumber);
  if (l.cloud_period_s != 0.0 && !Range{0.1, 3600.0}.contains(l.cloud_period_s)) {
    s.error_at("cloud_period_s", "must be 0 (no clouds) or in [0.1, 3600], got " +
                                     platform::schema::format_real(l.cloud_period_s));
  }
  s.real("cloud_depth", l.cloud_depth, 0.0, 1.0);
  for (Section& item : s.sections("shade", kMaxShades)) {
    Shade& sh = l.shade.emplace_back();
    polygons.read(item, sh.polygon);
    item.real("strength", sh.strength, 0.0, 1.0);
  }
}

void read_laser(Section s, LaserModel& m) {
  s.real("range_exponent", m.range_exponent, 0.0, 4.0);
  s.real("near_knee_m", m.near_knee_m, Range::above(0.0));
  s.real("range_sigma_m", m.range_sigma_m, 0.0, 1.0);
  s.real("range_sigma_far_m", m.range_sigma_far_m, 0.0, 1.0);
  s.real("min_range_m", m.min_range_m, 0.0, 10.0);
  s.real("max_range_m", m.max_range_m, kAnyNumber);
  s.check("max_range_m", m.max_range_m, {m.min_range_m, 100.0});
  s.real("weak_echo_intensity", m.weak_echo_intensity, Range{0.0});
  const auto model = [](Section mat, MaterialLaserModel& mm) {
    mat.real("intensity_at_1m", mm.intensity_at_1m, Range::above(0.0));
    mat.real("incidence_weight", mm.incidence_weight, 0.0, 1.0);
    mat.real("incidence_exponent", mm.incidence_exponent, 0.01, 100.0);
    mat.choice("noise", mm.noise,
               {{"normal", NoiseFamily::normal},
                {"lognormal", NoiseFamily::lognormal},
                {"gamma", NoiseFamily::gamma},
                {"weibull", NoiseFamily::weibull}});
    mat.real("noise_cv", mm.noise_cv, 0.001, 1.0);
    mat.real("penetration_m", mm.penetration_m, 0.0, 1.0);
  };
  Section materials = s.section("materials");
  for (const TerrainClass c : kMaterials) model(materials.section(to_string(c)), m.of(c));
  // Issue 15's surfaces (stone, bark, ...), the same keys.
  Section surfaces = s.section("surfaces");
  for (const Surface c : kSurfaces) model(surfaces.section(to_string(c)), m.of(c));
}

Scene read_scene(Section& top) {
  Scene s;
  top.string("name", s.name, 1, kMaxSceneNameBytes);
  if (auto p = name_problem(s.name)) top.error_at("name", std::move(*p));
  top.unsigned_integer("seed", s.seed);
  read_ground(top.section("ground"), s.ground);
  Polygons polygons;
  for (Section& p : top.sections("patches", kMaxPatches)) {
    Patch& patch = s.patches.emplace_back();
    material(p, "material", patch.material, platform::schema::required);
    polygons.read(p, patch.polygon);
  }
  for (Section& r : top.sections("relief", kMaxRelief)) read_relief(r, s.relief.emplace_back(), polygons);
  for (Section& o : top.sections("obstacles", kMaxObstacles)) read_obstacle(o, s.obstacles.emplace_back());
  for (Section& v : top.sections("vegetation", kMaxVegetation))
    read_vegetation(v, s.vegetation.emplace_back());
  read_sensor(top.section("sensor"), s.sensor);
  read_tilt(top.section("tilt"), s.tilt);
  read_robot(top.section("robot"), s.robot);
  read_lighting(top.section("lighting"), s.lighting, polygons);
  read_laser(top.section("laser"), s.laser);
  polygons.finish(top);
  return s;
}

SceneError scene_error(Error code, platform::ConfigErrors errors) {
  return platform::file_errors(code, std::move(errors));
}

SceneError scene_error(Error code, std::string message) {
  SceneError e;
  e.code = code;
  e.message = std::move(message);
  return e;
}

}  // namespace

SceneResult<void> validate_scene(const Scene& s) {
  // The first problem, in this order: counts before the O(n^2) polygon checks.
  std::optional<std::pair<std::string, std::string>> first;
  const auto that = [&first](bool ok, std::string path, std::string what) {
    if (!ok && !first) first.emplace(std::move(path), std::move(what));
  };
  if (auto p = name_problem(s.name)) that(false, "name", *p);
  that(s.patches.size() <= kMaxPatches, "patches", "at most " + std::to_string(kMaxPatches) + " patches");
  that(s.obstacles.size() <= kMaxObstacles, "obstacles",
       "at most " + std::to_string(kMaxObstacles) + " obstacles");
  that(s.vegetation.size() <= kMaxVegetation, "vegetation",
       "at most " + std::to_string(kMaxVegetation) + " vegetation regions");
  that(s.relief.size() <= kMaxRelief, "relief", "at most " + std::to_string(kMaxRelief) + " relief polygons");
  that(s.lighting.shade.size() <= kMaxShades, "lighting.shade",
       "at most " + std::to_string(kMaxShades) + " shade polygons");
  that(s.ground.waves.size() <= kMaxWaves, "ground.waves", "at most " + std::to_string(kMaxWaves) + " waves");
  // Each polygon with its path, patches first.
  std::vector<std::pair<std::string, const std::vector<Vec2>*>> polygons;
  for (std::size_t i = 0; i < s.patches.size(); ++i)
    polygons.emplace_back(index("patches", i), &s.patches[i].polygon);
  for (std::size_t i = 0; i < s.relief.size(); ++i)
    polygons.emplace_back(index("relief", i), &s.relief[i].polygon);
  for (std::size_t i = 0; i < s.lighting.shade.size(); ++i) {
    polygons.emplace_back(index("lighting.shade", i), &s.lighting.shade[i].polygon);
  }
  std::size_t points = 0;
  for (const auto& [path, polygon] : polygons) {
    points += polygon->size();
    that(polygon->size() <= kMaxPolygonPoints, path + ".polygon",
         "has " + std::to_string(polygon->size()) + " points, at most " + std::to_string(kMaxPolygonPoints));
  }
  that(points <= kMaxScenePolygonPoints, "patches",
       "all polygons together have " + std::to_string(points) + " points, at most " +
           std::to_string(kMaxScenePolygonPoints));
  for (std::size_t i = 0; !first && i < polygons.size(); ++i) {
    if (auto p = polygon_problem(*polygons[i].second, true)) {
      that(false, polygons[i].first + ".polygon" + (p->point ? "[" + std::to_string(*p->point) + "]" : ""),
           p->message);
    }
  }
  that(s.ground.default_material != TerrainClass::unknown, "ground.default_material", "must be a material");
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    that(s.patches[i].material != TerrainClass::unknown, index("patches", i) + ".material",
         "must be a material");
  }
  for (std::size_t i = 0; !first && i < s.relief.size(); ++i) {
    if (auto p = relief_value_problem(s.relief[i]))
      that(false, index("relief", i) + "." + p->first, p->second);
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    that(s.obstacles[i].material != TerrainClass::unknown, index("obstacles", i) + ".material",
         "must be a material");
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    that(o.irregularity >= 0.0 && o.irregularity <= kMaxIrregularity, index("obstacles", i) + ".irregularity",
         "must be in [0, " + platform::schema::format_real(kMaxIrregularity) + "]");
    if (o.shape == ObstacleShape::wall) {
      const double length = std::hypot(o.to_m.x - o.from_m.x, o.to_m.y - o.from_m.y);
      that(length > 0.0 && length <= kMaxObstacleSizeM, index("obstacles", i) + ".to_m",
           "the wall's length must be in (0, " + platform::schema::format_real(kMaxObstacleSizeM) + "]");
      that(o.thickness_m > 0.0 && o.thickness_m <= kMaxObstacleSizeM, index("obstacles", i) + ".thickness_m",
           "must be in (0, " + platform::schema::format_real(kMaxObstacleSizeM) + "]");
      that(o.height_m > 0.0 && o.height_m <= kMaxObstacleSizeM, index("obstacles", i) + ".height_m",
           "must be in (0, " + platform::schema::format_real(kMaxObstacleSizeM) + "]");
    }
    if (auto p = bench_problem(o)) that(false, index("obstacles", i) + "." + p->first, p->second);
    if (auto p = fence_problem(o)) that(false, index("obstacles", i) + "." + p->first, p->second);
    that(static_cast<std::size_t>(o.object_class) < kObjectClassCount,
         index("obstacles", i) + ".object_class", "must be an object class");
  }
  for (std::size_t i = 0; i < s.vegetation.size(); ++i) {
    const Vegetation& v = s.vegetation[i];
    const std::string at = index("vegetation", i);
    that(v.material != TerrainClass::unknown, at + ".material", "must be a material");
    that(v.density_per_m > 0.0 && v.density_per_m <= kMaxVegetationDensityPerM, at + ".density_per_m",
         "must be in (0, " + platform::schema::format_real(kMaxVegetationDensityPerM) + "]");
    that(v.height_m > 0.0 && v.height_m <= 20.0, at + ".height_m", "must be in (0, 20]");
    that(v.min_coverage > 0.0 && v.min_coverage <= 1.0, at + ".min_coverage", "must be in (0, 1]");
    that(v.stem_spread_m >= 0.0 && v.stem_spread_m <= 1.0, at + ".stem_spread_m", "must be in [0, 1]");
    that(static_cast<std::size_t>(v.object_class) < kObjectClassCount, at + ".object_class",
         "must be an object class");
    const bool box = v.shape == RegionShape::box;
    that(box ? (v.size_m.x > 0.0 && v.size_m.y > 0.0 && v.size_m.x <= kMaxObstacleSizeM &&
                v.size_m.y <= kMaxObstacleSizeM)
             : (v.radius_m > 0.0 && v.radius_m <= kMaxObstacleSizeM),
         at + (box ? ".size_m" : ".radius_m"),
         "must be in (0, " + platform::schema::format_real(kMaxObstacleSizeM) + "]");
  }
  if (!first) return {};
  return std::unexpected(scene_error(Error::invalid_argument, first->first + ": " + first->second));
}

SceneResult<Scene> parse_scene(std::string_view yaml_text, std::string_view source_name) {
  platform::schema::Context ctx;
  ctx.file = std::string(source_name);
  // One guarded reader for every YAML file (size cap, UTF-8, one document, closed quotes).
  auto doc = platform::parse_yaml_document(yaml_text, platform::kMaxSceneYamlBytes);
  if (!doc) {
    ctx.yaml_error(doc.error());
    return std::unexpected(scene_error(doc.error().code, std::move(ctx.errors)));
  }
  if (doc->IsNull()) {
    ctx.error_plain(0, 0, "", "empty document");
    return std::unexpected(scene_error(Error::parse_error, std::move(ctx.errors)));
  }
  Scene s;
  // The schema indexes only maps, so yaml-cpp should not throw; if it does, it is the
  // input's fault all the same.
  try {
    Section top(ctx, *doc, "", ctx.file);
    if (top.is_map()) s = read_scene(top);
  } catch (const YAML::Exception& e) {
    ctx.error(ctx.file, e.mark, "", e.msg);
  }
  if (!ctx.errors.empty())
    return std::unexpected(scene_error(Error::invalid_argument, std::move(ctx).sorted_errors()));
  return s;
}

SceneResult<Scene> load_scene_file(const std::string& path) {
  auto text = platform::read_file(path, platform::kMaxSceneYamlBytes);
  if (!text) return std::unexpected(platform::file_errors(path, std::move(text.error())));
  return parse_scene(*text, path);
}

SceneResult<Scene> load_scenario(const std::string& name_or_path) {
  const bool is_name = name_or_path.find('/') == std::string::npos && !name_or_path.ends_with(".yaml") &&
                       !name_or_path.ends_with(".yml");
  if (!is_name) return load_scene_file(name_or_path);
  for (const BuiltinScenario& b : builtin_scenarios()) {
    if (b.name == name_or_path) return parse_scene(b.yaml, "built-in scenario " + name_or_path);
  }
  std::string names;
  for (auto n : kBuiltinScenarios) names += (names.empty() ? "" : ", ") + std::string(n);
  for (auto n : kGeometryScenarios) names += ", " + std::string(n);
  for (auto n : kObstacleScenarios) names += ", " + std::string(n);
  for (auto n : kObjectScenarios) names += ", " + std::string(n);
  return std::unexpected(scene_error(
      Error::invalid_argument, "no built-in scenario '" + name_or_path + "' (built-in: " + names + ")"));
}

}  // namespace footing::sim::world
