// Pure parts of the SocketCAN backend: turning controller error frames into a bus state,
// and carrying a kernel receive stamp (CLOCK_REALTIME) into the monotonic clock.
// No I/O, no clock reads, no allocation; unit-tested on the host (tests/hal_socketcan).
#pragma once

#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/hal/can_bus.hpp"

namespace footing::hal {

// What one error frame changed.
struct CanErrorEffect {
  CanBusState state = CanBusState::error_active;  // state after the frame
  bool entered_bus_off = false;   // this frame moved the bus into bus-off
  bool recovered = false;         // this frame reported a return from bus-off (restart)
  bool controller_overflow = false;  // the controller lost frames (CAN_ERR_CRTL_*_OVERFLOW)
};

// Follows the bus state from the error frames SocketCAN delivers (linux/can/error.h):
// CAN_ERR_BUSOFF -> bus_off; CAN_ERR_RESTARTED or CAN_ERR_CRTL_ACTIVE -> error_active;
// CAN_ERR_CRTL_{RX,TX}_PASSIVE -> error_passive; CAN_ERR_CRTL_{RX,TX}_WARNING ->
// error_warning; with CAN_ERR_CNT the error counters in data[6] (tx) and data[7] (rx)
// decide when no state flag is present (>= 128 passive, >= 96 warning, else active).
// Frames that carry no state information (lost arbitration, protocol errors, no ACK)
// leave the state as it is. O(1), never allocates, single-threaded.
class CanErrorTracker {
 public:
  // `frame` must be an error frame: error_frame true, id = the error class bits
  // (can_id & CAN_ERR_MASK), len 8. Other frames are ignored (state unchanged).
  CanErrorEffect apply(const CanFrame& frame) noexcept;
  [[nodiscard]] CanBusState state() const noexcept { return state_; }

 private:
  CanBusState state_ = CanBusState::error_active;
};

[[nodiscard]] constexpr const char* to_string(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::error_active: return "error-active";
    case CanBusState::error_warning: return "error-warning";
    case CanBusState::error_passive: return "error-passive";
    case CanBusState::bus_off: return "bus-off";
  }
  return "unknown";
}

// SocketCAN stamps received frames with CLOCK_REALTIME (SO_TIMESTAMPNS). Given that stamp
// and a pair of realtime/monotonic readings taken together just after the receive,
// returns the stamp on the monotonic clock. A stamp that would land after mono_now_ns (a
// realtime step between arrival and reading) is clamped to mono_now_ns.
[[nodiscard]] constexpr Nanoseconds realtime_stamp_to_monotonic(Nanoseconds stamp_real_ns,
                                                                Nanoseconds real_now_ns,
                                                                Nanoseconds mono_now_ns) noexcept {
  const Nanoseconds age_ns = real_now_ns - stamp_real_ns;
  if (age_ns < 0) return mono_now_ns;
  return mono_now_ns - age_ns;
}

}  // namespace footing::hal
