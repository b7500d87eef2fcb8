// What the loop made, for a viewer: footing-export writes it as MCAP
// (platform/export, docs/visualisation.md), a live view may send it on. The composition
// root calls an observer set with CompositionRoot::set_observer() on the loop's thread,
// after the pipeline has taken the input; with none set the loop is unchanged.
//
// Contract: each call runs inside the real-time loop. An observer used live must not
// block, allocate or throw (hand the data to another thread through a bounded queue
// and count what does not fit); footing-export's, on a replay, may do file I/O.
#pragma once

#include "footing/core/clock.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/locomotion_if/transmitter.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"

namespace footing::daemon {

class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  // A scan the pipeline took, and the labelled points it made of it (line.points may be
  // null or empty when the scan could not be placed). t: the pipeline's time.
  virtual void on_scan(const LaserScan& scan, const onboard_core::LineResult& line,
                       Nanoseconds t) noexcept = 0;
  // A camera image the pipeline took (the newest of the cycle).
  virtual void on_image(const ImageRgb8& image, Nanoseconds t) noexcept = 0;
  // A frame the pipeline handed to the CAN bus, and whether the bus took it.
  virtual void on_can_frame(const loco::TxFrame& frame, bool sent) noexcept = 0;
};

// The pipeline's sink: the CAN bus, with the observer (if any) told of every frame.
// `observer` is the root's pointer, read at each send (set_observer() may come later).
class ObservedCanSink final : public onboard_core::FrameSink {
 public:
  ObservedCanSink(hal::CanBus& bus, LoopObserver* const& observer) noexcept
      : bus_(bus), observer_(observer) {}
  Status send(const loco::TxFrame& frame) noexcept override {
    Status s = bus_.send(onboard_core::to_can_frame(frame));
    if (observer_ != nullptr) observer_->on_can_frame(frame, s.has_value());
    return s;
  }

 private:
  hal::CanBus& bus_;
  LoopObserver* const& observer_;
};

}  // namespace footing::daemon
