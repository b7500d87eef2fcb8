// Geometry of the simulated world: poses, the height field, ray casting and the laser.
#include "footing/sim/world/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "noise.hpp"

namespace footing::sim::world {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Over relief the robot's body rides at the mean ground height under its legs, which span
// about this much along its heading (a small quadruped: legs 0.4 m apart front to back), so
// it lowers over a kerb within a stride instead of dropping at once.
constexpr double kBodyLengthM = 0.4;

double seconds(Nanoseconds t_ns) noexcept {
  return static_cast<double>(t_ns) * 1e-9;
}

bool inside(const std::vector<Vec2>& poly, double x, double y) noexcept {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

Eigen::Matrix3d rpy(const Vec3& r) noexcept {
  return (Eigen::AngleAxisd(r.z, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.y, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(r.x, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Optical frame (z view, x right, y down) expressed in the camera body frame (x view, y left, z up).
Eigen::Matrix3d body_from_optical() noexcept {
  Eigen::Matrix3d m;
  m << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return m;
}

Eigen::Vector3d to_eigen(const Vec3& v) noexcept {
  return {v.x, v.y, v.z};
}

}  // namespace

double ScanGeometry::step_angle_rad(std::uint32_t step) const noexcept {
  return (static_cast<double>(step) - static_cast<double>(front_step)) * kTwoPi /
         static_cast<double>(steps_per_rev);
}

Eigen::Vector2d distort_normalized(const Distortion& d, const Eigen::Vector2d& p) noexcept {
  const double x = p.x();
  const double y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Eigen::Vector2d undistort_normalized(const Distortion& d, const Eigen::Vector2d& p) noexcept {
  Eigen::Vector2d u = p;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d err = distort_normalized(d, u) - p;
    u -= err;
    if (err.squaredNorm() < 1e-24) break;
  }
  return u;
}

World::World(Scene scene) : scene_(std::move(scene)) {
  // Walls are boxes along their centre line (issue 15).
  for (auto& o : scene_.obstacles) {
    if (o.shape == ObstacleShape::bench) {  // issue 19: its footprint and height, for the tools
      o.size_m = {o.length_m, o.depth_m, o.seat_height_m + (o.backrest ? kBenchBackrestTopM : 0.0)};
      continue;
    }
    if (o.shape != ObstacleShape::wall && o.shape != ObstacleShape::fence) continue;
    const double dx = o.to_m.x - o.from_m.x;
    const double dy = o.to_m.y - o.from_m.y;
    o.center_m = {0.5 * (o.from_m.x + o.to_m.x), 0.5 * (o.from_m.y + o.to_m.y)};
    o.size_m = {std::hypot(dx, dy), o.thickness_m, o.height_m};
    if (o.shape == ObstacleShape::fence) o.size_m.y = std::max(o.thickness_m, o.post_width_m);
    o.yaw_rad = std::atan2(dy, dx);
  }
  for (const auto& w : scene_.ground.waves) {
    wave_bound_m_ += std::abs(w.amplitude_m);
    wave_slope_bound_ += std::abs(w.amplitude_m) * kTwoPi / w.wavelength_m;
    waves_.push_back({w.amplitude_m, kTwoPi / w.wavelength_m, std::cos(w.direction_rad),
                      std::sin(w.direction_rad), w.phase_rad});
  }
  auto bounds = [](const std::vector<Vec2>& poly) {
    PolygonIndex b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const auto& p : poly) {
      b.min_x = std::min(b.min_x, p.x);
      b.min_y = std::min(b.min_y, p.y);
      b.max_x = std::max(b.max_x, p.x);
      b.max_y = std::max(b.max_y, p.y);
    }
    return b;
  };
  for (const auto& p : scene_.patches) patch_bounds_.push_back(bounds(p.polygon));
  for (const auto& s : scene_.lighting.shade) shade_bounds_.push_back(bounds(s.polygon));
  for (const auto& r : scene_.relief) {
    relief_bounds_.push_back(bounds(r.polygon));
    ReliefPlane plane{r.kind == ReliefKind::raised ? r.height_m : -r.depth_m, 0.0, 0.0};
    if (r.kind == ReliefKind::ramp) {
      const double dx = r.to_m.x - r.from_m.x;
      const double dy = r.to_m.y - r.from_m.y;
      const double l2 = dx * dx + dy * dy;
      plane.gx = (r.to_height_m - r.from_height_m) * dx / l2;
      plane.gy = (r.to_height_m - r.from_height_m) * dy / l2;
      plane.c0_m = r.from_height_m - plane.gx * r.from_m.x - plane.gy * r.from_m.y;
      for (const auto& p : r.polygon) {
        relief_min_offset_m_ = std::min(relief_min_offset_m_, plane.c0_m + plane.gx * p.x + plane.gy * p.y);
      }
    } else {
      relief_min_offset_m_ = std::min(relief_min_offset_m_, plane.c0_m);
    }
    relief_plane_.push_back(plane);
  }
  const Ground& g = scene_.ground;
  rock_terms_.resize(kRockTerms * scene_.obstacles.size());
  rock_lipschitz_.assign(scene_.obstacles.size(), 0.0);
  for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
    const Obstacle& o = scene_.obstacles[i];
    if (o.shape != ObstacleShape::rock || !(o.irregularity > 0.0)) continue;
    // Lumps of 1.5..4.5 cycles a radian along random directions, weights ~ 1/frequency so the
    // rock is lumpy rather than spiky; sum of weights 1, so |g| <= 1.
    Rng rng(scene_.seed, 0x80C4ULL + i);
    double total = 0.0;
    for (std::size_t k = 0; k < kRockTerms; ++k) {
      RockTerm& t = rock_terms_[kRockTerms * i + k];
      t.f = rng.uniform(1.5, 4.5);
      const double z = rng.uniform(-1.0, 1.0);
      const double az = rng.uniform(0.0, kTwoPi);
      const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
      t.wx = rxy * std::cos(az);
      t.wy = rxy * std::sin(az);
      t.wz = z;
      t.phase = rng.uniform(0.0, kTwoPi);
      t.c = 1.0 / t.f;
      total += t.c;
    }
    for (std::size_t k = 0; k < kRockTerms; ++k) {
      RockTerm& t = rock_terms_[kRockTerms * i + k];
      t.c /= total;
      rock_lipschitz_[i] += t.c * t.f;
    }
  }
  for (const auto& o : scene_.obstacles) {
    if (o.shape == ObstacleShape::rock) {
      const double grow = 1.0 + o.irregularity;  // 1 for a smooth rock: as before
      const double a = 0.5 * o.size_m.x;
      const double b = 0.5 * o.size_m.y;
      const double zc = ground_height_m(o.center_m.x, o.center_m.y);
      if (o.irregularity > 0.0) {
        obstacle_.push_back({zc - o.size_m.z * grow, zc + o.size_m.z * grow, std::cos(o.yaw_rad),
                             std::sin(o.yaw_rad), std::max(a, b) * grow, zc});
      } else {
        obstacle_.push_back(
            {zc - o.size_m.z, zc + o.size_m.z, std::cos(o.yaw_rad), std::sin(o.yaw_rad), std::max(a, b), zc});
      }
      continue;
    }
    if (o.shape == ObstacleShape::bench || o.shape == ObstacleShape::fence) {
      // Issue 19: unions of boxes; the bounding circle holds a fence's end posts.
      const double reach = o.shape == ObstacleShape::fence ? o.post_width_m : 0.0;
      const double extent = 0.5 * std::hypot(o.size_m.x + reach, o.size_m.y);
      const double plane = g.base_height_m + g.slope.x * o.center_m.x + g.slope.y * o.center_m.y;
      double base = plane - wave_bound_m_ - (std::abs(g.slope.x) + std::abs(g.slope.y)) * extent - 0.01;
      if (!scene_.relief.empty()) base += relief_min_offset_m_;
      const double zc = ground_height_m(o.center_m.x, o.center_m.y);
      obstacle_.push_back({base, zc + o.size_m.z, std::cos(o.yaw_rad), std::sin(o.yaw_rad), extent, zc});
      continue;
    }
    const double extent = is_boxlike(o.shape) ? 0.5 * std::hypot(o.size_m.x, o.size_m.y) : o.radius_m;
    const double plane = g.base_height_m + g.slope.x * o.center_m.x + g.slope.y * o.center_m.y;
    double base = plane - wave_bound_m_ - (std::abs(g.slope.x) + std::abs(g.slope.y)) * extent - 0.01;
    if (!scene_.relief.empty()) base += relief_min_offset_m_;
    const double top =
        ground_height_m(o.center_m.x, o.center_m.y) + (is_boxlike(o.shape) ? o.size_m.z : o.height_m);
    obstacle_.push_back({base, top, std::cos(o.yaw_rad), std::sin(o.yaw_rad), extent, 0.0});
  }
  for (const auto& v : scene_.vegetation) {
    const double plane = g.base_height_m + g.slope.x * v.center_m.x + g.slope.y * v.center_m.y;
    vegetation_.push_back({std::cos(v.yaw_rad), std::sin(v.yaw_rad),
                           ground_height_m(v.center_m.x, v.center_m.y) - plane + v.height_m});
  }
  const CameraMount& cam = scene_.sensor.camera;
  pixel_rays_.resize(static_cast<std::size_t>(cam.width_px) * static_cast<std::size_t>(cam.height_px));
  for (int v = 0; v < cam.height_px; ++v) {
    for (int u = 0; u < cam.width_px; ++u) {
      pixel_rays_[static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width_px) +
                  static_cast<std::size_t>(u)] = pixel_ray(u, v).cast<float>();
    }
  }
  const Lighting& l = scene_.lighting;
  sun_dir_ = {std::cos(l.sun_elevation_rad) * std::cos(l.sun_azimuth_rad),
              std::cos(l.sun_elevation_rad) * std::sin(l.sun_azimuth_rad), std::sin(l.sun_elevation_rad)};
}

double World::wave_height(double x_m, double y_m) const noexcept {
  double h = 0.0;
  for (const auto& w : waves_)
    h += w.amplitude_m * std::sin(w.k_radpm * (w.cos_dir * x_m + w.sin_dir * y_m) + w.phase_rad);
  return h;
}

double World::base_height_m(double x_m, double y_m) const noexcept {
  const Ground& g = scene_.ground;
  return g.base_height_m + g.slope.x * x_m + g.slope.y * y_m + wave_height(x_m, y_m);
}

double World::ground_height_m(double x_m, double y_m) const noexcept {
  const double h = base_height_m(x_m, y_m);
  return scene_.relief.empty() ? h : h + relief_offset_m(x_m, y_m);
}

int World::relief_at(double x_m, double y_m) const noexcept {
  for (std::size_t i = scene_.relief.size(); i-- > 0;) {
    const PolygonIndex& b = relief_bounds_[i];
    if (x_m < b.min_x || x_m > b.max_x || y_m < b.min_y || y_m > b.max_y) continue;
    if (inside(scene_.relief[i].polygon, x_m, y_m)) return static_cast<int>(i);
  }
  return -1;
}

double World::relief_offset_m(double x_m, double y_m) const noexcept {
  const int i = relief_at(x_m, y_m);
  if (i < 0) return 0.0;
  const ReliefPlane& p = relief_plane_[static_cast<std::size_t>(i)];
  return p.c0_m + p.gx * x_m + p.gy * y_m;
}

double World::surface_height_m(double x_m, double y_m, int* obstacle) const noexcept {
  double h = ground_height_m(x_m, y_m);
  int which = -1;
  for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
    const Obstacle& ob = scene_.obstacles[i];
    const ObstacleCache& c = obstacle_[i];
    const double dx = x_m - ob.center_m.x;
    const double dy = y_m - ob.center_m.y;
    if (std::abs(dx) > c.radius_m || std::abs(dy) > c.radius_m) continue;
    double top = -std::numeric_limits<double>::infinity();
    if (is_round(ob.shape)) {
      if (dx * dx + dy * dy <= ob.radius_m * ob.radius_m) top = c.top_m;
    } else if (ob.shape == ObstacleShape::bench || ob.shape == ObstacleShape::fence) {
      top = parts_top_m(i, c.cos_yaw * dx + c.sin_yaw * dy, -c.sin_yaw * dx + c.cos_yaw * dy);
    } else if (ob.shape == ObstacleShape::rock && ob.irregularity > 0.0) {
      // The irregular rock's top: a cast straight down onto it.
      const Eigen::Vector3d from(x_m, y_m, c.top_m + 1.0);
      if (const auto hit = cast_obstacle(i, from, -Eigen::Vector3d::UnitZ(), c.top_m - c.base_m + 2.0))
        top = hit->point.z();
    } else {
      const double lx = c.cos_yaw * dx + c.sin_yaw * dy;
      const double ly = -c.sin_yaw * dx + c.cos_yaw * dy;
      if (is_boxlike(ob.shape)) {
        if (std::abs(lx) <= 0.5 * ob.size_m.x && std::abs(ly) <= 0.5 * ob.size_m.y) top = c.top_m;
      } else {
        const double a = 0.5 * ob.size_m.x;
        const double b = 0.5 * ob.size_m.y;
        const double q = 1.0 - (lx * lx) / (a * a) - (ly * ly) / (b * b);
        if (q >= 0.0) top = c.centre_z_m + ob.size_m.z * std::sqrt(q);
      }
    }
    if (top > h) {
      h = top;
      which = static_cast<int>(i);
    }
  }
  if (obstacle != nullptr) *obstacle = which;
  return h;
}

Eigen::Vector3d World::ground_normal(double x_m, double y_m) const noexcept {
  const Ground& g = scene_.ground;
  double gx = g.slope.x;
  double gy = g.slope.y;
  for (const auto& w : waves_) {
    const double d =
        w.amplitude_m * w.k_radpm * std::cos(w.k_radpm * (w.cos_dir * x_m + w.sin_dir * y_m) + w.phase_rad);
    gx += d * w.cos_dir;
    gy += d * w.sin_dir;
  }
  if (!scene_.relief.empty()) {
    const int i = relief_at(x_m, y_m);
    if (i >= 0) {
      gx += relief_plane_[static_cast<std::size_t>(i)].gx;
      gy += relief_plane_[static_cast<std::size_t>(i)].gy;
    }
  }
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

TerrainClass World::ground_material(double x_m, double y_m) const noexcept {
  // Relief paints with crisp edges: its material changes where its geometry does.
  if (!scene_.relief.empty()) {
    const int i = relief_at(x_m, y_m);
    if (i >= 0 && scene_.relief[static_cast<std::size_t>(i)].material != TerrainClass::unknown) {
      return scene_.relief[static_cast<std::size_t>(i)].material;
    }
  }
  const double r = scene_.ground.edge_roughness_m;
  if (r > 0.0) {
    // Boundaries wander: look the material up at a point displaced by smooth noise.
    x_m += r * (2.0 * detail::value_noise(x_m * 4.0, y_m * 4.0, scene_.seed ^ 0xED6EULL) - 1.0);
    y_m += r * (2.0 * detail::value_noise(x_m * 4.0, y_m * 4.0, scene_.seed ^ 0xED6FULL) - 1.0);
  }
  for (std::size_t i = scene_.patches.size(); i-- > 0;) {
    const PolygonIndex& b = patch_bounds_[i];
    if (x_m < b.min_x || x_m > b.max_x || y_m < b.min_y || y_m > b.max_y) continue;
    if (inside(scene_.patches[i].polygon, x_m, y_m)) return scene_.patches[i].material;
  }
  return scene_.ground.default_material;
}

std::optional<Hit> World::cast_ground(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double max_s) const noexcept {
  if (!scene_.relief.empty()) return cast_relief(o, d, max_s);
  const auto root = march(o, d, 0.0, max_s, 0.0, 0.0);
  if (!root) return std::nullopt;
  Hit hit;
  hit.range_m = *root;
  hit.point = o + *root * d;
  hit.normal = ground_normal(hit.point.x(), hit.point.y());
  hit.material = ground_material(hit.point.x(), hit.point.y());
  return hit;
}

// Relief makes the ground piecewise: between the points where the ray's x/y crosses a
// relief edge, the ground is the base height field plus one relief plane (linear along the
// ray), marched as above. Where the ray enters a piece whose ground is above it, it hits
// that piece's vertical face (a kerb's riser) at the crossing; a piece lower than the ray's
// path is simply not reached until the ray comes down into it (the shadow inside a hole).
// O(crossings * relief edges) per ray; no allocation.
std::optional<Hit> World::cast_relief(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double max_s) const noexcept {
  const double x_lo = std::min(o.x(), o.x() + max_s * d.x()), x_hi = std::max(o.x(), o.x() + max_s * d.x());
  const double y_lo = std::min(o.y(), o.y() + max_s * d.y()), y_hi = std::max(o.y(), o.y() + max_s * d.y());
  double s = 0.0;
  Eigen::Vector2d edge_normal = Eigen::Vector2d::Zero();  // of the edge crossed at s
  for (int piece = 0; piece < 65536; ++piece) {
    // The next crossing after s.
    double s_next = max_s;
    Eigen::Vector2d next_normal = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < scene_.relief.size(); ++i) {
      const PolygonIndex& b = relief_bounds_[i];
      if (x_hi < b.min_x || x_lo > b.max_x || y_hi < b.min_y || y_lo > b.max_y) continue;
      const auto& poly = scene_.relief[i].polygon;
      for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) {
        const double ex = poly[k].x - poly[j].x;
        const double ey = poly[k].y - poly[j].y;
        const double denom = d.x() * ey - d.y() * ex;
        if (std::abs(denom) < 1e-15) continue;  // parallel: the neighbouring edges cross
        const double ax = poly[j].x - o.x();
        const double ay = poly[j].y - o.y();
        const double t = (ax * ey - ay * ex) / denom;
        const double u = (ax * d.y() - ay * d.x()) / denom;
        if (u < 0.0 || u > 1.0 || t <= s + 1e-9 || t >= s_next) continue;
        s_next = t;
        next_normal = Eigen::Vector2d(ey, -ex).normalized();
      }
    }
    // The piece [s, s_next]: its relief plane, along the ray.
    const Eigen::Vector3d mid = o + 0.5 * (s + s_next) * d;
    const int r = relief_at(mid.x(), mid.y());
    double c0 = 0.0;
    double c1 = 0.0;
    if (r >= 0) {
      const ReliefPlane& p = relief_plane_[static_cast<std::size_t>(r)];
      c0 = p.c0_m + p.gx * o.x() + p.gy * o.y();
      c1 = p.gx * d.x() + p.gy * d.y();
    }
    if (piece > 0) {
      const Eigen::Vector3d at = o + s * d;
      if (at.z() < base_height_m(at.x(), at.y()) + c0 + c1 * s) {
        // Below this piece's ground where it begins: the face at the crossing.
        Hit hit;
        hit.range_m = s;
        hit.point = at;
        hit.normal = Eigen::Vector3d(edge_normal.x(), edge_normal.y(), 0.0);
        const Eigen::Vector3d ahead = o + (s + 1e-4) * d;
        hit.material = ground_material(ahead.x(), ahead.y());
        return hit;
      }
    }
    if (const auto root = march(o, d, s, s_next, c0, c1)) {
      Hit hit;
      hit.range_m = *root;
      hit.point = o + *root * d;
      hit.normal = ground_normal(hit.point.x(), hit.point.y());
      hit.material = ground_material(hit.point.x(), hit.point.y());
      return hit;
    }
    if (s_next >= max_s) return std::nullopt;
    s = s_next;
    edge_normal = next_normal;
  }
  return std::nullopt;
}

