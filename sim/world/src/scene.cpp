// Scene YAML. yaml-cpp throws on syntax errors; conversions use YAML::convert<T>::decode,
// which does not. Structural errors are thrown internally as KeyError and turned into a
// DetailedError at the boundary, so each reader below stays a straight line.
#include "footing/sim/world/scene.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "footing/platform/yaml_document.hpp"

namespace footing::sim::world {
namespace {

struct KeyError {
  std::string message;
};

std::string key(const std::string& path, std::string_view k) {
  return path.empty() ? std::string(k) : path + "." + std::string(k);
}
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

[[noreturn]] void fail_at(const std::string& path, const std::string& what) {
  throw KeyError{(path.empty() ? std::string("(top level)") : path) + ": " + what};
}

void require_map(const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) fail_at(path, "must be a mapping");
}

void check_keys(const YAML::Node& n, const std::string& path, std::initializer_list<std::string_view> allowed) {
  require_map(n, path);
  std::vector<std::string> seen;
  for (const auto& kv : n) {
    const auto k = kv.first.Scalar();
    for (const auto& s : seen)
      if (s == k) fail_at(key(path, k), "duplicate key");
    seen.push_back(k);
    bool found = false;
    for (auto a : allowed) found = found || (a == k);
    if (!found) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail_at(key(path, k), "unknown key (expected one of: " + list + ")");
    }
  }
}

double as_double(const YAML::Node& n, const std::string& path) {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail_at(path, "must be a number");
  if (!std::isfinite(v)) fail_at(path, "must be finite");
  return v;
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, double& out) {
  if (const auto n = map[std::string(k)]) out = as_double(n, key(path, k));
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, int& out) {
  if (const auto n = map[std::string(k)]) {
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) fail_at(key(path, k), "must be an integer");
    out = v;
  }
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, std::uint64_t& out) {
  if (const auto n = map[std::string(k)]) {
    std::uint64_t v = 0;
    if (!n.IsScalar() || !YAML::convert<std::uint64_t>::decode(n, v) || n.Scalar().starts_with("-"))
      fail_at(key(path, k), "must be a non-negative integer");
    out = v;
  }
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, std::string& out) {
  if (const auto n = map[std::string(k)]) {
    if (!n.IsScalar()) fail_at(key(path, k), "must be a string");
    out = n.Scalar();
  }
}

std::vector<double> as_numbers(const YAML::Node& n, const std::string& path, std::size_t count) {
  if (!n.IsSequence() || n.size() != count)
    fail_at(path, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i) v.push_back(as_double(n[i], index(path, i)));
  return v;
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, Vec2& out) {
  if (const auto n = map[std::string(k)]) {
    const auto v = as_numbers(n, key(path, k), 2);
    out = {v[0], v[1]};
  }
}

void read(const YAML::Node& map, const std::string& path, std::string_view k, Vec3& out) {
  if (const auto n = map[std::string(k)]) {
    const auto v = as_numbers(n, key(path, k), 3);
    out = {v[0], v[1], v[2]};
  }
}

TerrainClass as_material(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail_at(path, "must be a material name");
  const auto c = terrain_class_from_string(n.Scalar());
  if (!c || *c == TerrainClass::unknown)
    fail_at(path, "unknown material '" + n.Scalar() + "' (expected grass, sand, concrete or metal)");
  return *c;
}

void read_material(const YAML::Node& map, const std::string& path, std::string_view k, TerrainClass& out,
                   bool required) {
  const auto n = map[std::string(k)];
  if (!n) {
    if (required) fail_at(key(path, k), "is required");
    return;
  }
  out = as_material(n, key(path, k));
}

std::vector<Vec2> read_polygon(const YAML::Node& map, const std::string& path) {
  const auto p = key(path, "polygon");
  const auto n = map["polygon"];
  if (!n) fail_at(p, "is required");
  if (!n.IsSequence()) fail_at(p, "must be a list of [x, y] points");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto v = as_numbers(n[i], index(p, i), 2);
    out.push_back({v[0], v[1]});
  }
  return out;
}

