// A second node on footingd's CAN bus: the reference gait selector (locomotion_if)
// listening as the locomotion controller would, so a desk run shows what the robot
// would do. It logs the terrain labels when they change (site=terrain.zones), every gait
// decision that changes (site=gait.decision), and keeps an FNV-1a digest of every frame
// it received (id, length, data; not the times), which a replay prints at its end so two
// runs can be compared frame for frame. Attached with `can.backend: sim` (sim.monitor).
// Loop thread only; no allocation after construction.
#pragma once

#include <cstdint>
#include <memory>

#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"
#include "footing/platform/log.hpp"

namespace footing::daemon {

class CanMonitor {
 public:
  CanMonitor(hal::SimCanWire& wire, platform::Logger& log);
  // Receives what is on the bus and decides at most every 20 ms. now_ns: host clock, or
  // a replay's recorded stamps (any value: the arithmetic saturates).
  void poll(Nanoseconds now_ns) noexcept;
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
  [[nodiscard]] std::uint64_t digest() const noexcept { return digest_; }
  [[nodiscard]] std::uint32_t gait_switches() const noexcept { return selector_.switches(); }

 private:
  hal::SimCanBus bus_;
  platform::Logger& log_;
  loco::TerrainReceiver receiver_;
  loco::GaitSelector selector_;
  loco::TerrainZones last_zones_{};
  bool have_zones_ = false;
  loco::DecisionReason last_reason_ = loco::DecisionReason::no_heartbeat;
  loco::TerrainClass last_active_ = loco::TerrainClass::unknown;
  bool decided_ = false;
  bool started_ = false;
  Nanoseconds t0_ns_ = 0;
  Nanoseconds next_decision_ns_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t digest_ = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
};

}  // namespace footing::daemon
