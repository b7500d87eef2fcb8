// The full chain's tilt timing against the simulated truth (issue 14): for every point the
// pipeline placed, the host time it gave the step (driver stamp + time sync + step time)
// against the world time the sensor cast that step at, and the tilt angle it placed the
// step with (the index switch's TiltModel read at that time) against the servo's true angle
// then, split by sweep direction. A time offset shows as tilt errors of opposite sign in up
// and down sweeps, growing in height error with range.
#pragma once

#include <cstdint>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/sim/devices/world_range_source.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::bench::hil {

class TiltCheck {
 public:
  TiltCheck(const sim::world::World& world, Nanoseconds t0_ns, Nanoseconds step_period_ns) noexcept
      : world_(world), t0_ns_(t0_ns), step_ns_(step_period_ns) {}

  // The points the pipeline placed from the scan `truth` describes.
  void add(const PointCloud& points, const sim::ScanTruth& truth) noexcept;
  // One line: "tilt check: N points, step time error mean/min/max us, tilt error up/down mean, rms mrad".
  [[nodiscard]] std::string summary() const;

 private:
  struct Stat {
    double sum = 0.0, sq = 0.0, lo = 1e300, hi = -1e300;
    std::uint64_t n = 0;
    void add(double x) noexcept;
  };
  const sim::world::World& world_;
  Nanoseconds t0_ns_;
  Nanoseconds step_ns_;
  Stat time_us_, up_mrad_, down_mrad_;
};

}  // namespace footing::bench::hil
