// One scan of a 2D laser scanner (a Hokuyo UTM-30LX in Footing): the steps of one sweep
// of its mirror, each with its angle, range, intensity and the sensor's own error code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "footing/core/clock.hpp"

namespace footing {

// The Hokuyo UTM-30LX measures steps 0..1080 (SCIP AMIN..AMAX, 270 degrees at 0.25 degrees a
// step), so a full scan has 1081 steps. Buffers sized for a full scan and defaults that name
// the sensor's whole window use these.
inline constexpr std::uint16_t kUtm30lxLastStep = 1080;
inline constexpr std::size_t kUtm30lxStepCount = std::size_t{kUtm30lxLastStep} + 1;

// A range reading below the sensor's DMIN is not a distance but an error code
// (SCIP 2.0: 0 = no object / too far, 1..19 = too near, measurement errors, ...).
// Such steps have range_m = NaN and error_code = the raw value; error_code is 0 for a
// valid distance.
struct LaserStep {
  float angle_rad = 0.0F;   // in the scanner frame, counter-clockwise from its front (x) axis
  float range_m = 0.0F;     // NaN when error_code != 0
  float intensity = 0.0F;   // raw sensor units (UTM-30LX: 0..~16000); NaN when not measured
  std::uint16_t step = 0;   // the sensor's step index (UTM-30LX: 0..1080)
  std::uint16_t error_code = 0;

  [[nodiscard]] bool valid() const noexcept { return error_code == 0; }
};

struct LaserScan {
  std::uint64_t scan_index = 0;          // running count of scans handed out, from 0
  std::int64_t sensor_stamp_ms = 0;      // sensor's stamp, unwrapped (only grows)
  Nanoseconds host_stamp_ns = 0;         // host monotonic time of the scan's first step
  Nanoseconds step_period_ns = 0;        // time between consecutive steps of this scan
  std::vector<LaserStep> steps;          // reserved at start-up to the sensor's step count

  // Host time of step i (steps are taken at a constant mirror speed).
  [[nodiscard]] Nanoseconds step_stamp_ns(std::size_t i) const noexcept {
    return host_stamp_ns + static_cast<Nanoseconds>(i) * step_period_ns;
  }
};

}  // namespace footing
