// The gait controller's side of the bus: every frame off the bus into the CAN trace and
// the TerrainReceiver, and a gait decision every 20 ms of simulated time, logged when
// the gait, the class or the reason changes.
#pragma once

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/clock.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/receiver.hpp"

namespace footing::bench::hil {

class GaitSide {
 public:
  explicit GaitSide(Nanoseconds t0_ns) : t0_ns_(t0_ns), next_decision_ns_(t0_ns) {}

  // Takes every frame queued on `rx` (CAN trace lines and can_frames in `result`).
  void receive(hal::CanBus& rx, ScenarioResult& result);
  // The gait decision when one is due at now_ns (gait_log lines in `result`); the
  // decision made, or null when none was due.
  const loco::GaitDecision* decide(Nanoseconds now_ns, ScenarioResult& result);

 private:
  Nanoseconds t0_ns_;
  loco::TerrainReceiver receiver_;
  loco::GaitSelector selector_;
  hal::CanFrame frame_;
  loco::GaitDecision decision_;
  Nanoseconds next_decision_ns_;
  loco::DecisionReason last_reason_ = loco::DecisionReason::no_heartbeat;
  loco::TerrainClass last_active_ = loco::TerrainClass::unknown;
};

}  // namespace footing::bench::hil
