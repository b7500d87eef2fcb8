// What composition_root.cpp, composition_devices.cpp and composition_report.cpp share:
// the one class CompositionRoot, defined in three files by purpose (build and the loop,
// the device set-up, the log lines and the overlay). Private to footing::daemon.
#pragma once

#include <cmath>
#include <cstddef>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/daemon/sim_devices.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/platform/config.hpp"

namespace footing::daemon::detail {

constexpr std::size_t kLaserSteps = 1081;  // UTM-30LX steps 0..1080
constexpr std::string_view kSimWorldStartNote = "sim world_start_ns=";

inline Nanoseconds period_from_hz(double hz) noexcept {
  return static_cast<Nanoseconds>(std::llround(static_cast<double>(kNsPerS) / hz));
}

// The driver's window and command from laser.* (live and replay decode alike).
inline hal::hokuyo::HokuyoConfig hokuyo_config(const platform::LaserConfig& laser) noexcept {
  hal::hokuyo::HokuyoConfig hc;
  hc.first_step = static_cast<std::uint16_t>(laser.first_step);
  hc.last_step = static_cast<std::uint16_t>(laser.last_step);
  hc.cluster = static_cast<std::uint16_t>(laser.cluster);
  hc.with_intensity = laser.command == platform::LaserCommand::me;
  return hc;
}

}  // namespace footing::daemon::detail
