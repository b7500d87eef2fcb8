#include <catch2/catch.hpp>
#include <linux/can/error.h>

#include "footing/hal/socketcan/can_error_state.hpp"

using footing::Nanoseconds;
using footing::hal::CanBusState;
using footing::hal::CanErrorTracker;
using footing::hal::CanFrame;

namespace {

CanFrame error_frame(std::uint32_t cls, std::uint8_t ctrl = 0, std::uint8_t tx_count = 0,
                     std::uint8_t rx_count = 0) {
  CanFrame f;
  f.error_frame = true;
  f.id = cls;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  f.data[6] = tx_count;
  f.data[7] = rx_count;
  return f;
}

}  // namespace

TEST_CASE("controller flags move the bus through warning and passive") {
  CanErrorTracker t;
  REQUIRE(t.state() == CanBusState::error_active);
  auto e = t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  CHECK(e.state == CanBusState::error_warning);
  CHECK_FALSE(e.entered_bus_off);
  e = t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE));
  CHECK(e.state == CanBusState::error_passive);
  e = t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  CHECK(e.state == CanBusState::error_active);
  CHECK_FALSE(e.recovered);  // recovery means from bus-off only
}

TEST_CASE("bus-off is entered once and recovery is reported on restart") {
  CanErrorTracker t;
  auto e = t.apply(error_frame(CAN_ERR_BUSOFF));
  CHECK(e.state == CanBusState::bus_off);
  CHECK(e.entered_bus_off);
  e = t.apply(error_frame(CAN_ERR_BUSOFF));
  CHECK_FALSE(e.entered_bus_off);  // still bus-off: not a second entry
  // Counters alone do not bring a bus-off controller back.
  e = t.apply(error_frame(CAN_ERR_CNT, 0, 0, 0));
  CHECK(e.state == CanBusState::bus_off);
  e = t.apply(error_frame(CAN_ERR_RESTARTED));
  CHECK(e.state == CanBusState::error_active);
  CHECK(e.recovered);
}

TEST_CASE("error counters decide the state when no flag says it") {
  CanErrorTracker t;
  CHECK(t.apply(error_frame(CAN_ERR_CNT, 0, 95, 10)).state == CanBusState::error_active);
  CHECK(t.apply(error_frame(CAN_ERR_CNT, 0, 96, 10)).state == CanBusState::error_warning);
  CHECK(t.apply(error_frame(CAN_ERR_CNT, 0, 10, 128)).state == CanBusState::error_passive);
  CHECK(t.apply(error_frame(CAN_ERR_CNT, 0, 0, 0)).state == CanBusState::error_active);
}

TEST_CASE("frames without state information leave the state alone") {
  CanErrorTracker t;
  t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  CHECK(t.apply(error_frame(CAN_ERR_ACK)).state == CanBusState::error_passive);
  CHECK(t.apply(error_frame(CAN_ERR_LOSTARB)).state == CanBusState::error_passive);
  CHECK(t.apply(error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR)).state == CanBusState::error_passive);
  CanFrame data;  // not an error frame: ignored
  data.id = CAN_ERR_BUSOFF;
  CHECK(t.apply(data).state == CanBusState::error_passive);
}

TEST_CASE("controller overflow is reported") {
  CanErrorTracker t;
  CHECK(t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)).controller_overflow);
  CHECK_FALSE(t.apply(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)).controller_overflow);
}

TEST_CASE("realtime receive stamps land on the monotonic clock") {
  using footing::hal::realtime_stamp_to_monotonic;
  const Nanoseconds real_now = 1'700'000'000'000'000'000;
  const Nanoseconds mono_now = 5'000'000'000;
  CHECK(realtime_stamp_to_monotonic(real_now - 1234, real_now, mono_now) == mono_now - 1234);
  CHECK(realtime_stamp_to_monotonic(real_now, real_now, mono_now) == mono_now);
  // A realtime step backwards after arrival would put the stamp in the future: clamp.
  CHECK(realtime_stamp_to_monotonic(real_now + 50, real_now, mono_now) == mono_now);
}
