// What a Hokuyo says about itself: the VV (version), PP (parameters) and II (state)
// replies, parsed from their KEY:VALUE lines. Filled once at connect (allocates).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "footing/core/laser_scan.hpp"

namespace footing::hal::hokuyo {

struct SensorInfo {
  // VV
  std::string vendor, product, firmware, protocol, serial;
  // PP
  std::string model;
  std::uint32_t dmin_mm = 0;      // ranges below this are error codes
  std::uint32_t dmax_mm = 0;
  std::uint32_t ares = 0;         // steps in a full 360 degree turn (UTM-30LX: 1440)
  std::uint32_t amin = 0;         // first measurable step
  std::uint32_t amax = 0;         // last measurable step
  std::uint32_t afrt = 0;         // the step pointing straight ahead
  std::uint32_t scan_rpm = 0;     // mirror speed (UTM-30LX: 2400 = 25 ms per scan)
  // II
  std::string laser, speed, mode, bitrate, time, state;

  [[nodiscard]] bool has_parameters() const noexcept { return ares != 0 && scan_rpm != 0 && amax >= amin; }
  // Angle of step s, rad, counter-clockwise from the front step.
  [[nodiscard]] double angle_rad(std::uint32_t step) const noexcept;
  // Duration of one mirror turn and of one step, ns.
  [[nodiscard]] std::int64_t scan_period_ns() const noexcept;
  [[nodiscard]] std::int64_t step_period_ns() const noexcept;
};

// A UTM-30LX's PP parameters (its data sheet), for decoding a recording before the
// recording's own PP reply is seen.
[[nodiscard]] inline SensorInfo utm30lx_parameters() {
  SensorInfo s;
  s.dmin_mm = 23;
  s.dmax_mm = 60000;
  s.ares = 1440;
  s.amin = 0;
  s.amax = kUtm30lxLastStep;
  s.afrt = 540;
  s.scan_rpm = 2400;
  return s;
}

// Applies the lines of a VV, PP or II reply (payloads as ScipReplyView::lines gives them).
// Unknown keys are ignored; returns false when a numeric PP field does not parse.
bool apply_info_lines(std::span<const std::string_view> lines, SensorInfo& info);

}  // namespace footing::hal::hokuyo
