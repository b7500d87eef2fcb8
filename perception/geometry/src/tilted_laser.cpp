#include "footing/geometry/tilted_laser.hpp"

#include <cmath>

namespace footing::geometry {

TiltHistory::TiltHistory(std::size_t capacity) : ring_(capacity == 0 ? 1 : capacity) {}

const TiltHistory::Sample& TiltHistory::at(std::size_t i) const noexcept {
  return ring_[(head_ + i) % ring_.size()];
}

Status TiltHistory::add(Nanoseconds stamp_ns, float tilt_rad) noexcept {
  if (!std::isfinite(tilt_rad)) return fail(Error::invalid_argument);
  if (size_ > 0 && stamp_ns <= at(size_ - 1).stamp_ns) return fail(Error::invalid_argument);
  if (size_ < ring_.size()) {
    ring_[(head_ + size_) % ring_.size()] = {stamp_ns, tilt_rad};
    ++size_;
  } else {
    ring_[head_] = {stamp_ns, tilt_rad};
    head_ = (head_ + 1) % ring_.size();
  }
  return ok();
}

std::optional<float> TiltHistory::tilt_at(Nanoseconds t_ns) const noexcept {
  if (size_ == 0 || t_ns < at(0).stamp_ns || t_ns > at(size_ - 1).stamp_ns) return std::nullopt;
  // Binary search for the first sample at or after t.
  std::size_t lo = 0, hi = size_ - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid).stamp_ns < t_ns) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  const Sample& b = at(lo);
  if (lo == 0 || b.stamp_ns == t_ns) return b.tilt_rad;
  const Sample& a = at(lo - 1);
  const double f = static_cast<double>(t_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  return static_cast<float>(static_cast<double>(a.tilt_rad) +
                            f * static_cast<double>(b.tilt_rad - a.tilt_rad));
}

ScanConversionCounts scan_to_points(const LaserScan& scan, const TiltHistory& tilt,
                                    const TiltedLaserMount& mount, const PoseSource* motion,
                                    Nanoseconds reference_ns, PointCloud& cloud) noexcept {
  ScanConversionCounts counts;
  std::optional<Eigen::Isometry3f> ref_from_world;
  if (motion != nullptr) {
    if (const auto w = motion->world_from_robot(reference_ns)) ref_from_world = w->inverse();
  }
  const Eigen::Vector3f axis = mount.tilt_axis.normalized();
  for (std::size_t i = 0; i < scan.steps.size(); ++i) {
    const LaserStep& s = scan.steps[i];
    if (!s.valid() || !std::isfinite(s.range_m)) {
      ++counts.sensor_error;
      continue;
    }
    if (s.range_m < mount.min_range_m || s.range_m > mount.max_range_m) {
      ++counts.out_of_range;
      continue;
    }
    const Nanoseconds t = scan.step_stamp_ns(i);
    const auto tilt_rad = tilt.tilt_at(t);
    if (!tilt_rad) {
      ++counts.no_tilt;
      continue;
    }
    const Eigen::Vector3f p_scanner(s.range_m * std::cos(s.angle_rad), s.range_m * std::sin(s.angle_rad), 0.0F);
    Eigen::Vector3f p = mount.robot_from_tilt_base *
                        (Eigen::AngleAxisf(*tilt_rad, axis) * (mount.tilted_from_scanner * p_scanner));
    if (motion != nullptr) {
      const auto world_from_robot = motion->world_from_robot(t);
      if (!ref_from_world || !world_from_robot) {
        ++counts.no_pose;
        continue;
      }
      p = *ref_from_world * (*world_from_robot * p);
    }
    Point point;
    point.x_m = p.x();
    point.y_m = p.y();
    point.z_m = p.z();
    point.intensity = s.intensity;
    point.range_m = s.range_m;
    point.stamp_ns = t;
    point.scan_index = static_cast<std::uint32_t>(scan.scan_index);
    point.step_index = s.step;
    point.tilt_rad = *tilt_rad;
    if (!cloud.push_back(point)) {
      ++counts.cloud_full;
      continue;
    }
    ++counts.appended;
  }
  return counts;
}

}  // namespace footing::geometry