YAML::Node sequence(const YAML::Node& map, const std::string& path, std::string_view k) {
  const auto n = map[std::string(k)];
  if (n && !n.IsSequence()) fail_at(key(path, k), "must be a list");
  return n;
}

void read_ground(const YAML::Node& n, const std::string& path, Ground& g) {
  check_keys(n, path, {"default_material", "base_height_m", "slope", "waves", "edge_roughness_m"});
  read_material(n, path, "default_material", g.default_material, false);
  read(n, path, "base_height_m", g.base_height_m);
  read(n, path, "slope", g.slope);
  read(n, path, "edge_roughness_m", g.edge_roughness_m);
  if (const auto w = sequence(n, path, "waves")) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const auto p = index(key(path, "waves"), i);
      check_keys(w[i], p, {"amplitude_m", "wavelength_m", "direction_rad", "phase_rad"});
      HeightWave hw;
      read(w[i], p, "amplitude_m", hw.amplitude_m);
      read(w[i], p, "wavelength_m", hw.wavelength_m);
      read(w[i], p, "direction_rad", hw.direction_rad);
      read(w[i], p, "phase_rad", hw.phase_rad);
      g.waves.push_back(hw);
    }
  }
}

void read_obstacle(const YAML::Node& n, const std::string& path, Obstacle& o) {
  check_keys(n, path, {"shape", "material", "center_m", "size_m", "yaw_rad", "radius_m", "height_m"});
  std::string shape = "box";
  read(n, path, "shape", shape);
  if (shape == "box") {
    o.shape = ObstacleShape::box;
  } else if (shape == "cylinder") {
    o.shape = ObstacleShape::cylinder;
  } else {
    fail_at(key(path, "shape"), "unknown shape '" + shape + "' (expected box or cylinder)");
  }
  read_material(n, path, "material", o.material, true);
  if (!n["center_m"]) fail_at(key(path, "center_m"), "is required");
  read(n, path, "center_m", o.center_m);
  read(n, path, "size_m", o.size_m);
  read(n, path, "yaw_rad", o.yaw_rad);
  read(n, path, "radius_m", o.radius_m);
  read(n, path, "height_m", o.height_m);
}

void read_sensor(const YAML::Node& n, const std::string& path, SensorMount& s) {
  check_keys(n, path, {"tilt_axis_m", "laser_offset_m", "camera"});
  read(n, path, "tilt_axis_m", s.tilt_axis_m);
  read(n, path, "laser_offset_m", s.laser_offset_m);
  if (const auto c = n["camera"]) {
    const auto p = key(path, "camera");
    check_keys(c, p, {"position_m", "rpy_rad", "width_px", "height_px", "fx", "fy", "cx", "cy", "distortion",
                      "noise_sigma"});
    CameraMount& cam = s.camera;
    read(c, p, "position_m", cam.position_m);
    read(c, p, "rpy_rad", cam.rpy_rad);
    read(c, p, "width_px", cam.width_px);
    read(c, p, "height_px", cam.height_px);
    read(c, p, "fx", cam.fx);
    read(c, p, "fy", cam.fy);
    read(c, p, "cx", cam.cx);
    read(c, p, "cy", cam.cy);
    read(c, p, "noise_sigma", cam.noise_sigma);
    if (const auto d = c["distortion"]) {
      const auto pd = key(p, "distortion");
      check_keys(d, pd, {"model", "k1", "k2", "p1", "p2", "k3"});
      std::string model = "plumb_bob";
      read(d, pd, "model", model);
      if (model != "plumb_bob") fail_at(key(pd, "model"), "only plumb_bob is supported");
      read(d, pd, "k1", cam.distortion.k1);
      read(d, pd, "k2", cam.distortion.k2);
      read(d, pd, "p1", cam.distortion.p1);
      read(d, pd, "p2", cam.distortion.p2);
      read(d, pd, "k3", cam.distortion.k3);
    }
  }
}