std::optional<double> World::march(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double s_begin,
                                   double s_end, double c0, double c1) const noexcept {
  const Ground& g = scene_.ground;
  const double a = wave_bound_m_;
  // f(s) = height of the ray above the ground = F0 + F1 s - waves(s); |waves| <= a.
  const double f0 = o.z() - (g.base_height_m + g.slope.x * o.x() + g.slope.y * o.y()) - c0;
  const double f1 = d.z() - (g.slope.x * d.x() + g.slope.y * d.y()) - c1;
  const double max_s = s_end;
  double s_lo = s_begin;
  double s_hi = max_s;
  if (f0 + f1 * s_begin > a) {
    if (f1 >= 0.0) return std::nullopt;
    s_lo = std::max(s_begin, (f0 - a) / -f1);
  }
  // Past s_hi the ray is below (or, rising, above) every wave; the margin covers rounding.
  if (f1 < 0.0)
    s_hi = std::min(s_hi, (f0 + a) / -f1 + 1e-6);
  else if (f1 > 0.0)
    s_hi = std::min(s_hi, (a - f0) / f1);
  if (s_lo > max_s || s_hi < s_lo) return std::nullopt;

  // Each wave along the ray: amplitude * sin(alpha + beta s).
  struct Term {
    double amp, alpha, beta;
  };
  std::array<Term, 16> terms{};
  std::size_t nterms = 0;
  for (const auto& w : waves_) {
    if (nterms == terms.size()) break;  // validate_scene allows at most 16
    terms[nterms++] = {w.amplitude_m, w.k_radpm * (w.cos_dir * o.x() + w.sin_dir * o.y()) + w.phase_rad,
                       w.k_radpm * (w.cos_dir * d.x() + w.sin_dir * d.y())};
  }
  auto f = [&](double s) {
    double h = f0 + f1 * s;
    for (std::size_t i = 0; i < nterms; ++i) h -= terms[i].amp * std::sin(terms[i].alpha + terms[i].beta * s);
    return h;
  };
  // Lipschitz bound of f: no root within f(s) / lipschitz of a point where f(s) > 0.
  const double lipschitz = std::abs(f1) + wave_slope_bound_ * std::hypot(d.x(), d.y()) + 1e-12;
  // At least 1 cm a step: two crossings 1 cm apart would need a wave far steeper than
  // validate_scene allows; the bracket is refined below anyway.
  constexpr double kMinStep = 1e-2;

  double s = s_lo;
  double fs = f(s);
  if (fs < 0.0) {
    if (s_lo == s_begin) return std::nullopt;  // the origin (or the piece's start) is under the ground
    fs = 0.0;
  }
  double s_next = s;
  double f_next = fs;
  bool bracketed = fs <= 1e-12;  // on the surface already (a plane met exactly at s_lo)
  for (int it = 0; it < 4096 && !bracketed; ++it) {
    if (s >= s_hi) return std::nullopt;
    s_next = std::min(s + std::max(fs / lipschitz, kMinStep), s_hi);
    f_next = f(s_next);
    if (f_next <= 0.0) {
      bracketed = true;
      break;
    }
    s = s_next;
    fs = f_next;
  }
  if (!bracketed) return std::nullopt;
  double root = s;
  if (fs > 1e-12) {
    // Illinois false position on [s, s_next] with f(s) > 0 >= f(s_next).
    double lo = s, flo = fs, hi = s_next, fhi = f_next;
    int side = 0;
    root = hi;
    for (int it = 0; it < 60; ++it) {
      root = (lo * fhi - hi * flo) / (fhi - flo);
      const double fr = f(root);
      if (std::abs(fr) < 1e-9 || hi - lo < 1e-7) break;
      if (fr > 0.0) {
        lo = root;
        flo = fr;
        if (side == 1) fhi *= 0.5;
        side = 1;
      } else {
        hi = root;
        fhi = fr;
        if (side == -1) flo *= 0.5;
        side = -1;
      }
    }
  }
  if (root > max_s) return std::nullopt;
  return root;
}

