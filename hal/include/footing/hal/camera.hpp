// A colour camera delivering RGB8 frames. Backends: Linux V4L2 and simulated (frames
// encoded as YUYV or MJPEG, decoded by the same conversion code).
#pragma once

#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"

namespace footing::hal {

struct CameraCounters {
  std::uint64_t frames_ok = 0;
  std::uint64_t frames_dropped = 0;  // gaps in the source's sequence numbers
  std::uint64_t decode_errors = 0;   // frames that did not decode (corrupt MJPEG, short buffer)
  std::uint64_t stalls = 0;          // streams that stopped delivering within the stall timeout
  std::uint64_t reopens = 0;         // successful reopens after a stall or a vanished device
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Opens, negotiates the format and starts streaming (allocates buffers).
  virtual Status start() = 0;
  // Waits at most timeout_ns. true: `out` holds a new frame (resized on first use only).
  // false: no frame yet. Error::not_connected while reopening.
  virtual Result<bool> read_frame(ImageRgb8& out, Nanoseconds timeout_ns) = 0;
  virtual void stop() = 0;
  [[nodiscard]] virtual CameraCounters counters() const = 0;
};

}  // namespace footing::hal
