#include "footing/geometry/projection.hpp"

#include <algorithm>
#include <cmath>

namespace footing::geometry {

PointProjector::PointProjector(const CameraModel& camera, std::size_t max_points)
    : camera_(camera),
      nearest_m_(static_cast<std::size_t>(camera.width_px()) * static_cast<std::size_t>(camera.height_px())),
      generation_(nearest_m_.size(), 0U),
      depth_m_(max_points) {}

void PointProjector::begin_frame() noexcept {
  ++current_;
  if (current_ == 0) {  // wrapped after 2^32 frames: make every stale entry invalid once
    std::fill(generation_.begin(), generation_.end(), 0U);
    current_ = 1;
  }
}

Result<ProjectionCounts> PointProjector::project(const PointCloud& cloud, std::size_t first,
                                                 std::size_t count,
                                                 const Eigen::Isometry3f& camera_from_robot,
                                                 std::span<std::int32_t> pixel_of_point,
                                                 OcclusionMargin margin) noexcept {
  if (first > cloud.size() || count > cloud.size() - first || pixel_of_point.size() < cloud.size()) {
    return fail(Error::invalid_argument);
  }
  if (count > depth_m_.size()) return fail(Error::capacity_exceeded);
  const int w = camera_.width_px();
  ProjectionCounts counts;
  // Pass 1: pixel and depth of each point; the nearest depth per pixel.
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t i = first + j;
    const Eigen::Vector3f p = camera_from_robot * Eigen::Vector3f(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
    const auto px = camera_.project(p);
    if (!px) {
      pixel_of_point[i] = kBehindCamera;
      ++counts.behind_camera;
      continue;
    }
    if (!camera_.in_image(*px)) {
      pixel_of_point[i] = kOutsideImage;
      ++counts.outside_image;
      continue;
    }
    // Pixel i covers [i - 0.5, i + 0.5): floor(u + 0.5), not lround (which sends -0.5 to -1).
    const int x = std::min(static_cast<int>(std::floor(px->x() + 0.5F)), w - 1);
    const int y = std::min(static_cast<int>(std::floor(px->y() + 0.5F)), camera_.height_px() - 1);
    const auto pixel = static_cast<std::size_t>(y * w + x);
    pixel_of_point[i] = static_cast<std::int32_t>(pixel);
    const float depth = p.norm();  // along the ray: the same for every point on it
    depth_m_[j] = depth;
    if (generation_[pixel] != current_) {
      generation_[pixel] = current_;
      nearest_m_[pixel] = depth;
    } else {
      nearest_m_[pixel] = std::min(nearest_m_[pixel], depth);
    }
  }
  // Pass 2: points behind the nearest one at their pixel lose the pixel.
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t i = first + j;
    const std::int32_t pixel = pixel_of_point[i];
    if (pixel < 0) continue;
    const float nearest = nearest_m_[static_cast<std::size_t>(pixel)];
    if (depth_m_[j] > nearest + margin.absolute_m + margin.relative * nearest) {
      pixel_of_point[i] = kOccluded;
      ++counts.occluded;
    } else {
      ++counts.visible;
    }
  }
  return counts;
}

}  // namespace footing::geometry
