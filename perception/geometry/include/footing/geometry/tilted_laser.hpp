// 3D points from a 2D laser scanner on a tilt servo.
//
// Frames: the scanner measures in its own frame (x forward, y left, z up; step angle
// counter-clockwise about z). The scanner is fixed to the tilting part of the servo
// (tilted_from_scanner); the tilting part turns about tilt_axis of the servo base by the
// tilt angle; the servo base is fixed to the robot (robot_from_tilt_base). A point of step
// i with range r at angle a is
//   p_robot(t_i) = robot_from_tilt_base * R(tilt_axis, tilt(t_i)) * tilted_from_scanner
//                  * (r cos a, r sin a, 0)
// with t_i the step's time and tilt(t_i) interpolated along the tilt profile. A walking
// robot moves during a sweep: with a PoseSource, each point is carried into the robot
// frame at a reference time (e.g. the image's exposure):
//   p_ref = world_from_robot(t_ref)^-1 * world_from_robot(t_i) * p_robot(t_i).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"

namespace footing::geometry {

// Tilt angle against time: samples (servo feedback or the commanded profile) in a
// fixed-capacity ring, linearly interpolated. Not thread-safe.
class TiltHistory {
 public:
  // Allocates `capacity` samples. Not real-time.
  explicit TiltHistory(std::size_t capacity);

  // Appends a sample; stamps must grow strictly (invalid_argument otherwise, sample
  // dropped). When full the oldest sample is overwritten. Never allocates.
  Status add(Nanoseconds stamp_ns, float tilt_rad) noexcept;

  // Tilt at t by linear interpolation between the two samples around it; nullopt when t
  // is before the oldest or after the newest sample (no extrapolation).
  [[nodiscard]] std::optional<float> tilt_at(Nanoseconds t_ns) const noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  void clear() noexcept { size_ = 0; head_ = 0; }

 private:
  struct Sample {
    Nanoseconds stamp_ns;
    float tilt_rad;
  };
  [[nodiscard]] const Sample& at(std::size_t i) const noexcept;  // 0 = oldest
  std::vector<Sample> ring_;
  std::size_t head_ = 0;  // index of the oldest sample
  std::size_t size_ = 0;
};

// Where the robot was (world_from_robot) at a time; nullopt when unknown. Called on the
// real-time path: must not allocate or block.
class PoseSource {
 public:
  virtual ~PoseSource() = default;
  [[nodiscard]] virtual std::optional<Eigen::Isometry3f> world_from_robot(
      Nanoseconds stamp_ns) const noexcept = 0;
  // The pose's uncertainty at a time: a 6x6 covariance over (x, y, z [m], roll, pitch,
  // yaw [rad]; small rotations about the world axes), for the terrain map's height noise
  // (mapping::PoseHeightCovariance::from_6x6). nullopt when the source does not know it:
  // the default, so existing sources need not change.
  [[nodiscard]] virtual std::optional<Eigen::Matrix<float, 6, 6>> pose_covariance(
      Nanoseconds /*stamp_ns*/) const noexcept {
    return std::nullopt;
  }
};

struct TiltedLaserMount {
  Eigen::Isometry3f robot_from_tilt_base = Eigen::Isometry3f::Identity();
  Eigen::Vector3f tilt_axis = Eigen::Vector3f::UnitY();  // unit vector in the servo base frame
  Eigen::Isometry3f tilted_from_scanner = Eigen::Isometry3f::Identity();
  float min_range_m = 0.1F;   // closer returns are dropped (UTM-30LX: 0.1 m)
  float max_range_m = 30.0F;  // farther returns are dropped
};

// What scan_to_points did with the steps it was given; every dropped step is counted.
struct ScanConversionCounts {
  std::size_t appended = 0;
  std::size_t sensor_error = 0;  // the step carried an error code
  std::size_t out_of_range = 0;  // range outside [min_range_m, max_range_m]
  std::size_t no_tilt = 0;       // step time outside the tilt profile
  std::size_t no_pose = 0;       // the PoseSource had no pose for the step or reference time
  std::size_t cloud_full = 0;    // the cloud's fixed capacity was reached
};

// Appends the valid steps of `scan` to `cloud` as points in the robot frame (at
// reference_ns when `motion` is given; motion may be null for a standing robot).
// Never allocates (cloud capacity is fixed); O(steps). A point's scan_index is the low
// 32 bits of scan.scan_index.
ScanConversionCounts scan_to_points(const LaserScan& scan, const TiltHistory& tilt,
                                    const TiltedLaserMount& mount, const PoseSource* motion,
                                    Nanoseconds reference_ns, PointCloud& cloud) noexcept;

}  // namespace footing::geometry