void read_tilt(const YAML::Node& n, const std::string& path, Tilt& t) {
  check_keys(n, path, {"min_rad", "max_rad", "period_s", "profile"});
  read(n, path, "min_rad", t.min_rad);
  read(n, path, "max_rad", t.max_rad);
  read(n, path, "period_s", t.period_s);
  std::string profile = t.profile == TiltProfile::sine ? "sine" : "triangle";
  read(n, path, "profile", profile);
  if (profile == "triangle") {
    t.profile = TiltProfile::triangle;
  } else if (profile == "sine") {
    t.profile = TiltProfile::sine;
  } else {
    fail_at(key(path, "profile"), "unknown profile '" + profile + "' (expected triangle or sine)");
  }
}

void read_robot(const YAML::Node& n, const std::string& path, RobotPath& r) {
  check_keys(n, path, {"start_m", "heading_rad", "speed_mps", "yaw_rate_radps", "bobbing"});
  read(n, path, "start_m", r.start_m);
  read(n, path, "heading_rad", r.heading_rad);
  read(n, path, "speed_mps", r.speed_mps);
  read(n, path, "yaw_rate_radps", r.yaw_rate_radps);
  if (const auto b = n["bobbing"]) {
    const auto p = key(path, "bobbing");
    check_keys(b, p, {"amplitude_m", "frequency_hz", "pitch_amplitude_rad"});
    read(b, p, "amplitude_m", r.bobbing.amplitude_m);
    read(b, p, "frequency_hz", r.bobbing.frequency_hz);
    read(b, p, "pitch_amplitude_rad", r.bobbing.pitch_amplitude_rad);
  }
}

void read_lighting(const YAML::Node& n, const std::string& path, Lighting& l) {
  check_keys(n, path, {"sun_azimuth_rad", "sun_elevation_rad", "sun_intensity", "ambient", "exposure",
                       "cloud_period_s", "cloud_depth", "shade"});
  read(n, path, "sun_azimuth_rad", l.sun_azimuth_rad);
  read(n, path, "sun_elevation_rad", l.sun_elevation_rad);
  read(n, path, "sun_intensity", l.sun_intensity);
  read(n, path, "ambient", l.ambient);
  read(n, path, "exposure", l.exposure);
  read(n, path, "cloud_period_s", l.cloud_period_s);
  read(n, path, "cloud_depth", l.cloud_depth);
  if (const auto s = sequence(n, path, "shade")) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto p = index(key(path, "shade"), i);
      check_keys(s[i], p, {"polygon", "strength"});
      Shade sh;
      sh.polygon = read_polygon(s[i], p);
      read(s[i], p, "strength", sh.strength);
      l.shade.push_back(std::move(sh));
    }
  }
}

void read_laser(const YAML::Node& n, const std::string& path, LaserModel& m) {
  check_keys(n, path, {"range_exponent", "near_knee_m", "range_sigma_m", "range_sigma_far_m", "min_range_m",
                       "max_range_m", "weak_echo_intensity", "materials"});
  read(n, path, "range_exponent", m.range_exponent);
  read(n, path, "near_knee_m", m.near_knee_m);
  read(n, path, "range_sigma_m", m.range_sigma_m);
  read(n, path, "range_sigma_far_m", m.range_sigma_far_m);
  read(n, path, "min_range_m", m.min_range_m);
  read(n, path, "max_range_m", m.max_range_m);
  read(n, path, "weak_echo_intensity", m.weak_echo_intensity);
  if (const auto mats = n["materials"]) {
    const auto pm = key(path, "materials");
    check_keys(mats, pm, {"grass", "sand", "concrete", "metal"});
    for (const auto& kv : mats) {
      const auto name = kv.first.Scalar();
      const auto p = key(pm, name);
      const auto c = *terrain_class_from_string(name);
      check_keys(kv.second, p, {"intensity_at_1m", "incidence_weight", "incidence_exponent", "noise", "noise_cv",
                                "penetration_m"});
      MaterialLaserModel& mm = m.of(c);
      read(kv.second, p, "intensity_at_1m", mm.intensity_at_1m);
      read(kv.second, p, "incidence_weight", mm.incidence_weight);
      read(kv.second, p, "incidence_exponent", mm.incidence_exponent);
      read(kv.second, p, "noise_cv", mm.noise_cv);
      read(kv.second, p, "penetration_m", mm.penetration_m);
      std::string family(to_string(mm.noise));
      read(kv.second, p, "noise", family);
      if (!noise_family_from_string(family, mm.noise))
        fail_at(key(p, "noise"), "unknown noise family '" + family + "' (expected normal, lognormal, gamma or weibull)");
    }
  }
}

