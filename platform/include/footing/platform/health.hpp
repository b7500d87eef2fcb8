// Sensor health and the perception mode it implies, decided from arrival stamps:
//
//   laser fresh, camera fresh   -> normal          (camera-guided segmentation)
//   laser fresh, camera stale   -> laser_only      (degraded flag set in the heartbeat)
//   laser stale                 -> no_laser        (every label is unknown)
//
// A sensor is stale when nothing arrived within its timeout (configuration `health.*`),
// and before its first sample. Recovery is automatic: the next sample makes it fresh.
// Each transition is counted (losses, recoveries) and reported once by evaluate(), so
// the caller logs transitions, not every cycle. CAN faults are accumulated from the bus
// counters into one error count for the heartbeat.
//
// Pure: no clock, no I/O; times come from the caller. Not thread-safe: the pipeline
// thread owns it. No allocation.
#pragma once

#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/platform/config.hpp"

namespace footing::platform {

enum class PerceptionMode : std::uint8_t { normal, laser_only, no_laser };

constexpr const char* to_string(PerceptionMode m) noexcept {
  switch (m) {
    case PerceptionMode::normal: return "normal";
    case PerceptionMode::laser_only: return "laser_only";
    case PerceptionMode::no_laser: return "no_laser";
  }
  return "?";
}

struct HealthStatus {
  PerceptionMode mode = PerceptionMode::no_laser;
  bool laser_ok = false;
  bool camera_ok = false;
  bool degraded = false;          // the heartbeat's degraded flag: any sensor missing
  bool labels_unknown = true;     // no laser: publish unknown for every cell
  bool mode_changed = false;      // mode differs from the previous evaluate()
  bool laser_changed = false;     // laser_ok differs from the previous evaluate()
  bool camera_changed = false;
  Nanoseconds laser_age_ns = -1;  // since the last scan; -1 before the first
  Nanoseconds camera_age_ns = -1;
  std::uint64_t laser_losses = 0;
  std::uint64_t laser_recoveries = 0;
  std::uint64_t camera_losses = 0;
  std::uint64_t camera_recoveries = 0;
  std::uint64_t can_errors = 0;   // tx drops + error frames + bus-off entries + rx overflows
  bool can_bus_off = false;
};

class HealthMonitor {
 public:
  // camera_enabled false: the camera is never expected (laser_only is then not degraded).
  HealthMonitor(const HealthConfig& config, bool camera_enabled) noexcept;

  void on_laser_scan(Nanoseconds stamp_ns) noexcept;
  void on_camera_frame(Nanoseconds stamp_ns) noexcept;
  // The bus's counters and state (cumulative, as hal::CanBus reports them).
  void on_can(const hal::CanCounters& counters, hal::CanBusState state) noexcept;

  // The status at now_ns; advances the transition detection.
  HealthStatus evaluate(Nanoseconds now_ns) noexcept;

 private:
  Nanoseconds laser_timeout_ns_;
  Nanoseconds camera_timeout_ns_;
  bool camera_enabled_;
  bool have_laser_ = false, have_camera_ = false;
  Nanoseconds last_laser_ns_ = 0, last_camera_ns_ = 0;
  HealthStatus last_;
  bool first_ = true;
  std::uint64_t can_errors_ = 0;
  bool can_bus_off_ = false;
};

}  // namespace footing::platform
