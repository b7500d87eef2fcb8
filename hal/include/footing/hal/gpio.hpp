// GPIO lines: edge events on inputs (tilt index switch, scanner sync, e-stop) and levels
// on outputs (status LED). Backends: libgpiod 1.6 and simulated (scripted line events).
#pragma once

#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::hal {

enum class Edge : std::uint8_t { rising, falling };

struct GpioEvent {
  Edge edge = Edge::rising;
  Nanoseconds stamp_ns = 0;  // kernel event time on the monotonic clock
};

class GpioInput {
 public:
  virtual ~GpioInput() = default;
  // Waits at most timeout_ns. true: `out` holds the next edge; false: none yet.
  virtual Result<bool> wait_event(GpioEvent& out, Nanoseconds timeout_ns) = 0;
  [[nodiscard]] virtual Result<bool> level() const = 0;
};

class GpioOutput {
 public:
  virtual ~GpioOutput() = default;
  virtual Status set(bool high) = 0;
};

}  // namespace footing::hal
