// The height variance of one laser point: the UTM-30LX range/bearing noise, the tilt
// servo's angle noise and the robot pose's uncertainty, each carried to the vertical
// through a first-order (Jacobian) propagation. This is the one place where a point turns
// into a variance (cf. elevation_mapping's sensor processors); docs/terrain-map.md derives
// every term.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace footing::mapping {

// Sensor noise. Defaults: elevation_mapping's hokuyo_utm-30lx.yaml (sigma along the beam
// 0.018 m, lateral 0.0015 m + 0.0006 m per metre of range) and a tilt-angle sigma of
// 0.2 deg (the servo's dead band and the feedback's quantisation, docs/hokuyo.md).
struct LaserNoiseModel {
  float beam_sigma_m = 0.018F;
  float lateral_sigma_m = 0.0015F;
  float lateral_sigma_per_m = 0.0006F;
  float tilt_sigma_rad = 0.0035F;
};

// The part of the pose covariance that moves a point vertically: z, roll and pitch of the
// robot in the odometry frame (small rotations about the odometry axes, applied at the
// robot origin). x, y and yaw move a point sideways, which changes its cell, not its height.
struct PoseHeightCovariance {
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();  // over (z [m], roll [rad], pitch [rad])

  // From a full 6x6 covariance ordered (x, y, z, roll, pitch, yaw).
  static PoseHeightCovariance from_6x6(const Eigen::Matrix<float, 6, 6>& c) noexcept {
    PoseHeightCovariance out;
    out.cov = c.block<3, 3>(2, 2);
    return out;
  }
};

// Where a point was measured from, all in the odometry frame.
struct PointGeometry {
  Eigen::Vector3f point_m;          // the measured point
  Eigen::Vector3f sensor_origin_m;  // the scanner's optical centre: the beam runs from here
  Eigen::Vector3f tilt_axis;        // unit vector of the tilt axis
  Eigen::Vector3f tilt_pivot_m;     // a point on the tilt axis
  Eigen::Vector3f robot_origin_m;   // where pose rotations act
};

// Variance of the point's z [m^2]: sensor + tilt + pose terms. O(1), no allocation.
[[nodiscard]] float point_height_variance(const LaserNoiseModel& noise, const PoseHeightCovariance& pose,
                                          const PointGeometry& g) noexcept;

}  // namespace footing::mapping
