#include "footing/mapping/height_noise.hpp"

#include <algorithm>

namespace footing::mapping {

float point_height_variance(const LaserNoiseModel& noise, const PoseHeightCovariance& pose,
                            const PointGeometry& g) noexcept {
  // Sensor: a covariance diag(beam^2, lat^2, lat^2) in a frame whose first axis is the beam
  // direction d. Its zz entry is beam^2 d_z^2 + lat^2 (1 - d_z^2): a 2D laser looking down
  // at the ground has |d_z| ~ 0.2..0.7, so the range noise dominates. (elevation_mapping_cupy
  // takes z in the sensor frame instead, which is ~0 for every point of a 2D laser.)
  const Eigen::Vector3f beam = g.point_m - g.sensor_origin_m;
  const float range_m = beam.norm();
  const float dz = range_m > 1e-6F ? beam.z() / range_m : 0.0F;
  const float dz2 = std::min(dz * dz, 1.0F);
  const float lat = noise.lateral_sigma_m + noise.lateral_sigma_per_m * range_m;
  float var = noise.beam_sigma_m * noise.beam_sigma_m * dz2 + lat * lat * (1.0F - dz2);

  // Tilt: an angle error e about the axis a through c moves the point by e * a x (p - c).
  const float tilt_z = g.tilt_axis.cross(g.point_m - g.tilt_pivot_m).z();
  var += noise.tilt_sigma_rad * noise.tilt_sigma_rad * tilt_z * tilt_z;

  // Pose: dz_point = dz + droll * q_y - dpitch * q_x with q the point relative to the robot
  // origin (the z component of (droll, dpitch, 0) x q), so J = (1, q_y, -q_x).
  const Eigen::Vector3f q = g.point_m - g.robot_origin_m;
  const Eigen::Vector3f j(1.0F, q.y(), -q.x());
  var += j.dot(pose.cov * j);
  return var;
}

}  // namespace footing::mapping
