// Consumers of GPIO inputs that do not need their own driver: the e-stop (a level that
// latches until released) and the scanner's sync output (one pulse per scan, which gives
// the host time a scan started more precisely than the USB arrival time). Both poll a
// GpioInput without waiting; fixed capacity, no allocation.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/hal/gpio.hpp"

namespace footing::hal::gpio {

// The e-stop input: engaged on `engage_edge`, released on the other edge.
class EStopMonitor {
 public:
  EStopMonitor(GpioInput& input, Edge engage_edge) : input_(input), engage_(engage_edge) {}
  // Drains pending edges (never waits). Errors are counted, not returned: an e-stop
  // whose line cannot be read is reported as engaged (fail safe).
  void poll() noexcept;
  [[nodiscard]] bool engaged() const noexcept { return engaged_ || faulted_; }
  [[nodiscard]] std::uint64_t engagements() const noexcept { return engagements_; }
  [[nodiscard]] std::uint64_t read_errors() const noexcept { return read_errors_; }

 private:
  GpioInput& input_;
  Edge engage_;
  bool engaged_ = false;
  bool faulted_ = false;
  std::uint64_t engagements_ = 0;
  std::uint64_t read_errors_ = 0;
};

// Keeps the most recent sync pulses and matches a scan to the pulse that started it.
class SyncPulseMatcher {
 public:
  static constexpr std::size_t kPulses = 16;
  // Drains pending pulses from `input` (rising edges; never waits).
  void poll(GpioInput& input) noexcept;
  void add_pulse(Nanoseconds stamp_ns) noexcept;
  // The latest pulse in [arrival_ns - max_latency_ns, arrival_ns], if any.
  [[nodiscard]] std::optional<Nanoseconds> match(Nanoseconds arrival_ns, Nanoseconds max_latency_ns) const noexcept;
  [[nodiscard]] std::uint64_t pulses() const noexcept { return count_; }

 private:
  std::array<Nanoseconds, kPulses> ring_{};
  std::size_t head_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace footing::hal::gpio
