// A synthetic site for the localisation tests and benchmark (shared, so both judge the
// same scene): 16 m x 10 m of grass with patches of sand, concrete and metal (1..2.5 m,
// drawn from a fixed seed, so the layout is not periodic) and boxes 0.3 m high beside the
// robot's path (0.4..0.9 m from it, where the laser's look-ahead sees them), as a test
// track with lawn, paths and kerbs. The saved map is the site at its cell centres as an
// earlier run would have mapped it: every cell observed (variance (1 cm)^2), the true
// class at 0.85 and the others at 0.05. The robot walks a loop of waypoints in steps of
// 0.25 m (turning on the spot at corners, 0.4 rad a step, as a legged robot does); its
// odometry is the true increment with 5 % scale noise and yaw noise (odometry()); what it
// sees after each step is a 16 x 16 grid of cells 0.12 m apart, 0.5..2.3 m ahead and
// +-0.9 m beside it (the tilting laser's footprint, subsampled: a sweep covers about
// 2,000 map cells of 4 cm), each labelled as a classifier would (the true class 90 % of
// the time, probability 0.8 on its pick) with the site's height plus 1 cm noise.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "footing/localisation/particle_filter.hpp"
#include "footing/localisation/saved_map.hpp"

namespace footing::localisation::test_site {

inline constexpr float kWidthM = 16.0F, kHeightM = 10.0F, kCellM = 0.05F;
inline constexpr float kBoxHeightM = 0.3F;

struct Rect {
  float x0, y0, x1, y1;
  bool contains(float x, float y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};
struct Patch {
  Rect r;
  int material;  // 0 grass, 1 sand, 2 concrete, 3 metal
};

inline const std::vector<std::array<float, 2>>& waypoints() {
  static const std::vector<std::array<float, 2>> w = {{2.0F, 2.0F}, {14.0F, 2.0F}, {14.0F, 8.0F},
                                                      {3.0F, 8.0F}, {3.0F, 4.5F},  {11.0F, 4.5F}};
  return w;
}

// A uniform float in [0, 1) from mt19937's raw output (the standard fixes mt19937's
// sequence, not uniform_real_distribution's).
inline float unit(std::mt19937& g) {
  return float(g() >> 8) * (1.0F / 16777216.0F);
}

inline float distance_to_path(float x, float y) {
  float best = 1e9F;
  const auto& w = waypoints();
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const float ax = w[i][0], ay = w[i][1], bx = w[i + 1][0], by = w[i + 1][1];
    const float dx = bx - ax, dy = by - ay;
    const float t = std::clamp(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0.0F, 1.0F);
    best = std::min(best, std::hypot(x - ax - t * dx, y - ay - t * dy));
  }
  return best;
}

struct Site {
  bool terrain = true;  // patches (else all grass)
  bool boxes = true;    // boxes (else flat)
  std::vector<Patch> patches;
  std::vector<Rect> box;

  explicit Site(bool with_terrain, bool with_boxes) : terrain(with_terrain), boxes(with_boxes) {
    std::mt19937 g(2003);
    if (terrain) {
      for (int i = 0; i < 28; ++i) {
        const float w = 1.0F + 1.5F * unit(g), h = 1.0F + 1.5F * unit(g);
        const float x = unit(g) * (kWidthM - w), y = unit(g) * (kHeightM - h);
        patches.push_back(Patch{Rect{x, y, x + w, y + h}, 1 + int(g() % 3)});
      }
    }
    if (boxes) {
      while (box.size() < 30) {
        const float s = 0.3F + 0.3F * unit(g);
        const float x = 0.5F + unit(g) * (kWidthM - 1.0F - s), y = 0.5F + unit(g) * (kHeightM - 1.0F - s);
        const float d = distance_to_path(x + 0.5F * s, y + 0.5F * s);
        if (d < 0.4F + 0.5F * s || d > 0.9F + 0.5F * s) continue;
        box.push_back(Rect{x, y, x + s, y + s});
      }
    }
  }

  int material_at(float x, float y) const {
    int m = 0;
    for (const Patch& p : patches) {
      if (p.r.contains(x, y)) m = p.material;  // later patches lie on top
    }
    return m;
  }
  float elevation_at(float x, float y) const {
    for (const Rect& b : box) {
      if (b.contains(x, y)) return kBoxHeightM;
    }
    return 0.0F;
  }

