// Where the terrain pipeline hands the protected frames it makes (TerrainZones,
// TerrainChange, PerceptionStatus): a FrameSink. footingd and the HIL bench put them on
// a CAN bus (CanBusFrameSink, below); unit tests record them.
//
// The pipeline counts every frame a sink refuses (TerrainPipelineCounters::frames_failed)
// and reports recent refusals as CAN trouble in the heartbeat, so a sink that drops
// without saying so is the only way to lose a frame silently: a sink must return an
// error for every frame it did not pass on.
#pragma once

#include "footing/core/error.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/locomotion_if/transmitter.hpp"

namespace footing::onboard_core {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Passes one frame on. Real-time path: no allocation, no exception, no unbounded block.
  virtual Status send(const loco::TxFrame& frame) noexcept = 0;
};

// A classic 11-bit CAN data frame of the contract, as hal::CanBus sends it.
[[nodiscard]] inline hal::CanFrame to_can_frame(const loco::TxFrame& f) noexcept {
  hal::CanFrame out;
  out.id = f.id;
  out.len = f.len;
  for (unsigned i = 0; i < f.len && i < loco::kFrameLen; ++i) out.data[i] = f.data[i];
  return out;
}

// The adapter footingd and the bench use: each frame goes to `bus`, whose bounded retry
// and drop counters apply (hal/can_bus.hpp). The bus must outlive the sink.
class CanBusFrameSink final : public FrameSink {
 public:
  explicit CanBusFrameSink(hal::CanBus& bus) noexcept : bus_(bus) {}
  Status send(const loco::TxFrame& frame) noexcept override { return bus_.send(to_can_frame(frame)); }

 private:
  hal::CanBus& bus_;
};

}  // namespace footing::onboard_core
