// Synthetic laser scans for the terrain-map tests: points on a surface z = f(x, y) seen
// from a scanner 0.38 m up at the robot origin (the robot's geometry, docs/simulation.md),
// each with a vertical error drawn from the map's own noise model, truncated at 2 sigma
// so the Mahalanobis gate never rejects a true point (tests of the gate add their own).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "footing/core/point_cloud.hpp"
#include "footing/mapping/terrain_map.hpp"

namespace footing::mapping::test {

inline constexpr float kSensorHeight_m = 0.38F;
inline constexpr float kNoReturn = std::numeric_limits<float>::quiet_NaN();

struct SurfaceScanner {
  explicit SurfaceScanner(std::uint32_t seed = 1) : rng(seed) { cloud.reserve(200'000); }

  ScanInput input(const Eigen::Isometry3f& odom_from_robot = Eigen::Isometry3f::Identity()) {
    ScanInput in;
    in.cloud = &cloud;
    in.odom_from_robot = odom_from_robot;
    in.sensor_origin_robot_m = Eigen::Vector3f(0.0F, 0.0F, kSensorHeight_m);
    in.tilt_pivot_robot_m = in.sensor_origin_robot_m;
    in.labels = labels.empty() ? nullptr : labels.data();
    in.confidence = confidence.empty() ? nullptr : confidence.data();
    return in;
  }

  // The vertical sigma the map will assign to a point at (x, y, z) (robot at the origin).
  [[nodiscard]] float sigma(const TerrainMapConfig& c, float x, float y, float z) const {
    PointGeometry g;
    g.point_m = Eigen::Vector3f(x, y, z);
    g.sensor_origin_m = Eigen::Vector3f(0.0F, 0.0F, kSensorHeight_m);
    g.tilt_axis = Eigen::Vector3f::UnitY();
    g.tilt_pivot_m = g.sensor_origin_m;
    g.robot_origin_m = Eigen::Vector3f::Zero();
    return std::sqrt(point_height_variance(c.noise, PoseHeightCovariance{}, g));
  }

  // Fills the cloud with one point every spacing_m over the rectangle; f returns the
  // surface height or kNoReturn. label (optional) gives each point's class.
  void scan(const TerrainMapConfig& c, const std::function<float(float, float)>& f, float x0, float x1,
            float y0, float y1, float spacing_m, Nanoseconds stamp_ns,
            const std::function<TerrainClass(float, float)>& label = {}) {
    cloud.clear();
    labels.clear();
    confidence.clear();
    std::normal_distribution<float> n01(0.0F, 1.0F);
    // Integer loops: sample positions (ix + 0.5) * spacing do not drift onto cell edges.
    const int nx = static_cast<int>(std::lround((x1 - x0) / spacing_m));
    const int ny = static_cast<int>(std::lround((y1 - y0) / spacing_m));
    for (int ix = 0; ix < nx; ++ix) {
      for (int iy = 0; iy < ny; ++iy) {
        const float x = x0 + (static_cast<float>(ix) + 0.5F) * spacing_m;
        const float y = y0 + (static_cast<float>(iy) + 0.5F) * spacing_m;
        const float z = f(x, y);
        if (std::isnan(z)) continue;
        float e = n01(rng);
        while (std::abs(e) > 2.0F) e = n01(rng);
        Point p;
        p.x_m = x;
        p.y_m = y;
        p.z_m = z + e * sigma(c, x, y, z);
        p.stamp_ns = stamp_ns;
        cloud.push_back(p);
        if (label) {
          labels.push_back(label(x, y));
          confidence.push_back(0.9F);
        }
      }
    }
  }

  std::mt19937 rng;
  PointCloud cloud;
  std::vector<TerrainClass> labels;
  std::vector<float> confidence;
};

inline float flat(float, float) {
  return 0.0F;
}

}  // namespace footing::mapping::test