Scene read_scene(const YAML::Node& root) {
  Scene s;
  check_keys(root, "", {"name", "seed", "ground", "patches", "obstacles", "sensor", "tilt", "robot", "lighting",
                        "laser"});
  read(root, "", "name", s.name);
  read(root, "", "seed", s.seed);
  if (const auto g = root["ground"]) read_ground(g, "ground", s.ground);
  if (const auto p = sequence(root, "", "patches")) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto path = index("patches", i);
      check_keys(p[i], path, {"material", "polygon"});
      Patch patch;
      read_material(p[i], path, "material", patch.material, true);
      patch.polygon = read_polygon(p[i], path);
      s.patches.push_back(std::move(patch));
    }
  }
  if (const auto o = sequence(root, "", "obstacles")) {
    for (std::size_t i = 0; i < o.size(); ++i) {
      Obstacle ob;
      read_obstacle(o[i], index("obstacles", i), ob);
      s.obstacles.push_back(ob);
    }
  }
  if (const auto n = root["sensor"]) read_sensor(n, "sensor", s.sensor);
  if (const auto n = root["tilt"]) read_tilt(n, "tilt", s.tilt);
  if (const auto n = root["robot"]) read_robot(n, "robot", s.robot);
  if (const auto n = root["lighting"]) read_lighting(n, "lighting", s.lighting);
  if (const auto n = root["laser"]) read_laser(n, "laser", s.laser);
  return s;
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

// Value checks, collected as the first failure.
class Checker {
 public:
  void positive(double v, const std::string& path) {
    if (!(v > 0.0)) first(path, "must be > 0");
  }
  void non_negative(double v, const std::string& path) {
    if (!(v >= 0.0)) first(path, "must be >= 0");
  }
  void within(double v, double lo, double hi, const std::string& path) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "]";
      first(path, s.str());
    }
  }
  void finite(double v, const std::string& path) {
    if (!std::isfinite(v)) first(path, "must be finite");
  }
  // A length in (0, kMaxObstacleSizeM].
  void size(double v, const std::string& path) {
    if (!(v > 0.0 && v <= kMaxObstacleSizeM)) {
      std::ostringstream s;
      s << "must be > 0 and <= " << kMaxObstacleSizeM;
      first(path, s.str());
    }
  }
  void position(const Vec2& v, const std::string& path) {
    within(v.x, -kSceneExtentM, kSceneExtentM, path + "[0]");
    within(v.y, -kSceneExtentM, kSceneExtentM, path + "[1]");
  }
  // A simple polygon: 3..kMaxPolygonPoints points inside the scene's extent, no repeated
  // consecutive point, no two edges crossing or touching (other than neighbours at their
  // shared corner), so inside/outside is well defined. O(n^2) on <= 1000 points.
  void polygon(const std::vector<Vec2>& p, const std::string& path) {
    if (p.size() < 3) return first(path, "needs at least 3 points, got " + std::to_string(p.size()));
    if (p.size() > kMaxPolygonPoints) {
      return first(
          path, "has " + std::to_string(p.size()) + " points, at most " + std::to_string(kMaxPolygonPoints));
    }
    const std::size_t before = message_.size();
    for (std::size_t i = 0; i < p.size(); ++i) position(p[i], index(path, i));
    if (message_.size() != before) return;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = p[i];
      const Vec2& b = p[(i + 1) % n];
      if (a.x == b.x && a.y == b.y) return first(index(path, (i + 1) % n), "repeats the point before it");
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
        if (neighbours ? collinear_overlap(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])
                       : segments_touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) {
          return first(path,
                       "intersects itself (edges " + std::to_string(i) + " and " + std::to_string(j) + ")");
        }
      }
    }
    double twice_area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      twice_area += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
    }
    if (twice_area == 0.0) first(path, "has no area (all points on a line)");
  }
  void that(bool cond, const std::string& path, const std::string& what) {
    if (!cond) first(path, what);
  }
  [[nodiscard]] Detailed<void> result() const {
    if (message_.empty()) return {};
    return std::unexpected(DetailedError{Error::invalid_argument, message_});
  }

 private:
  void first(const std::string& path, const std::string& what) {
    if (message_.empty()) message_ = path + ": " + what;
  }
  std::string message_;
};

}  // namespace