  SavedMap saved_map() const {
    SavedMap m;
    m.cell_m = kCellM;
    m.resize(std::uint32_t(std::lround(kWidthM / kCellM)), std::uint32_t(std::lround(kHeightM / kCellM)));
    m.note = "synthetic site (tests/perception_localisation/synthetic_site.hpp)";
    for (std::uint32_t iy = 0; iy < m.height; ++iy) {
      for (std::uint32_t ix = 0; ix < m.width; ++ix) {
        const float x = (float(ix) + 0.5F) * kCellM, y = (float(iy) + 0.5F) * kCellM;
        const std::size_t i = m.index(ix, iy);
        m.flags[i] = kCellObserved | kCellLabelled;
        m.elevation_m[i] = elevation_at(x, y);
        m.variance_m2[i] = 1e-4F;
        m.probability[i] = {0.05F, 0.05F, 0.05F, 0.05F};
        m.probability[i][std::size_t(material_at(x, y))] = 0.85F;
      }
    }
    return m;
  }

  // What the robot sees at a pose: side x side cells over the same footprint (16: 0.12 m
  // apart).
  void observe(const Pose2& pose, std::mt19937& g, std::vector<ObservedCell>& out, int side = 16) const {
    out.clear();
    const float c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const float step = 1.8F / float(side - 1);
    std::normal_distribution<float> noise(0.0F, 0.01F);
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        ObservedCell o;
        o.x_m = 0.5F + step * float(i);
        o.y_m = -0.9F + step * float(j);
        const float wx = pose.x_m + c * o.x_m - s * o.y_m, wy = pose.y_m + s * o.x_m + c * o.y_m;
        int m = material_at(wx, wy);
        if (unit(g) >= 0.9F) m = (m + 1 + int(g() % 3)) % 4;  // the classifier's error
        o.probability = {0.2F / 3.0F, 0.2F / 3.0F, 0.2F / 3.0F, 0.2F / 3.0F};
        o.probability[std::size_t(m)] = 0.8F;
        o.height_m = elevation_at(wx, wy) + noise(g);
        out.push_back(o);
      }
    }
  }
};

// The true poses of the walk: from the first waypoint facing the second, 0.25 m steps,
// turns on the spot of at most 0.4 rad.
inline std::vector<Pose2> path() {
  std::vector<Pose2> p;
  const auto& w = waypoints();
  Pose2 cur{w[0][0], w[0][1], std::atan2(w[1][1] - w[0][1], w[1][0] - w[0][0])};
  p.push_back(cur);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const float heading = std::atan2(w[i][1] - cur.y_m, w[i][0] - cur.x_m);
    for (;;) {
      const float d = std::remainder(heading - cur.yaw_rad, 2.0F * std::numbers::pi_v<float>);
      if (std::abs(d) < 1e-4F) break;
      cur.yaw_rad += std::clamp(d, -0.4F, 0.4F);
      p.push_back(cur);
    }
    cur.yaw_rad = heading;
    for (;;) {
      const float dx = w[i][0] - cur.x_m, dy = w[i][1] - cur.y_m, d = std::hypot(dx, dy);
      if (d < 1e-4F) break;
      const float step = std::min(d, 0.25F);
      cur.x_m += step * dx / d;
      cur.y_m += step * dy / d;
      p.push_back(cur);
    }
  }
  return p;
}

// The odometry's increment for the true step a -> b: the true one with noise.
inline OdometryIncrement odometry(const Pose2& a, const Pose2& b, std::mt19937& g) {
  const float c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  const float dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  OdometryIncrement u{c * dx + s * dy, -s * dx + c * dy,
                      std::remainder(b.yaw_rad - a.yaw_rad, 2.0F * std::numbers::pi_v<float>)};
  std::normal_distribution<float> n(0.0F, 1.0F);
  const float d = std::hypot(u.dx_m, u.dy_m);
  u.dx_m *= 1.0F + 0.05F * n(g);
  u.dy_m += 0.03F * d * n(g);
  u.dyaw_rad += 0.05F * std::abs(u.dyaw_rad) * n(g) + 0.02F * d * n(g);
  return u;
}

}  // namespace footing::localisation::test_site
