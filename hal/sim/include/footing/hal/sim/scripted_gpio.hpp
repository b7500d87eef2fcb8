// A GPIO input whose edges are scripted: tests and the bench queue edges with their
// stamps, and the input releases each one once the (simulated) clock has reached it.
// It never blocks: on a SimClock time only moves when the test says so.
// Thread-safe (push from one thread, wait_event from another). Fixed capacity.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/hal/gpio.hpp"

namespace footing::hal::sim {

class ScriptedGpioInput final : public GpioInput {
 public:
  static constexpr std::size_t kCapacity = 512;
  explicit ScriptedGpioInput(const Clock& clock, bool initial_level = false)
      : clock_(clock), level_(initial_level) {}

  // Queues an edge (stamps in increasing order). false when full (counted in dropped()).
  bool push(GpioEvent ev) noexcept;
  // The next wait_event() fails with io_error (a line the kernel took away).
  void fail_next() noexcept;

  // true: the earliest queued edge whose stamp is <= now. false: none due yet.
  Result<bool> wait_event(GpioEvent& out, Nanoseconds timeout_ns) override;
  [[nodiscard]] Result<bool> level() const override;
  [[nodiscard]] std::uint64_t dropped() const noexcept;

 private:
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::array<GpioEvent, kCapacity> queue_{};
  std::size_t head_ = 0, size_ = 0;
  bool level_;
  bool fail_next_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace footing::hal::sim