std::optional<Hit> World::cast_obstacle(std::size_t i, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        double max_s) const noexcept {
  const Obstacle& ob = scene_.obstacles[i];
  const double base = obstacle_[i].base_m;
  const double top = obstacle_[i].top_m;
  // Quick reject: the part of the ray inside the obstacle's z slab must come within its
  // bounding circle's square in x/y.
  double s0 = 0.0;
  double s1 = max_s;
  if (std::abs(d.z()) > 1e-12) {
    const double a = (base - o.z()) / d.z();
    const double b = (top - o.z()) / d.z();
    s0 = std::max(s0, std::min(a, b));
    s1 = std::min(s1, std::max(a, b));
  } else if (o.z() < base || o.z() > top) {
    return std::nullopt;
  }
  if (s1 < s0) return std::nullopt;
  const double reach = obstacle_[i].radius_m;
  const double xa = o.x() + s0 * d.x(), xb = o.x() + s1 * d.x();
  const double ya = o.y() + s0 * d.y(), yb = o.y() + s1 * d.y();
  if (std::max(xa, xb) < ob.center_m.x - reach || std::min(xa, xb) > ob.center_m.x + reach ||
      std::max(ya, yb) < ob.center_m.y - reach || std::min(ya, yb) > ob.center_m.y + reach)
    return std::nullopt;
  Hit hit;
  hit.obstacle = static_cast<int>(i);
  hit.material = ob.material;
  hit.surface = ob.surface;
  if (ob.shape == ObstacleShape::bench || ob.shape == ObstacleShape::fence) {
    const double c = obstacle_[i].cos_yaw;
    const double sn = obstacle_[i].sin_yaw;
    const Eigen::Vector3d lo_(c * (o.x() - ob.center_m.x) + sn * (o.y() - ob.center_m.y),
                              -sn * (o.x() - ob.center_m.x) + c * (o.y() - ob.center_m.y), o.z());
    const Eigen::Vector3d ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
    auto parts = cast_parts(i, lo_, ld, max_s);
    if (parts) parts->point = o + parts->range_m * d;
    return parts;
  }
  if (is_boxlike(ob.shape)) {
    const double c = obstacle_[i].cos_yaw;
    const double sn = obstacle_[i].sin_yaw;
    // Ray in the box frame (x along the box's yaw).
    const Eigen::Vector3d lo_(c * (o.x() - ob.center_m.x) + sn * (o.y() - ob.center_m.y),
                              -sn * (o.x() - ob.center_m.x) + c * (o.y() - ob.center_m.y), o.z());
    const Eigen::Vector3d ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
    const Eigen::Vector3d bmin(-0.5 * ob.size_m.x, -0.5 * ob.size_m.y, base);
    const Eigen::Vector3d bmax(0.5 * ob.size_m.x, 0.5 * ob.size_m.y, top);
    double t_enter = -std::numeric_limits<double>::infinity();
    double t_exit = std::numeric_limits<double>::infinity();
    int axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(ld[k]) < 1e-15) {
        if (lo_[k] < bmin[k] || lo_[k] > bmax[k]) return std::nullopt;
        continue;
      }
      double t1 = (bmin[k] - lo_[k]) / ld[k];
      double t2 = (bmax[k] - lo_[k]) / ld[k];
      if (t1 > t2) std::swap(t1, t2);
      if (t1 > t_enter) {
        t_enter = t1;
        axis = k;
      }
      t_exit = std::min(t_exit, t2);
    }
    if (axis < 0 || t_enter > t_exit || t_enter <= 0.0 || t_enter > max_s) return std::nullopt;
    Eigen::Vector3d ln = Eigen::Vector3d::Zero();
    ln[axis] = ld[axis] > 0.0 ? -1.0 : 1.0;
    hit.range_m = t_enter;
    hit.normal = {c * ln.x() - sn * ln.y(), sn * ln.x() + c * ln.y(), ln.z()};
  } else if (ob.shape == ObstacleShape::rock && ob.irregularity > 0.0) {
    const double c = obstacle_[i].cos_yaw;
    const double sn = obstacle_[i].sin_yaw;
    const Eigen::Vector3d p(c * (o.x() - ob.center_m.x) + sn * (o.y() - ob.center_m.y),
                            -sn * (o.x() - ob.center_m.x) + c * (o.y() - ob.center_m.y),
                            o.z() - obstacle_[i].centre_z_m);
    const Eigen::Vector3d ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
    auto rough = cast_rough_rock(i, p, ld, max_s);
    if (!rough) return std::nullopt;
    rough->point = o + rough->range_m * d;
    return rough;
  } else if (ob.shape == ObstacleShape::rock) {
    // The ellipsoid in its own frame, scaled to the unit sphere.
    const double c = obstacle_[i].cos_yaw;
    const double sn = obstacle_[i].sin_yaw;
    const Eigen::Vector3d axes(0.5 * ob.size_m.x, 0.5 * ob.size_m.y, ob.size_m.z);
    const Eigen::Vector3d p(c * (o.x() - ob.center_m.x) + sn * (o.y() - ob.center_m.y),
                            -sn * (o.x() - ob.center_m.x) + c * (o.y() - ob.center_m.y),
                            o.z() - obstacle_[i].centre_z_m);
    const Eigen::Vector3d ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
    const Eigen::Vector3d ps = p.cwiseQuotient(axes);
    const Eigen::Vector3d ds = ld.cwiseQuotient(axes);
    const double qa = ds.squaredNorm();
    const double qb = 2.0 * ps.dot(ds);
    const double qc = ps.squaredNorm() - 1.0;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0 || qa <= 0.0) return std::nullopt;
    const double t = (-qb - std::sqrt(disc)) / (2.0 * qa);
    if (!(t > 0.0) || t > max_s) return std::nullopt;
    const Eigen::Vector3d q = p + t * ld;
    const Eigen::Vector3d ln(q.x() / (axes.x() * axes.x()), q.y() / (axes.y() * axes.y()),
                             q.z() / (axes.z() * axes.z()));
    hit.range_m = t;
    hit.normal = Eigen::Vector3d(c * ln.x() - sn * ln.y(), sn * ln.x() + c * ln.y(), ln.z()).normalized();
  } else {
    const double ox = o.x() - ob.center_m.x;
    const double oy = o.y() - ob.center_m.y;
    const double r = ob.radius_m;
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    const double qa = d.x() * d.x() + d.y() * d.y();
    if (qa > 1e-15) {
      const double qb = 2.0 * (ox * d.x() + oy * d.y());
      const double qc = ox * ox + oy * oy - r * r;
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc >= 0.0) {
        const double t = (-qb - std::sqrt(disc)) / (2.0 * qa);
        const double z = o.z() + t * d.z();
        if (t > 0.0 && z >= base && z <= top) {
          best = t;
          n = Eigen::Vector3d(ox + t * d.x(), oy + t * d.y(), 0.0) / r;
        }
      }
    }
    if (std::abs(d.z()) > 1e-15) {
      const double t = (top - o.z()) / d.z();
      const double x = ox + t * d.x();
      const double y = oy + t * d.y();
      if (t > 0.0 && t < best && x * x + y * y <= r * r && d.z() < 0.0) {
        best = t;
        n = Eigen::Vector3d::UnitZ();
      }
    }
    if (!(best <= max_s)) return std::nullopt;
    hit.range_m = best;
    hit.normal = n;
  }
  hit.point = o + hit.range_m * d;
  return hit;
}

