// What the pipeline must know about where the sensors are: camera intrinsics, the
// camera's pose, the laser's mount and the tilt profile. From the configuration
// (mount.*, camera.calibration_file, tilt.*) for the robot, or from the scene for the
// simulated devices.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "footing/core/detailed_error.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/platform/config.hpp"
#include "footing/tilt/tilt_model.hpp"

namespace footing::daemon {

struct DeviceGeometry {
  geometry::CameraIntrinsics intrinsics;
  Eigen::Isometry3f camera_from_robot = Eigen::Isometry3f::Identity();
  geometry::TiltedLaserMount laser_mount;
  tilt::TiltWave tilt;
};

// From mount.*, tilt.* and the camera_info file (parse_error naming the file on failure).
Detailed<DeviceGeometry> geometry_from_config(const platform::DaemonConfig& config);

// robot <- camera optical frame from a position and roll/pitch/yaw (ZYX, pitch down
// positive) of a camera body frame whose x axis is the view direction.
Eigen::Isometry3d robot_from_camera_optical(const Eigen::Vector3d& position_m,
                                            const Eigen::Vector3d& rpy_rad);

}  // namespace footing::daemon