Detailed<void> validate_scene(const Scene& s) {
  Checker c;
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  c.that(!s.name.empty() && s.name.size() <= kMaxSceneNameBytes, "name",
         "must be 1.." + std::to_string(kMaxSceneNameBytes) + " bytes");
  c.that(std::none_of(s.name.begin(), s.name.end(),
                      [](char ch) { return static_cast<unsigned char>(ch) < 0x20; }),
         "name", "must not contain control characters");
  c.that(s.patches.size() <= kMaxPatches, "patches", "at most " + std::to_string(kMaxPatches) + " patches");
  c.that(s.obstacles.size() <= kMaxObstacles, "obstacles",
         "at most " + std::to_string(kMaxObstacles) + " obstacles");
  c.that(s.lighting.shade.size() <= kMaxShades, "lighting.shade",
         "at most " + std::to_string(kMaxShades) + " shade polygons");
  std::size_t points = 0;
  const auto count = [&c, &points](const std::vector<Vec2>& polygon, const std::string& path) {
    points += polygon.size();
    c.that(polygon.size() <= kMaxPolygonPoints, path,
           "has " + std::to_string(polygon.size()) + " points, at most " + std::to_string(kMaxPolygonPoints));
  };
  for (std::size_t i = 0; i < s.patches.size(); ++i)
    count(s.patches[i].polygon, key(index("patches", i), "polygon"));
  for (std::size_t i = 0; i < s.lighting.shade.size(); ++i) {
    count(s.lighting.shade[i].polygon, key(index("lighting.shade", i), "polygon"));
  }
  c.that(points <= kMaxScenePolygonPoints, "patches",
         "all polygons together have " + std::to_string(points) + " points, at most " +
             std::to_string(kMaxScenePolygonPoints));
  if (auto r = c.result(); !r) return r;  // the per-polygon checks below are O(n^2)
  c.that(s.ground.default_material != TerrainClass::unknown, "ground.default_material", "must be a material");
  c.within(s.ground.base_height_m, -kSceneExtentM, kSceneExtentM, "ground.base_height_m");
  c.within(s.ground.slope.x, -0.5, 0.5, "ground.slope[0]");
  c.within(s.ground.slope.y, -0.5, 0.5, "ground.slope[1]");
  c.within(s.ground.edge_roughness_m, 0.0, 0.5, "ground.edge_roughness_m");
  c.that(s.ground.waves.size() <= 16, "ground.waves", "at most 16 waves");
  for (std::size_t i = 0; i < s.ground.waves.size(); ++i) {
    const auto p = index("ground.waves", i);
    c.within(s.ground.waves[i].amplitude_m, 0.0, 1.0, key(p, "amplitude_m"));
    c.within(s.ground.waves[i].wavelength_m, 0.05, 1000.0, key(p, "wavelength_m"));
    c.finite(s.ground.waves[i].direction_rad, key(p, "direction_rad"));
    c.finite(s.ground.waves[i].phase_rad, key(p, "phase_rad"));
  }
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    const auto p = index("patches", i);
    c.that(s.patches[i].material != TerrainClass::unknown, key(p, "material"), "must be a material");
    c.polygon(s.patches[i].polygon, key(p, "polygon"));
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto p = index("obstacles", i);
    const Obstacle& o = s.obstacles[i];
    c.that(o.material != TerrainClass::unknown, key(p, "material"), "must be a material");
    c.position(o.center_m, key(p, "center_m"));
    if (o.shape == ObstacleShape::box) {
      c.size(o.size_m.x, key(p, "size_m[0]"));
      c.size(o.size_m.y, key(p, "size_m[1]"));
      c.size(o.size_m.z, key(p, "size_m[2]"));
    } else {
      c.size(o.radius_m, key(p, "radius_m"));
      c.size(o.height_m, key(p, "height_m"));
    }
  }
  const CameraMount& cam = s.sensor.camera;
  const auto head = [&c](const Vec3& v, const std::string& path) {  // on the robot: within 10 m
    c.within(v.x, -10.0, 10.0, path + "[0]");
    c.within(v.y, -10.0, 10.0, path + "[1]");
    c.within(v.z, -10.0, 10.0, path + "[2]");
  };
  head(s.sensor.tilt_axis_m, "sensor.tilt_axis_m");
  head(s.sensor.laser_offset_m, "sensor.laser_offset_m");
  head(cam.position_m, "sensor.camera.position_m");
  c.within(s.sensor.tilt_axis_m.z, 0.02, 5.0, "sensor.tilt_axis_m[2]");
  c.within(cam.width_px, 8, 4096, "sensor.camera.width_px");
  c.within(cam.height_px, 8, 4096, "sensor.camera.height_px");
  // Focal lengths relative to the image (as camera_info): 0.05..50 times its larger side.
  const double side = std::max(cam.width_px, cam.height_px);
  c.within(cam.fx, 0.05 * side, 50.0 * side, "sensor.camera.fx");
  c.within(cam.fy, 0.05 * side, 50.0 * side, "sensor.camera.fy");
  c.within(cam.cx, 0.0, cam.width_px, "sensor.camera.cx");
  c.within(cam.cy, 0.0, cam.height_px, "sensor.camera.cy");
  c.within(cam.distortion.k1, -1.0, 1.0, "sensor.camera.distortion.k1");
  c.within(cam.distortion.k2, -1.0, 1.0, "sensor.camera.distortion.k2");
  c.within(cam.distortion.k3, -1.0, 1.0, "sensor.camera.distortion.k3");
  c.within(cam.distortion.p1, -0.1, 0.1, "sensor.camera.distortion.p1");
  c.within(cam.distortion.p2, -0.1, 0.1, "sensor.camera.distortion.p2");
  c.within(cam.noise_sigma, 0.0, 64.0, "sensor.camera.noise_sigma");
  c.within(s.tilt.min_rad, -kHalfPi, kHalfPi, "tilt.min_rad");
  c.within(s.tilt.max_rad, s.tilt.min_rad, kHalfPi, "tilt.max_rad");
  // The tilt model's range (perception/tilt TiltWave::kMinPeriodNs..kMaxPeriodNs), as the
  // configuration's tilt.period_s: 1e-300 became a zero period that overflowed later.
  c.within(s.tilt.period_s, 0.2, 60.0, "tilt.period_s");
  c.position(s.robot.start_m, "robot.start_m");
  c.within(s.robot.speed_mps, 0.0, 5.0, "robot.speed_mps");
  c.within(s.robot.yaw_rate_radps, -3.0, 3.0, "robot.yaw_rate_radps");
  c.within(s.robot.bobbing.amplitude_m, 0.0, 0.2, "robot.bobbing.amplitude_m");
  c.within(s.robot.bobbing.frequency_hz, 0.0, 20.0, "robot.bobbing.frequency_hz");
  c.within(s.robot.bobbing.pitch_amplitude_rad, 0.0, 0.5, "robot.bobbing.pitch_amplitude_rad");
  const Lighting& l = s.lighting;
  c.within(l.sun_elevation_rad, 0.01, kHalfPi, "lighting.sun_elevation_rad");
  c.within(l.sun_intensity, 0.0, 10.0, "lighting.sun_intensity");
  c.within(l.ambient, 0.0, 10.0, "lighting.ambient");
  c.within(l.exposure, 0.01, 100.0, "lighting.exposure");
  c.that(l.cloud_period_s == 0.0 || (l.cloud_period_s >= 0.1 && l.cloud_period_s <= 3600.0),
         "lighting.cloud_period_s", "must be 0 (no clouds) or in [0.1, 3600]");
  c.within(l.cloud_depth, 0.0, 1.0, "lighting.cloud_depth");
  for (std::size_t i = 0; i < l.shade.size(); ++i) {
    const auto p = index("lighting.shade", i);
    c.polygon(l.shade[i].polygon, key(p, "polygon"));
    c.within(l.shade[i].strength, 0.0, 1.0, key(p, "strength"));
  }
  const LaserModel& m = s.laser;
  c.within(m.range_exponent, 0.0, 4.0, "laser.range_exponent");
  c.positive(m.near_knee_m, "laser.near_knee_m");
  c.within(m.range_sigma_m, 0.0, 1.0, "laser.range_sigma_m");
  c.within(m.range_sigma_far_m, 0.0, 1.0, "laser.range_sigma_far_m");
  c.within(m.min_range_m, 0.0, 10.0, "laser.min_range_m");
  c.within(m.max_range_m, m.min_range_m, 100.0, "laser.max_range_m");
  c.non_negative(m.weak_echo_intensity, "laser.weak_echo_intensity");
  for (auto mat : kMaterials) {
    const auto p = key("laser.materials", to_string(mat));
    const MaterialLaserModel& mm = m.of(mat);
    c.positive(mm.intensity_at_1m, key(p, "intensity_at_1m"));
    c.within(mm.incidence_weight, 0.0, 1.0, key(p, "incidence_weight"));
    c.within(mm.incidence_exponent, 0.01, 100.0, key(p, "incidence_exponent"));
    c.within(mm.noise_cv, 0.001, 1.0, key(p, "noise_cv"));
    c.within(mm.penetration_m, 0.0, 1.0, key(p, "penetration_m"));
  }
  return c.result();
}