namespace {

// A bench's or fence's parts: axis-aligned boxes in its frame (x along its yaw, y across, z
// world). A bench has up to 8; a fence its rails and posts, of which a ray tests only the
// posts it passes.
struct Box {
  Eigen::Vector3d lo, hi;
};

// The ray's entry into the box (slab test): its distance, and the axis and sign of the face it
// enters through; nullopt if it misses, starts inside or enters beyond max_s.
struct Entry {
  double t;
  int axis;
};
std::optional<Entry> enter(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                           double max_s) noexcept {
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return std::nullopt;
      continue;
    }
    double t1 = (b.lo[k] - o[k]) / d[k];
    double t2 = (b.hi[k] - o[k]) / d[k];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_enter) {
      t_enter = t1;
      axis = k;
    }
    t_exit = std::min(t_exit, t2);
  }
  if (axis < 0 || t_enter > t_exit || t_enter <= 0.0 || t_enter > max_s) return std::nullopt;
  return Entry{t_enter, axis};
}

// The bench's eight parts: the seat slab, four legs, the backrest panel and its two uprights
// (the last three only with a backrest). zc: the ground at its centre; base: below the ground.
std::size_t bench_parts(const Obstacle& ob, double zc, double base, std::array<Box, 8>& out) noexcept {
  const double hl = 0.5 * ob.length_m;
  const double hd = 0.5 * ob.depth_m;
  const double seat_top = zc + ob.seat_height_m;
  const double seat_bottom = seat_top - kBenchSeatThicknessM;
  const double w = 0.5 * kBenchLegWidthM;
  const double leg_x = hl - kBenchLegInsetM;
  const double leg_y = hd - 0.04;  // the legs' centres, 4 cm in from the front and back edges
  std::size_t n = 0;
  out[n++] = {{-hl, -hd, seat_bottom}, {hl, hd, seat_top}};
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      out[n++] = {{sx * leg_x - w, sy * leg_y - w, base}, {sx * leg_x + w, sy * leg_y + w, seat_bottom}};
    }
  }
  if (ob.backrest) {
    const double back = -hd + kBenchBackrestThicknessM;
    out[n++] = {{-hl, -hd, seat_top + kBenchBackrestGapM}, {hl, back, seat_top + kBenchBackrestTopM}};
    for (const double sx : {-1.0, 1.0}) {
      out[n++] = {{sx * leg_x - w, -hd, seat_top}, {sx * leg_x + w, back, seat_top + kBenchBackrestGapM}};
    }
  }
  return n;
}

