#include "footing/hal/socketcan/can_error_state.hpp"

#include <linux/can/error.h>

namespace footing::hal {

namespace {

// Error-counter thresholds from ISO 11898-1 (warning level is the usual controller default).
constexpr unsigned kWarningCount = 96;
constexpr unsigned kPassiveCount = 128;

}  // namespace

CanErrorEffect CanErrorTracker::apply(const CanFrame& frame) noexcept {
  CanErrorEffect effect;
  if (!frame.error_frame) {
    effect.state = state_;
    return effect;
  }
  const std::uint32_t cls = frame.id;
  const CanBusState before = state_;
  const std::uint8_t ctrl = (cls & CAN_ERR_CRTL) != 0U ? frame.data[1] : std::uint8_t{0};

  effect.controller_overflow =
      (ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0U;

  if ((cls & CAN_ERR_BUSOFF) != 0U) {
    state_ = CanBusState::bus_off;
  } else if ((cls & CAN_ERR_RESTARTED) != 0U || (ctrl & CAN_ERR_CRTL_ACTIVE) != 0U) {
    state_ = CanBusState::error_active;
  } else if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
    state_ = CanBusState::error_passive;
  } else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
    state_ = CanBusState::error_warning;
  } else if ((cls & CAN_ERR_CNT) != 0U && before != CanBusState::bus_off) {
    // Only counters: a bus-off controller reports its way back with RESTARTED.
    const unsigned worst = frame.data[6] > frame.data[7] ? frame.data[6] : frame.data[7];
    state_ = worst >= kPassiveCount   ? CanBusState::error_passive
             : worst >= kWarningCount ? CanBusState::error_warning
                                      : CanBusState::error_active;
  }
  effect.state = state_;
  effect.entered_bus_off = before != CanBusState::bus_off && state_ == CanBusState::bus_off;
  effect.recovered = before == CanBusState::bus_off && state_ != CanBusState::bus_off;
  return effect;
}

}  // namespace footing::hal
