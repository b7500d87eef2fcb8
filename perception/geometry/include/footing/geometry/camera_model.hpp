// Pinhole camera with radial-tangential ("plumb_bob") distortion, as in ROS
// sensor_msgs/CameraInfo and OpenCV: for normalised coordinates (x, y) = (X/Z, Y/Z),
//   r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3
//   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
//   yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx xd + cx,  v = fy yd + cy      (pixels; pixel centres at integer coordinates)
// Camera frame: x right, y down, z forward (optical axis), metres.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "footing/core/error.hpp"

namespace footing::geometry {

// What a calibration file holds (loaded outside perception, e.g. by the camera_info YAML
// loader in perception/geometry/tools/).
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0;  // focal lengths
  double cx_px = 0.0, cy_px = 0.0;  // principal point
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3 (plumb_bob); zeros: none
};

class CameraModel {
 public:
  // invalid_argument unless the size is positive and the focal lengths are positive and
  // finite.
  static Result<CameraModel> create(const CameraIntrinsics& intrinsics) noexcept;

  [[nodiscard]] const CameraIntrinsics& intrinsics() const noexcept { return in_; }
  [[nodiscard]] int width_px() const noexcept { return in_.width_px; }
  [[nodiscard]] int height_px() const noexcept { return in_.height_px; }

  // Normalised undistorted -> normalised distorted coordinates.
  [[nodiscard]] Eigen::Vector2f distort(const Eigen::Vector2f& normalised) const noexcept;
  // Inverse of distort() by fixed-point iteration (20 steps, as OpenCV's undistortPoints);
  // accurate to well under 1e-4 pixel inside the calibrated field of view.
  [[nodiscard]] Eigen::Vector2f undistort(const Eigen::Vector2f& distorted) const noexcept;

  // Camera-frame point -> pixel (u, v). nullopt when the point is not in front of the
  // camera (z <= kMinDepth_m). The pixel may be outside the image: see in_image().
  [[nodiscard]] std::optional<Eigen::Vector2f> project(const Eigen::Vector3f& p_cam_m) const noexcept;
  // Pixel -> unit-depth ray (x, y, 1) in the camera frame.
  [[nodiscard]] Eigen::Vector3f unproject(const Eigen::Vector2f& pixel) const noexcept;

  // True when pixel (u, v) rounds to a pixel of the image.
  [[nodiscard]] bool in_image(const Eigen::Vector2f& pixel) const noexcept;

  static constexpr float kMinDepth_m = 0.01F;

 private:
  explicit CameraModel(const CameraIntrinsics& in) noexcept;
  CameraIntrinsics in_;
  float fx_, fy_, cx_, cy_, k1_, k2_, p1_, p2_, k3_;
};

}  // namespace footing::geometry
