// Test and benchmark fixture: one tilt sweep of a 2D laser nodding on a servo, ray cast
// against a ground surface and boxes, as scan lines x steps with the scan-matrix indices
// footing::geometry::scan_to_points gives (scan_index = line, step_index = the sensor's
// step). Used by tests/perception_obstacles and bench/obstacles (which adds this folder
// to its include path); not the simulator (sim/world), which is the bench's ground truth.
//
// Geometry: the scanner sits at `origin_m` (robot frame, x forward, z up); line k is
// pitched down by pitch_k (first_pitch_rad .. last_pitch_rad); step s looks at angle
// a_s = (s - centre_step) x step_rad in the scanner's plane, so its beam is
// (cos a cos p, sin a, -cos a sin p). Range noise is Gaussian along the beam.
//
// Boxes are axis-aligned. A solid box (hard obstacle) returns from its surface; a porous
// box (soft: grass, a bush) returns from a depth drawn from an exponential distribution of
// `density_per_m` past the point where the beam enters it, or lets the beam through to
// what is behind when that depth is beyond its far side.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "footing/core/point_cloud.hpp"

namespace footing::test {

enum class SweepTruth : std::uint8_t { ground = 0, soft = 1, hard = 2 };

struct SweepBox {
  Eigen::Vector3f min_m, max_m;
  bool porous = false;
  float density_per_m = 0.0F;  // porous only: mean hits per metre of beam inside
  float intensity = 3000.0F;
};

struct SweepSpec {
  Eigen::Vector3f origin_m{0.0F, 0.0F, 0.38F};
  int lines = 52;
  float first_pitch_rad = 0.09F;   // ~5 deg below the horizon: ground at ~4 m
  float last_pitch_rad = 0.80F;    // ~46 deg: ground at ~0.37 m
  int steps = 481;                 // +-60 deg at 0.25 deg
  float step_rad = 0.25F * 3.14159265F / 180.0F;
  int centre_step = 540;           // the UTM-30LX's front step
  float range_noise_m = 0.01F;
  float max_range_m = 30.0F;
  std::uint32_t seed = 7;
  // Ground height z(x, y), found by marching along the beam; empty: flat z = 0.
  std::function<float(float, float)> ground;
  std::vector<SweepBox> boxes;
};

struct Sweep {
  PointCloud cloud;
  std::vector<SweepTruth> truth;
};

inline bool ray_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const SweepBox& b, float& t_in,
                    float& t_out) {
  t_in = 0.0F;
  t_out = std::numeric_limits<float>::max();
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(d[k]) < 1e-9F) {
      if (o[k] < b.min_m[k] || o[k] > b.max_m[k]) return false;
      continue;
    }
    float t0 = (b.min_m[k] - o[k]) / d[k], t1 = (b.max_m[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out;
}

// The first crossing of z = ground(x, y) along the beam (1 cm marching, then bisection).
inline float ray_ground(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const SweepSpec& spec) {
  float prev_t = 0.0F;
  for (float t = 0.01F; t < spec.max_range_m; t += 0.01F) {
    const Eigen::Vector3f p = o + t * d;
    if (p.z() <= spec.ground(p.x(), p.y())) {
      float lo = prev_t, hi = t;
      for (int i = 0; i < 20; ++i) {
        const float mid = 0.5F * (lo + hi);
        const Eigen::Vector3f q = o + mid * d;
        (q.z() <= spec.ground(q.x(), q.y()) ? hi : lo) = mid;
      }
      return hi;
    }
    prev_t = t;
    if (d.z() >= 0.0F && p.z() > 3.0F) break;
  }
  return std::numeric_limits<float>::infinity();
}

inline Sweep make_sweep(const SweepSpec& spec) {
  Sweep out;
  const auto capacity = static_cast<std::size_t>(spec.lines) * static_cast<std::size_t>(spec.steps);
  out.cloud.reserve(capacity);
  out.truth.reserve(capacity);
  std::mt19937 rng(spec.seed);
  std::normal_distribution<float> noise(0.0F, spec.range_noise_m);
  std::uniform_real_distribution<float> u01(0.0F, 1.0F);
  const bool flat = !spec.ground;
  for (int line = 0; line < spec.lines; ++line) {
    const float p = spec.lines == 1 ? spec.first_pitch_rad
                                    : spec.first_pitch_rad + (spec.last_pitch_rad - spec.first_pitch_rad) *
                                                                 float(line) / float(spec.lines - 1);
    for (int s = 0; s < spec.steps; ++s) {
      const int step = spec.centre_step - spec.steps / 2 + s;
      const float a = float(step - spec.centre_step) * spec.step_rad;
      const Eigen::Vector3f d(std::cos(a) * std::cos(p), std::sin(a), -std::cos(a) * std::sin(p));
      float best_t = flat ? (d.z() < 0.0F ? -spec.origin_m.z() / d.z() : std::numeric_limits<float>::infinity())
                          : ray_ground(spec.origin_m, d, spec);
      SweepTruth truth = SweepTruth::ground;
      float intensity = 2000.0F;
      for (const SweepBox& b : spec.boxes) {
        float t_in = 0.0F, t_out = 0.0F;
        if (!ray_box(spec.origin_m, d, b, t_in, t_out) || t_in >= best_t) continue;
        float t = t_in;
        if (b.porous) {
          const float depth = -std::log(std::max(u01(rng), 1e-6F)) / b.density_per_m;
          if (t_in + depth > std::min(t_out, best_t)) continue;  // passes through
          t = t_in + depth;
        }
        best_t = t;
        truth = b.porous ? SweepTruth::soft : SweepTruth::hard;
        intensity = b.intensity;
      }
      if (!(best_t < spec.max_range_m)) continue;  // no return: a missing cell
      const float r = best_t + noise(rng);
      const Eigen::Vector3f q = spec.origin_m + r * d;
      Point pt;
      pt.x_m = q.x();
      pt.y_m = q.y();
      pt.z_m = q.z();
      pt.range_m = r;
      pt.intensity = intensity * (1.0F + 0.05F * noise(rng) / std::max(spec.range_noise_m, 1e-6F));
      pt.scan_index = static_cast<std::uint32_t>(line);
      pt.step_index = static_cast<std::uint16_t>(step);
      pt.tilt_rad = p;
      out.cloud.push_back(pt);
      out.truth.push_back(truth);
    }
  }
  return out;
}

// The benchmark's scene: flat ground with 1 cm range noise, three hard boxes (a rock, a
// post, a wall segment) and two porous ones (tall grass, a bush); the nod goes from 8.6 deg
// above the horizon (tall things) to 46 deg below (0.37 m ahead), 60 lines: ~25,000 returns.
inline SweepSpec obstacle_scene() {
  SweepSpec s;
  s.lines = 60;
  s.first_pitch_rad = -0.15F;
  s.last_pitch_rad = 0.80F;
  s.boxes.push_back({{1.2F, -0.6F, 0.0F}, {1.5F, -0.3F, 0.25F}, false, 0.0F, 3500.0F});    // rock
  s.boxes.push_back({{2.0F, 0.5F, 0.0F}, {2.08F, 0.58F, 1.0F}, false, 0.0F, 4000.0F});     // post
  s.boxes.push_back({{2.5F, -1.6F, 0.0F}, {2.7F, -0.9F, 0.6F}, false, 0.0F, 3000.0F});     // wall
  s.boxes.push_back({{0.9F, 0.2F, 0.0F}, {1.5F, 0.9F, 0.45F}, true, 12.0F, 1500.0F});      // grass
  s.boxes.push_back({{3.0F, -0.4F, 0.0F}, {3.5F, 0.2F, 0.7F}, true, 6.0F, 1200.0F});       // bush
  return s;
}

}  // namespace footing::test
