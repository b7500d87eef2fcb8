// What composition_root.cpp, composition_devices.cpp and composition_report.cpp share:
// the one class CompositionRoot, defined in three files by purpose (build and the loop,
// the device set-up, the log lines and the overlay); the device factory
// (device_factory.cpp) uses its constants too. Private to platform/daemon.
// hokuyo_config() is the factory's (device_factory.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/device_factory.hpp"
#include "footing/daemon/sim_devices.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/platform/config.hpp"

namespace footing::daemon::detail {

constexpr std::string_view kSimWorldStartNote = "sim world_start_ns=";

inline Nanoseconds period_from_hz(double hz) noexcept {
  return static_cast<Nanoseconds>(std::llround(static_cast<double>(kNsPerS) / hz));
}

}  // namespace footing::daemon::detail