Detailed<Scene> parse_scene(std::string_view yaml_text) {
  // One guarded reader for every YAML file (size cap, UTF-8, one document, closed quotes).
  auto doc = platform::parse_yaml_document(yaml_text, platform::kMaxSceneYamlBytes);
  if (!doc) {
    const platform::YamlError& e = doc.error();
    return std::unexpected(DetailedError{e.code, e.line > 0 ? "line " + std::to_string(e.line) + ", column " +
                                                                  std::to_string(e.column) + ": " + e.message
                                                            : e.message});
  }
  Scene s;
  try {
    const YAML::Node root = *doc;
    if (!root || root.IsNull())
      return std::unexpected(DetailedError{Error::parse_error, "(top level): empty document"});
    s = read_scene(root);
  } catch (const KeyError& e) {
    return std::unexpected(DetailedError{Error::parse_error, e.message});
  } catch (const YAML::Exception& e) {
    return std::unexpected(
        DetailedError{Error::parse_error, "line " + std::to_string(e.mark.line + 1) + ", column " +
                                              std::to_string(e.mark.column + 1) + ": " + e.msg});
  }
  if (auto v = validate_scene(s); !v) return std::unexpected(v.error());
  return s;
}

Detailed<Scene> load_scene_file(const std::string& path) {
  auto text = platform::read_text_file_capped(path, platform::kMaxSceneYamlBytes);
  if (!text) {
    return std::unexpected(DetailedError{text.error().code, path + ": " + text.error().message});
  }
  auto s = parse_scene(*text);
  if (!s) return std::unexpected(DetailedError{s.error().code, path + ": " + s.error().message});
  return s;
}

Detailed<Scene> load_scenario(const std::string& name_or_path) {
  const bool is_name = name_or_path.find('/') == std::string::npos && !name_or_path.ends_with(".yaml") &&
                       !name_or_path.ends_with(".yml");
  if (!is_name) return load_scene_file(name_or_path);
  for (const BuiltinScenario& b : builtin_scenarios()) {
    if (b.name != name_or_path) continue;
    auto s = parse_scene(b.yaml);
    if (!s) {
      return std::unexpected(
          DetailedError{s.error().code, "built-in scenario " + name_or_path + ": " + s.error().message});
    }
    return s;
  }
  std::string names;
  for (auto n : kBuiltinScenarios) names += (names.empty() ? "" : ", ") + std::string(n);
  return std::unexpected(DetailedError{
      Error::invalid_argument, "no built-in scenario '" + name_or_path + "' (built-in: " + names + ")"});
}

}  // namespace footing::sim::world
