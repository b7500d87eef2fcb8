// A 3D point cloud as a structure of arrays, in the robot frame. Capacity is fixed by
// reserve() at start-up; push_back beyond capacity is refused (returns false, counted by
// the caller) so the real-time loop never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "footing/core/clock.hpp"

namespace footing {

struct Point {
  float x_m = 0.0F, y_m = 0.0F, z_m = 0.0F;
  float intensity = 0.0F;
  float range_m = 0.0F;
  Nanoseconds stamp_ns = 0;
  std::uint32_t scan_index = 0;
  std::uint16_t step_index = 0;
  float tilt_rad = 0.0F;
};

class PointCloud {
 public:
  std::vector<float> x_m, y_m, z_m, intensity, range_m, tilt_rad;
  std::vector<Nanoseconds> stamp_ns;
  std::vector<std::uint32_t> scan_index;
  std::vector<std::uint16_t> step_index;

  // Allocates: call at start-up only.
  void reserve(std::size_t capacity) {
    x_m.reserve(capacity); y_m.reserve(capacity); z_m.reserve(capacity);
    intensity.reserve(capacity); range_m.reserve(capacity); tilt_rad.reserve(capacity);
    stamp_ns.reserve(capacity); scan_index.reserve(capacity); step_index.reserve(capacity);
    capacity_ = capacity;
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::size_t size() const noexcept { return x_m.size(); }
  [[nodiscard]] bool empty() const noexcept { return x_m.empty(); }

  // Never allocates; false when full.
  bool push_back(const Point& p) noexcept {
    if (size() >= capacity_) return false;
    x_m.push_back(p.x_m); y_m.push_back(p.y_m); z_m.push_back(p.z_m);
    intensity.push_back(p.intensity); range_m.push_back(p.range_m); tilt_rad.push_back(p.tilt_rad);
    stamp_ns.push_back(p.stamp_ns); scan_index.push_back(p.scan_index); step_index.push_back(p.step_index);
    return true;
  }
  [[nodiscard]] Point at(std::size_t i) const noexcept {
    return Point{x_m[i], y_m[i], z_m[i], intensity[i], range_m[i], stamp_ns[i], scan_index[i], step_index[i], tilt_rad[i]};
  }
  void clear() noexcept {
    x_m.clear(); y_m.clear(); z_m.clear(); intensity.clear(); range_m.clear(); tilt_rad.clear();
    stamp_ns.clear(); scan_index.clear(); step_index.clear();
  }

 private:
  std::size_t capacity_ = 0;
};

}  // namespace footing