// A fence's posts: evenly spaced, at most post_spacing_m apart, one at each end.
std::size_t fence_posts(const Obstacle& ob) noexcept {
  return static_cast<std::size_t>(std::ceil(ob.size_m.x / ob.post_spacing_m - 1e-9)) + 1U;
}
double fence_post_x(const Obstacle& ob, std::size_t k, std::size_t posts) noexcept {
  return -0.5 * ob.size_m.x + ob.size_m.x * static_cast<double>(k) / static_cast<double>(posts - 1U);
}
// Rail r's vertical centre over the ground at the centre: the top rail's top 1 cm under the
// posts' tops, the lowest rail's centre at a quarter of the height, the others evenly between.
double fence_rail_z(const Obstacle& ob, int r) noexcept {
  const double top = ob.height_m - 0.01 - 0.5 * kFenceRailHeightM;
  const double bottom = 0.25 * ob.height_m;
  return ob.rails > 1 ? top - (top - bottom) * r / (ob.rails - 1) : top;
}

}  // namespace

std::optional<Hit> World::cast_parts(std::size_t i, const Eigen::Vector3d& lo, const Eigen::Vector3d& ld,
                                     double max_s) const noexcept {
  const Obstacle& ob = scene_.obstacles[i];
  const ObstacleCache& cache = obstacle_[i];
  std::optional<Entry> best;
  double limit = max_s;
  const auto take = [&](const Box& b) {
    if (const auto e = enter(b, lo, ld, limit)) {
      best = e;
      limit = e->t;
    }
  };
  if (ob.shape == ObstacleShape::bench) {
    std::array<Box, 8> parts{};
    const std::size_t n = bench_parts(ob, cache.centre_z_m, cache.base_m, parts);
    for (std::size_t k = 0; k < n; ++k) take(parts[k]);
  } else {
    const double hl = 0.5 * ob.size_m.x;
    const double pw = 0.5 * ob.post_width_m;
    const double rt = 0.5 * ob.thickness_m;
    for (int r = 0; r < ob.rails; ++r) {
      const double z = cache.centre_z_m + fence_rail_z(ob, r);
      take({{-hl, -rt, z - 0.5 * kFenceRailHeightM}, {hl, rt, z + 0.5 * kFenceRailHeightM}});
    }
    // Only the posts the ray passes while within their line's width (|y| <= pw).
    double s0 = 0.0;
    double s1 = max_s;
    if (std::abs(ld.y()) > 1e-15) {
      const double a = (-pw - lo.y()) / ld.y();
      const double b = (pw - lo.y()) / ld.y();
      s0 = std::max(s0, std::min(a, b));
      s1 = std::min(s1, std::max(a, b));
    } else if (std::abs(lo.y()) > pw) {
      s1 = -1.0;
    }
    if (s1 >= s0) {
      const std::size_t posts = fence_posts(ob);
      const double step = ob.size_m.x / static_cast<double>(posts - 1U);
      const double xa = std::min(lo.x() + s0 * ld.x(), lo.x() + s1 * ld.x());
      const double xb = std::max(lo.x() + s0 * ld.x(), lo.x() + s1 * ld.x());
      const double ka = std::floor((xa + hl - pw) / step);
      const double kb = std::ceil((xb + hl + pw) / step);
      const auto first = static_cast<std::size_t>(std::clamp(ka, 0.0, static_cast<double>(posts - 1U)));
      const auto last = static_cast<std::size_t>(std::clamp(kb, 0.0, static_cast<double>(posts - 1U)));
      for (std::size_t k = first; k <= last; ++k) {
        const double x = fence_post_x(ob, k, posts);
        take({{x - pw, -pw, cache.base_m}, {x + pw, pw, cache.top_m}});
      }
    }
  }
  if (!best) return std::nullopt;
  Eigen::Vector3d ln = Eigen::Vector3d::Zero();
  ln[best->axis] = ld[best->axis] > 0.0 ? -1.0 : 1.0;
  Hit hit;
  hit.obstacle = static_cast<int>(i);
  hit.material = ob.material;
  hit.surface = ob.surface;
  hit.range_m = best->t;
  hit.normal = {cache.cos_yaw * ln.x() - cache.sin_yaw * ln.y(),
                cache.sin_yaw * ln.x() + cache.cos_yaw * ln.y(), ln.z()};
  return hit;
}

