// The host's monotonic clock (CLOCK_MONOTONIC), the same clock the kernel uses for V4L2
// buffer, SocketCAN and GPIO event timestamps, so stamps from all of them compare.
#pragma once

#include "footing/core/clock.hpp"

namespace footing::platform {

class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] Nanoseconds now_ns() const noexcept override;
};

}  // namespace footing::platform
