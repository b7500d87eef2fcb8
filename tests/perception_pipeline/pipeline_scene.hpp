// A synthetic scene for the pipeline tests: a 64x48 pinhole camera at the robot origin
// looking along robot x at a wall 3 m ahead; the wall's left half (robot y > 0) is green
// "grass" with laser intensity 1000, the right half grey "concrete" with 3000. The laser
// sweeps it in kLines scan lines of kSteps steps.
#pragma once

#include <cmath>
#include <span>

#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/pipeline/segment_classifier.hpp"

namespace footing::pipeline::test {

inline constexpr int kLines = 24;
inline constexpr int kSteps = 40;

inline geometry::CameraModel scene_camera() {
  geometry::CameraIntrinsics in;
  in.width_px = 64;
  in.height_px = 48;
  in.fx_px = in.fy_px = 40.0;
  in.cx_px = 31.5;
  in.cy_px = 23.5;
  return geometry::CameraModel::create(in).value();
}

// Camera z = robot x, camera x = -robot y, camera y = -robot z.
inline Eigen::Isometry3f camera_from_robot() {
  Eigen::Matrix3f r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = r;
  return t;
}

inline ImageRgb8 scene_image() {
  ImageRgb8 img;
  img.resize(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      auto* p = img.pixel(x, y);
      const bool grass = x < 32;
      p[0] = grass ? 40 : 150;
      p[1] = grass ? 180 : 150;
      p[2] = grass ? 40 : 150;
    }
  return img;
}

// One scan line (line index `line`) of points on the wall.
inline Point scene_point(int line, int step) {
  Point p;
  p.x_m = 3.0F;
  p.y_m = 2.2F * (0.5F - (static_cast<float>(step) + 0.5F) / kSteps);
  p.z_m = 1.6F * (0.5F - (static_cast<float>(line) + 0.5F) / kLines);
  p.range_m = std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m);
  p.intensity = p.y_m > 0.0F ? 1000.0F : 3000.0F;
  p.scan_index = static_cast<std::uint32_t>(line);
  p.step_index = static_cast<std::uint16_t>(step);
  return p;
}

inline PointCloud scene_line(int line) {
  PointCloud c;
  c.reserve(kSteps);
  for (int s = 0; s < kSteps; ++s) c.push_back(scene_point(line, s));
  return c;
}

inline PointCloud scene_sweep() {
  PointCloud c;
  c.reserve(kLines * kSteps);
  for (int l = 0; l < kLines; ++l)
    for (int s = 0; s < kSteps; ++s) c.push_back(scene_point(l, s));
  return c;
}

// Mean intensity below 2000: grass, else concrete; confidence = points seen.
struct ThresholdClassifier final : SegmentClassifier {
  int calls = 0;
  SegmentVerdict classify(std::span<const float> range_m, std::span<const float> intensity) noexcept override {
    ++calls;
    float sum = 0.0F;
    for (float v : intensity) sum += v;
    (void)range_m;
    const float mean = sum / static_cast<float>(intensity.size());
    return {mean < 2000.0F ? TerrainClass::grass : TerrainClass::concrete,
            static_cast<float>(intensity.size())};
  }
};

}  // namespace footing::pipeline::test