double World::parts_top_m(std::size_t i, double lx, double ly) const noexcept {
  const Obstacle& ob = scene_.obstacles[i];
  const ObstacleCache& cache = obstacle_[i];
  double top = -std::numeric_limits<double>::infinity();
  if (ob.shape == ObstacleShape::bench) {
    std::array<Box, 8> parts{};
    const std::size_t n = bench_parts(ob, cache.centre_z_m, cache.base_m, parts);
    for (std::size_t k = 0; k < n; ++k) {
      const Box& b = parts[k];
      if (lx >= b.lo.x() && lx <= b.hi.x() && ly >= b.lo.y() && ly <= b.hi.y()) top = std::max(top, b.hi.z());
    }
    return top;
  }
  const double hl = 0.5 * ob.size_m.x;
  const double pw = 0.5 * ob.post_width_m;
  if (ob.rails > 0 && std::abs(lx) <= hl && std::abs(ly) <= 0.5 * ob.thickness_m)
    top = cache.centre_z_m + fence_rail_z(ob, 0) + 0.5 * kFenceRailHeightM;
  if (std::abs(ly) <= pw) {
    const std::size_t posts = fence_posts(ob);
    const double step = ob.size_m.x / static_cast<double>(posts - 1U);
    const double k = std::clamp(std::round((lx + hl) / step), 0.0, static_cast<double>(posts - 1U));
    if (std::abs(lx - fence_post_x(ob, static_cast<std::size_t>(k), posts)) <= pw) top = cache.top_m;
  }
  return top;
}

double World::rock_perturbation(std::size_t i, const Eigen::Vector3d& u) const noexcept {
  if (i >= scene_.obstacles.size() || scene_.obstacles[i].shape != ObstacleShape::rock ||
      !(scene_.obstacles[i].irregularity > 0.0))
    return 0.0;
  double g = 0.0;
  for (std::size_t k = 0; k < kRockTerms; ++k) {
    const RockTerm& t = rock_terms_[kRockTerms * i + k];
    g += t.c * std::sin(t.f * (t.wx * u.x() + t.wy * u.y() + t.wz * u.z()) + t.phase);
  }
  return g;
}

double World::rock_field(std::size_t i, const Eigen::Vector3d& q) const noexcept {
  const double r = q.norm();
  if (!(r > 0.0)) return -1.0;
  return r - 1.0 - scene_.obstacles[i].irregularity * rock_perturbation(i, q / r);
}

Eigen::Vector3d World::rock_gradient(std::size_t i, const Eigen::Vector3d& q) const noexcept {
  const double r = q.norm();
  const Eigen::Vector3d u = q / r;
  Eigen::Vector3d grad_g = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < kRockTerms; ++k) {
    const RockTerm& t = rock_terms_[kRockTerms * i + k];
    const Eigen::Vector3d w(t.wx, t.wy, t.wz);
    grad_g += t.c * t.f * std::cos(t.f * w.dot(u) + t.phase) * w;
  }
  // d/dq g(q / |q|) = (I - u u^T) grad_g / |q|.
  const Eigen::Vector3d tangential = (grad_g - grad_g.dot(u) * u) / r;
  return u - scene_.obstacles[i].irregularity * tangential;
}

// An irregular rock (issue 15): in the rock's scaled frame (the ellipsoid's axes to 1) the
// surface is |q| = 1 + a g(q / |q|), a the irregularity, |g| <= 1, |grad g| <= G on the unit
// sphere. F(q) = |q| - 1 - a g is Lipschitz with 1 + a G / (1 - a) outside |q| = 1 - a (inside
// it F < 0), so marching the ray by F / (L |ds/dt|) from the bounding sphere |q| = 1 + a never
// steps over the surface; the bracketed root is refined by Illinois false position to 1e-12.
std::optional<Hit> World::cast_rough_rock(std::size_t i, const Eigen::Vector3d& p, const Eigen::Vector3d& ld,
                                          double max_s) const noexcept {
  const Obstacle& ob = scene_.obstacles[i];
  const double a = ob.irregularity;
  const Eigen::Vector3d axes(0.5 * ob.size_m.x, 0.5 * ob.size_m.y, ob.size_m.z);
  const Eigen::Vector3d ps = p.cwiseQuotient(axes);
  const Eigen::Vector3d ds = ld.cwiseQuotient(axes);
  const double qa = ds.squaredNorm();
  const double big = 1.0 + a;
  const double qb = 2.0 * ps.dot(ds);
  const double qc = ps.squaredNorm() - big * big;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0 || qa <= 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  double t = std::max(0.0, (-qb - root) / (2.0 * qa));
  const double t_end = std::min(max_s, (-qb + root) / (2.0 * qa));
  if (t > t_end) return std::nullopt;
  const auto f = [&](double tt) { return rock_field(i, ps + tt * ds); };
  const double lipschitz = std::sqrt(qa) * (1.0 + a * rock_lipschitz_[i] / (1.0 - a)) + 1e-12;
  double ft = f(t);
  if (ft < 0.0) return std::nullopt;  // the origin is inside the rock
  double t_next = t;
  double f_next = ft;
  bool bracketed = ft <= 1e-12;
  for (int it = 0; it < 4096 && !bracketed; ++it) {
    if (t >= t_end) return std::nullopt;
    t_next = std::min(t + std::max(ft / lipschitz, 1e-9), t_end);
    f_next = f(t_next);
    if (f_next <= 0.0) {
      bracketed = true;
      break;
    }
    t = t_next;
    ft = f_next;
  }
  if (!bracketed) return std::nullopt;
  double hit_t = t;
  if (ft > 1e-12) {
    double lo = t, flo = ft, hi = t_next, fhi = f_next;
    int side = 0;
    hit_t = hi;
    for (int it = 0; it < 100; ++it) {
      hit_t = (lo * fhi - hi * flo) / (fhi - flo);
      const double fr = f(hit_t);
      if (std::abs(fr) < 1e-12 || hi - lo < 1e-12) break;
      if (fr > 0.0) {
        lo = hit_t;
        flo = fr;
        if (side == 1) fhi *= 0.5;
        side = 1;
      } else {
        hi = hit_t;
        fhi = fr;
        if (side == -1) flo *= 0.5;
        side = -1;
      }
    }
  }
  if (!(hit_t > 0.0) || hit_t > max_s) return std::nullopt;
  const Eigen::Vector3d gq = rock_gradient(i, ps + hit_t * ds);
  const Eigen::Vector3d ln = gq.cwiseQuotient(axes);  // d/dp = d/dq / axes
  const double c = obstacle_[i].cos_yaw;
  const double sn = obstacle_[i].sin_yaw;
  Hit hit;
  hit.obstacle = static_cast<int>(i);
  hit.material = ob.material;
  hit.surface = ob.surface;
  hit.range_m = hit_t;
  hit.normal = Eigen::Vector3d(c * ln.x() - sn * ln.y(), sn * ln.x() + c * ln.y(), ln.z()).normalized();
  return hit;
}

