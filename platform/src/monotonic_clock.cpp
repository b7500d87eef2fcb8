#include "footing/platform/monotonic_clock.hpp"

#include <time.h>

namespace footing::platform {

Nanoseconds MonotonicClock::now_ns() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanoseconds>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace footing::platform
