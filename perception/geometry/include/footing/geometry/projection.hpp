// Projection of laser points into the camera image with occlusion handling: a point
// hidden behind a nearer point at the same pixel does not get that pixel.
//
// A depth buffer per pixel holds the nearest depth projected since begin_frame(); a point
// is visible when its depth is within occlusion_margin of that nearest depth (points of one
// surface that share a pixel are all visible). Streaming use: begin_frame() when a new
// image arrives, then project() each scan line's points as they come: a line is tested
// against every point projected since begin_frame(), including its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/error.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"

namespace footing::geometry {

// Pixel of a point: row-major pixel index y*width + x, or one of these.
inline constexpr std::int32_t kBehindCamera = -1;
inline constexpr std::int32_t kOutsideImage = -2;
inline constexpr std::int32_t kOccluded = -3;

struct ProjectionCounts {
  std::size_t visible = 0;
  std::size_t behind_camera = 0;
  std::size_t outside_image = 0;
  std::size_t occluded = 0;
};

struct OcclusionMargin {
  float absolute_m = 0.05F;  // depth slack for points of one surface
  float relative = 0.02F;    // plus this fraction of the nearest depth
};

class PointProjector {
 public:
  // Allocates a depth buffer for the camera's image and a depth scratch of max_points.
  PointProjector(const CameraModel& camera, std::size_t max_points);

  // Forgets every depth seen so far (O(1): a generation counter, not a clear).
  void begin_frame() noexcept;

  // Projects cloud points [first, first + count) seen through camera_from_robot, writing
  // each point's pixel (or kBehindCamera / kOutsideImage / kOccluded) into
  // pixel_of_point[first..first+count). Never allocates. O(count).
  // invalid_argument when the range is outside the cloud or pixel_of_point is shorter
  // than the cloud; capacity_exceeded when count > max_points.
  Result<ProjectionCounts> project(const PointCloud& cloud, std::size_t first, std::size_t count,
                                   const Eigen::Isometry3f& camera_from_robot,
                                   std::span<std::int32_t> pixel_of_point,
                                   OcclusionMargin margin = {}) noexcept;

  [[nodiscard]] const CameraModel& camera() const noexcept { return camera_; }

 private:
  CameraModel camera_;
  std::vector<float> nearest_m_;             // per pixel
  std::vector<std::uint32_t> generation_;    // per pixel: nearest_m_ valid when == generation
  std::vector<float> depth_m_;               // per projected point of one call
  std::uint32_t current_ = 1;
};

}  // namespace footing::geometry