std::optional<Span> World::vegetation_span(std::size_t j, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                           double max_s) const noexcept {
  if (j >= scene_.vegetation.size()) return std::nullopt;
  const Vegetation& v = scene_.vegetation[j];
  const VegetationCache& c = vegetation_[j];
  double s0 = 0.0;
  double s1 = max_s;
  const double ox = o.x() - v.center_m.x;
  const double oy = o.y() - v.center_m.y;
  if (v.shape == RegionShape::box) {
    const double lx = c.cos_yaw * ox + c.sin_yaw * oy;
    const double ly = -c.sin_yaw * ox + c.cos_yaw * oy;
    const double dx = c.cos_yaw * d.x() + c.sin_yaw * d.y();
    const double dy = -c.sin_yaw * d.x() + c.cos_yaw * d.y();
    const std::array<double, 2> lo{lx, ly}, dd{dx, dy}, half{0.5 * v.size_m.x, 0.5 * v.size_m.y};
    for (std::size_t k = 0; k < 2; ++k) {
      if (std::abs(dd[k]) < 1e-15) {
        if (std::abs(lo[k]) > half[k]) return std::nullopt;
        continue;
      }
      double t1 = (-half[k] - lo[k]) / dd[k];
      double t2 = (half[k] - lo[k]) / dd[k];
      if (t1 > t2) std::swap(t1, t2);
      s0 = std::max(s0, t1);
      s1 = std::min(s1, t2);
    }
  } else {
    const double qa = d.x() * d.x() + d.y() * d.y();
    const double qc = ox * ox + oy * oy - v.radius_m * v.radius_m;
    if (qa < 1e-15) {
      if (qc > 0.0) return std::nullopt;
    } else {
      const double qb = 2.0 * (ox * d.x() + oy * d.y());
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc < 0.0) return std::nullopt;
      const double root = std::sqrt(disc);
      s0 = std::max(s0, (-qb - root) / (2.0 * qa));
      s1 = std::min(s1, (-qb + root) / (2.0 * qa));
    }
  }
  // Below the top: h0 + h1 s <= 0, h the ray's height above the top plane.
  const Ground& g = scene_.ground;
  const double h0 = o.z() - (g.base_height_m + g.slope.x * o.x() + g.slope.y * o.y() + c.top_offset_m);
  const double h1 = d.z() - (g.slope.x * d.x() + g.slope.y * d.y());
  if (std::abs(h1) < 1e-15) {
    if (h0 > 0.0) return std::nullopt;
  } else if (h1 > 0.0) {
    s1 = std::min(s1, -h0 / h1);
  } else {
    s0 = std::max(s0, -h0 / h1);
  }
  if (!(s1 > s0)) return std::nullopt;
  return Span{s0, s1};
}

double World::transmittance(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            double range_m) const noexcept {
  double tau = 0.0;
  for (std::size_t j = 0; j < scene_.vegetation.size(); ++j) {
    if (const auto sp = vegetation_span(j, o, d, range_m))
      tau += scene_.vegetation[j].density_per_m * (sp->exit_m - sp->enter_m);
  }
  return std::exp(-tau);
}

// One laser step through vegetation (issue 15, docs/simulation.md "Vegetation"): in each
// volume the beam crosses before the surface it would hit, the depth of its first stem is
// exponential with mean 1 / density (Beer-Lambert); the nearest such stem inside its volume
// returns, with a random leaf orientation (cos incidence uniform), a coverage of the beam
// uniform in [min_coverage, 1] scaling the intensity, and a range scattered by stem_spread_m.
// One draw per volume crossed, from a stream of its own, so the draws do not depend on the
// outcome. Otherwise the surface behind returns as without vegetation.
void World::vegetation_return(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              const std::optional<Hit>& hit, double limit, Rng& veg, Rng& rng,
                              SimReturn& r) const noexcept {
  double best = std::numeric_limits<double>::infinity();
  int which = -1;
  const double reach = hit ? hit->range_m : limit;
  for (std::size_t j = 0; j < scene_.vegetation.size(); ++j) {
    const auto sp = vegetation_span(j, o, d, reach);
    if (!sp) continue;
    const double depth = -std::log(veg.uniform_pos()) / scene_.vegetation[j].density_per_m;
    const double s = sp->enter_m + depth;
    if (s < sp->exit_m && s < best) {
      best = s;
      which = static_cast<int>(j);
    }
  }
  if (which < 0) return;
  const Vegetation& v = scene_.vegetation[static_cast<std::size_t>(which)];
  const double incidence = std::acos(std::clamp(veg.uniform(), 0.0, 1.0));
  const double coverage = veg.uniform(v.min_coverage, 1.0);
  const double scatter = v.stem_spread_m * veg.normal();
  const LaserSample ls =
      sample_return(scene_.laser, scene_.laser.of(v.surface), best, incidence, rng, coverage, scatter);
  const Eigen::Vector3d p = o + best * d;
  r.range_mm_or_code = ls.range_mm_or_code;
  r.intensity = ls.intensity;
  r.truth = v.material;
  r.true_range_m = static_cast<float>(best);
  r.incidence_rad = static_cast<float>(incidence);
  r.x_m = static_cast<float>(p.x());
  r.y_m = static_cast<float>(p.y());
  r.z_m = static_cast<float>(p.z());
  r.kind = ReturnKind::soft;
  r.object = which;
  r.object_class = v.object_class;
}

