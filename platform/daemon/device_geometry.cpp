#include "footing/daemon/device_geometry.hpp"

#include <cmath>
#include <numbers>

#include "footing/platform/camera_info_yaml.hpp"

namespace footing::daemon {

Eigen::Isometry3d robot_from_camera_optical(const Eigen::Vector3d& position_m,
                                            const Eigen::Vector3d& rpy_rad) {
  Eigen::Matrix3d body_from_optical;
  body_from_optical << 0, 0, 1,  //
      -1, 0, 0,                  //
      0, -1, 0;
  const Eigen::Matrix3d robot_from_body = (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
                                              .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(position_m);
  pose.rotate(robot_from_body * body_from_optical);
  return pose;
}

Detailed<DeviceGeometry> geometry_from_config(const platform::DaemonConfig& config) {
  DeviceGeometry g;
  const auto& m = config.mount;
  const auto v3 = [](const std::array<double, 3>& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
  constexpr double kDeg = std::numbers::pi / 180.0;
  g.camera_from_robot =
      robot_from_camera_optical(v3(m.camera_position_m), v3(m.camera_rpy_deg) * kDeg).inverse().cast<float>();
  g.laser_mount.robot_from_tilt_base = Eigen::Isometry3f::Identity();
  g.laser_mount.robot_from_tilt_base.translation() = v3(m.tilt_axis_m).cast<float>();
  g.laser_mount.tilted_from_scanner = Eigen::Isometry3f::Identity();
  g.laser_mount.tilted_from_scanner.translation() = v3(m.laser_offset_m).cast<float>();
  g.tilt.min_angle_rad = config.tilt.min_angle_deg * kDeg;
  g.tilt.max_angle_rad = config.tilt.max_angle_deg * kDeg;
  g.tilt.period_ns = static_cast<Nanoseconds>(std::llround(config.tilt.period_s * 1e9));
  g.tilt.index_phase = 0.05;
  if (config.camera.enabled) {
    auto intr = geometry::tools::load_camera_info(config.camera.calibration_file.string());
    if (!intr) return fail(Error::parse_error, intr.error().message);
    g.intrinsics = *intr;
  } else {
    g.intrinsics.width_px = config.camera.width;
    g.intrinsics.height_px = config.camera.height;
    g.intrinsics.fx_px = g.intrinsics.fy_px = 500.0;
    g.intrinsics.cx_px = (config.camera.width - 1) / 2.0;
    g.intrinsics.cy_px = (config.camera.height - 1) / 2.0;
  }
  return g;
}

}  // namespace footing::daemon
