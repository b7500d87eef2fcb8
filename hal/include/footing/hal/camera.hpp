// A colour camera delivering RGB8 frames. Backends: Linux V4L2 and simulated (frames
// encoded as YUYV or MJPEG, decoded by the same conversion code).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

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
  std::uint64_t frames_not_decoded = 0;  // taken from the device, not decoded (read_frame's decode_from_ns)
};

// A frame as the device delivered it, before decoding (for recording). `data` is valid
// only during the call.
struct RawFrame {
  int width = 0;
  int height = 0;
  int bytes_per_line = 0;      // YUYV/RGB24 stride; 0 for MJPEG
  std::uint32_t fourcc = 0;    // V4L2 pixel format code ('YUYV', 'MJPG', 'RGB3')
  std::uint32_t sequence = 0;
  Nanoseconds stamp_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// Sees every raw frame from the acquisition thread that calls read_frame(). Must not
// block or allocate.
class RawFrameObserver {
 public:
  virtual ~RawFrameObserver() = default;
  virtual void on_raw_frame(const RawFrame& frame) noexcept = 0;
};

class Camera {
 public:
  // Before start(). nullptr: none. The observer must outlive the camera's streaming.
  void set_raw_observer(RawFrameObserver* observer) noexcept { raw_observer_ = observer; }

  virtual ~Camera() = default;
  // Opens, negotiates the format and starts streaming (allocates buffers).
  virtual Status start() = 0;
  // Waits at most timeout_ns. true: `out` holds a new frame (resized on first use only).
  // false: no frame yet, or a frame stamped before decode_from_ns: taken from the device
  // and shown to the raw observer (so it is recorded), but not decoded, `out` untouched,
  // counted in frames_not_decoded (a caller that uses only some frames saves their
  // decoding). Error::not_connected while reopening.
  virtual Result<bool> read_frame(ImageRgb8& out, Nanoseconds timeout_ns, Nanoseconds decode_from_ns) = 0;
  // Every frame decoded.
  Result<bool> read_frame(ImageRgb8& out, Nanoseconds timeout_ns) {
    return read_frame(out, timeout_ns, std::numeric_limits<Nanoseconds>::min());
  }
  virtual void stop() = 0;
  [[nodiscard]] virtual CameraCounters counters() const = 0;

 protected:
  void notify_raw(const RawFrame& frame) const noexcept {
    if (raw_observer_ != nullptr) raw_observer_->on_raw_frame(frame);
  }

 private:
  RawFrameObserver* raw_observer_ = nullptr;
};

}  // namespace footing::hal