std::optional<Hit> World::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               double max_range_m) const noexcept {
  const double len = direction.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  const Eigen::Vector3d d = direction / len;
  std::optional<Hit> best;
  double limit = max_range_m;
  for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
    if (auto h = cast_obstacle(i, origin, d, limit)) {
      limit = h->range_m;
      best = h;
    }
  }
  if (auto h = cast_ground(origin, d, limit)) best = h;
  if (best) {
    if (best->normal.dot(d) > 0.0) best->normal = -best->normal;
    best->incidence_rad = std::acos(std::clamp(-best->normal.dot(d), 0.0, 1.0));
  }
  return best;
}

Eigen::Isometry3d World::robot_pose(Nanoseconds t_ns) const noexcept {
  const RobotPath& r = scene_.robot;
  const double t = seconds(t_ns);
  const double yaw = r.heading_rad + r.yaw_rate_radps * t;
  double x = r.start_m.x;
  double y = r.start_m.y;
  if (std::abs(r.yaw_rate_radps) < 1e-9) {
    x += r.speed_mps * t * std::cos(r.heading_rad);
    y += r.speed_mps * t * std::sin(r.heading_rad);
  } else {
    const double radius = r.speed_mps / r.yaw_rate_radps;
    x += radius * (std::sin(yaw) - std::sin(r.heading_rad));
    y -= radius * (std::cos(yaw) - std::cos(r.heading_rad));
  }
  const double phase = kTwoPi * r.bobbing.frequency_hz * t;
  double ground = ground_height_m(x, y);
  if (!scene_.relief.empty()) {
    // The mean ground under the legs (kBodyLengthM), so a kerb lowers the body over a stride.
    ground = 0.0;
    for (int k = 0; k < 5; ++k) {
      const double along = kBodyLengthM * (static_cast<double>(k) / 4.0 - 0.5);
      ground += 0.2 * ground_height_m(x + along * std::cos(yaw), y + along * std::sin(yaw));
    }
  }
  const double z = ground + r.bobbing.amplitude_m * std::sin(phase);
  // Pitch leads the heave by a quarter step: the body rocks as the legs change over.
  const double pitch = r.bobbing.pitch_amplitude_rad * std::cos(phase);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(x, y, z));
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return pose;
}

double World::tilt_at_rad(Nanoseconds t_ns) const noexcept {
  const Tilt& tl = scene_.tilt;
  const double phase = std::fmod(seconds(t_ns) / tl.period_s, 1.0);
  const double p = phase < 0.0 ? phase + 1.0 : phase;
  const double w = tl.shape == TiltWaveShape::triangle ? (p < 0.5 ? 2.0 * p : 2.0 - 2.0 * p)
                                                       : 0.5 - 0.5 * std::cos(kTwoPi * p);
  return tl.min_rad + (tl.max_rad - tl.min_rad) * w;
}

Eigen::Isometry3d World::laser_pose(Nanoseconds t_ns, double tilt_rad) const noexcept {
  Eigen::Isometry3d pose = robot_pose(t_ns);
  pose.translate(to_eigen(scene_.sensor.tilt_axis_m));
  pose.rotate(Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()));
  pose.translate(to_eigen(scene_.sensor.laser_offset_m));
  return pose;
}

Eigen::Isometry3d World::camera_pose(Nanoseconds t_ns) const noexcept {
  const CameraMount& cam = scene_.sensor.camera;
  Eigen::Isometry3d pose = robot_pose(t_ns);
  pose.translate(to_eigen(cam.position_m));
  pose.rotate(rpy(cam.rpy_rad) * body_from_optical());
  return pose;
}

Status World::scan(Nanoseconds t_ns, float tilt_rad, std::span<SimReturn> out,
                   const ScanGeometry& geometry) const noexcept {
  if (out.size() != geometry.step_count() || geometry.steps_per_rev == 0)
    return fail(Error::invalid_argument);
  Rng rng(scene_.seed, mix64(static_cast<std::uint64_t>(t_ns)) ^ 0x1A5E4ULL);
  // Vegetation's draws (issue 15) on a stream of their own, made only in scenes with some.
  Rng veg(scene_.seed, mix64(static_cast<std::uint64_t>(t_ns)) ^ 0x5E6E7A7EULL);
  const bool vegetation = !scene_.vegetation.empty();
  const Nanoseconds step_ns = geometry.step_period_ns();
  const double max_range = scene_.laser.max_range_m;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto step = static_cast<std::uint32_t>(geometry.first_step + i);
    const Nanoseconds dt_ns = static_cast<Nanoseconds>(i) * step_ns;
    const double tilt =
        static_cast<double>(tilt_rad) + geometry.tilt_rate_radps * static_cast<double>(dt_ns) * 1e-9;
    const Eigen::Isometry3d pose = laser_pose(t_ns + dt_ns, tilt);
    const double a = geometry.step_angle_rad(step);
    const Eigen::Vector3d dir = pose.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    SimReturn& r = out[i];
    const auto hit = cast(pose.translation(), dir, max_range + 0.5);
    if (vegetation) {
      r.kind = ReturnKind::none;
      vegetation_return(pose.translation(), dir.normalized(), hit, max_range + 0.5, veg, rng, r);
      if (r.kind == ReturnKind::soft) continue;
    }
    if (!hit) {
      r = SimReturn{kScipNoObject, 0, TerrainClass::unknown, kNaN, kNaN, kNaN, kNaN, kNaN};
      continue;
    }
    const LaserSample s =
        hit->surface == Surface::none
            ? sample_return(scene_.laser, hit->material, hit->range_m, hit->incidence_rad, rng)
            : sample_return(scene_.laser, scene_.laser.of(hit->surface), hit->range_m, hit->incidence_rad,
                            rng);
    r.range_mm_or_code = s.range_mm_or_code;
    r.intensity = s.intensity;
    r.truth = hit->material;
    r.true_range_m = static_cast<float>(hit->range_m);
    r.incidence_rad = static_cast<float>(hit->incidence_rad);
    r.x_m = static_cast<float>(hit->point.x());
    r.y_m = static_cast<float>(hit->point.y());
    r.z_m = static_cast<float>(hit->point.z());
    r.kind = hit->obstacle >= 0 ? ReturnKind::hard : ReturnKind::ground;
    r.object = hit->obstacle;
    r.object_class = hit->obstacle >= 0
                         ? scene_.obstacles[static_cast<std::size_t>(hit->obstacle)].object_class
                         : ObjectClass::unknown;
  }
  return ok();
}

std::optional<Eigen::Vector2d> World::project(const Eigen::Vector3d& point_world,
                                              Nanoseconds t_ns) const noexcept {
  const CameraMount& cam = scene_.sensor.camera;
  const Eigen::Vector3d p = camera_pose(t_ns).inverse() * point_world;
  if (p.z() <= 1e-6) return std::nullopt;
  const Eigen::Vector2d dn = distort_normalized(cam.distortion, {p.x() / p.z(), p.y() / p.z()});
  const Eigen::Vector2d px(cam.fx * dn.x() + cam.cx, cam.fy * dn.y() + cam.cy);
  if (px.x() < -0.5 || px.y() < -0.5 || px.x() > cam.width_px - 0.5 || px.y() > cam.height_px - 0.5)
    return std::nullopt;
  return px;
}

Eigen::Vector3d World::pixel_ray(double u, double v) const noexcept {
  const CameraMount& cam = scene_.sensor.camera;
  const Eigen::Vector2d n =
      undistort_normalized(cam.distortion, {(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy});
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

}  // namespace footing::sim::world
