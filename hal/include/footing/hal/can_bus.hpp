// A CAN bus. Backends: Linux SocketCAN and simulated (an in-process bus carrying the same
// frames). Send never blocks beyond a bounded retry; a frame that cannot be queued is a
// counted drop.
#pragma once

#include <array>
#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::hal {

struct CanFrame {
  std::uint32_t id = 0;                  // 11-bit, or 29-bit when extended
  std::uint8_t len = 0;                  // payload bytes: 0..8 classic, 0..64 FD
  bool extended = false;
  bool fd = false;
  bool error_frame = false;              // a controller error report, not bus data
  std::array<std::uint8_t, 64> data{};
  Nanoseconds stamp_ns = 0;              // receive time (kernel stamp where available)
};

enum class CanBusState : std::uint8_t { error_active, error_warning, error_passive, bus_off };

struct CanCounters {
  std::uint64_t tx_ok = 0;
  std::uint64_t tx_dropped = 0;   // frames given up after the bounded retry
  std::uint64_t tx_retries = 0;
  std::uint64_t rx_ok = 0;
  std::uint64_t rx_overflow = 0;  // frames the kernel or queue dropped before we read them
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;      // entries into bus-off
  std::uint64_t recoveries = 0;   // returns from bus-off to error-active
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual Status open() = 0;
  // Queues one frame; never blocks longer than the backend's bounded retry.
  virtual Status send(const CanFrame& frame) = 0;
  // Waits at most timeout_ns. true: `out` holds a frame; false: nothing arrived.
  virtual Result<bool> receive(CanFrame& out, Nanoseconds timeout_ns) = 0;
  [[nodiscard]] virtual CanBusState state() const = 0;
  [[nodiscard]] virtual CanCounters counters() const = 0;
};

}  // namespace footing::hal
