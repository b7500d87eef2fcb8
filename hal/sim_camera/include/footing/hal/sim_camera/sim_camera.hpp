// A simulated camera behind hal::Camera. On the simulated clock it produces a frame every
// 1/fps: the frame source renders it, FrameEncoder turns it into YUYV or MJPEG bytes
// (optionally corrupted), and the V4L2 backend's conversion code decodes it, exactly as
// frames from a real device are decoded. Faults: a stall (no frames for a time), dropped
// frames (a gap in the sequence numbers), corrupt MJPEG data.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "footing/core/clock.hpp"
#include "footing/core/counters.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/pixel_format/pixel_convert.hpp"
#include "footing/hal/sim_camera/frame_encoder.hpp"

namespace footing::hal {

struct SimCameraConfig {
  int width = 640;
  int height = 480;
  double fps = 30.0;
  PixelFormat format = PixelFormat::yuyv;
  int jpeg_quality = 85;
};

// Renders the scene as seen at stamp_ns into `out` (already sized). Called from
// read_frame(); must not allocate after its first call.
using FrameSource = std::function<void(Nanoseconds stamp_ns, ImageRgb8& out)>;

class SimCamera final : public Camera {
 public:
  SimCamera(const Clock& clock, SimCameraConfig config, FrameSource source);

  Status start() override;
  // Never waits: returns false at once when the next frame's time has not come (the
  // bench moves simulated time). When several frame times have passed it delivers the
  // latest one and counts the skipped ones as dropped, as a real queue overrun would.
  // A frame before decode_from_ns is still rendered and encoded (the raw observer sees
  // it, as with a real device), only not decoded.
  Result<bool> read_frame(ImageRgb8& out, Nanoseconds timeout_ns, Nanoseconds decode_from_ns) override;
  using Camera::read_frame;
  void stop() override;
  // Safe from any thread: the loop thread reads while the camera thread counts.
  [[nodiscard]] CameraCounters counters() const override;

  // Fault injection.
  void inject_stall(Nanoseconds duration_ns) noexcept;      // no frames until now + duration
  void inject_drop(std::uint32_t frames) noexcept;          // skip the next n sequence numbers
  void inject_corrupt(std::uint32_t frames) noexcept;       // corrupt the next n encoded frames

 private:
  const Clock& clock_;
  SimCameraConfig config_;
  FrameSource source_;
  FrameEncoder encoder_;
  MjpegDecoder decoder_;
  SequenceTracker sequence_tracker_;
  ImageRgb8 rendered_;
  std::vector<std::uint8_t> corrupt_buffer_;
  Nanoseconds period_ns_;
  Nanoseconds next_frame_ns_ = 0;
  Nanoseconds stall_until_ns_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t drop_pending_ = 0;
  std::uint32_t corrupt_pending_ = 0;
  bool started_ = false;
  bool stalled_ = false;
  // Relaxed atomics, as V4l2Camera's: footingd's loop reads them while its camera thread
  // calls read_frame() (a plain struct here was a data race).
  Counter frames_ok_, frames_dropped_, decode_errors_, stalls_, reopens_, frames_not_decoded_;
};

}  // namespace footing::hal
