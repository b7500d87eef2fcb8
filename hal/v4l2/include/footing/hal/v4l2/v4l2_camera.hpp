// hal::Camera on a Linux V4L2 capture device (USB webcams through uvcvideo, vivid).
//
// Lifecycle: construct -> start() (finds and opens the device, negotiates format, size
// and rate, sets controls, mmaps `buffer_count` buffers and starts streaming) ->
// read_frame() from the loop -> stop(). read_frame() never allocates while the stream
// runs (MJPEG: see MjpegDecoder) and never throws; it waits at most its timeout.
// Faults: a stream that delivers nothing for stall_timeout_ns (a stall) or a device
// that reports an error or disappears is closed and reopened, with a backoff doubling
// from reopen_backoff_min_ns to reopen_backoff_max_ns; read_frame() returns
// Error::not_connected meanwhile. Reopening maps new buffers (a fault path, not the
// steady state). Thread safety: one thread calls start/read_frame/stop/negotiated;
// counters() and all_counters() may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/counters.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/pixel_format/pixel_convert.hpp"

namespace footing::hal {

struct V4l2ControlSetting {
  std::uint32_t id = 0;  // V4L2_CID_*
  std::int32_t value = 0;
};

struct V4l2CameraConfig {
  std::string device;       // e.g. "/dev/video0". Empty: the first /dev/videoN matching below.
  std::string card_name;    // substring of VIDIOC_QUERYCAP's card name ("vivid", "UVC Camera")
  std::string bus_info;     // exact bus_info ("usb-0000:00:14.0-1", "platform:vivid-000")
  int width_px = 640;
  int height_px = 480;
  int frame_rate_hz = 30;
  std::vector<PixelFormat> formats{PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::rgb24};  // preference
  int buffer_count = 4;     // mmap buffers requested (the driver may grant more)
  Nanoseconds stall_timeout_ns = 2 * kNsPerS;
  Nanoseconds reopen_backoff_min_ns = 100 * kNsPerMs;
  Nanoseconds reopen_backoff_max_ns = 5 * kNsPerS;
  // Controls set at every (re)open where the device offers them; values are clamped to
  // the device's range. Absent controls are counted in controls_unavailable, not errors.
  std::optional<bool> auto_exposure;              // V4L2_CID_EXPOSURE_AUTO: manual / aperture priority
  std::optional<std::int32_t> exposure_100us;     // V4L2_CID_EXPOSURE_ABSOLUTE, in 100 us units
  std::optional<bool> auto_white_balance;         // V4L2_CID_AUTO_WHITE_BALANCE
  std::optional<std::int32_t> white_balance_k;    // V4L2_CID_WHITE_BALANCE_TEMPERATURE, kelvin
  std::vector<V4l2ControlSetting> extra_controls; // anything else (brightness, gain, ...)
};

// What start() agreed with the device.
struct V4l2Negotiated {
  std::string device_path;
  std::string driver;       // "uvcvideo", "vivid"
  std::string card;
  std::string bus_info;
  PixelFormat format = PixelFormat::yuyv;
  std::uint32_t fourcc = 0;
  int width_px = 0;
  int height_px = 0;
  std::uint32_t bytes_per_line = 0;
  double frame_rate_hz = 0.0;  // from the device's time per frame (0 if it does not say)
  int buffers = 0;             // buffers granted
  bool monotonic_stamps = false;  // buffers carry CLOCK_MONOTONIC stamps (else: dequeue time)
};

struct V4l2CameraCounters {
  CameraCounters camera;
  std::uint64_t io_errors = 0;            // failed ioctls in the loop (each leads to a reopen)
  std::uint64_t vanished = 0;             // the device reported an error or disappeared
  std::uint64_t reopen_failures = 0;      // reopen attempts that failed (each backs off further)
  std::uint64_t controls_set = 0;         // control writes the device accepted
  std::uint64_t controls_unavailable = 0; // configured controls the device does not offer
  std::uint64_t controls_rejected = 0;    // offered controls that refused the write
};

class V4l2Camera final : public Camera {
 public:
  // `clock` must be the monotonic clock buffer stamps use (platform::MonotonicClock); it
  // times stalls and the reopen backoff.
  V4l2Camera(V4l2CameraConfig config, const Clock& clock);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // Errors: not_connected (no such device, or none matches), unsupported (not a
  // streaming capture device, none of the formats offered, size refused), io_error
  // (an ioctl or mmap failed), invalid_argument (bad configuration).
  Status start() override;

  // Waits at most timeout_ns. true: `out` holds a new frame, stamp_ns on the monotonic
  // clock (the driver's buffer stamp, start of frame for uvcvideo) and sequence the
  // driver's frame number; `out` is resized only when its size differs. false: no frame
  // yet. Error::not_connected: the device is being reopened. Error::parse_error: this
  // frame did not decode (counted; the next one may). Error::invalid_argument before start().
  // A frame stamped before decode_from_ns is dequeued, shown to the raw observer and
  // queued again without decoding: false, counted in frames_not_decoded.
  Result<bool> read_frame(ImageRgb8& out, Nanoseconds timeout_ns, Nanoseconds decode_from_ns) override;
  using Camera::read_frame;
  void stop() override;

  [[nodiscard]] CameraCounters counters() const override { return all_counters().camera; }
  [[nodiscard]] V4l2CameraCounters all_counters() const;
  [[nodiscard]] const V4l2Negotiated& negotiated() const noexcept { return negotiated_; }
  [[nodiscard]] bool streaming() const noexcept { return fd_ >= 0; }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  Status open_and_stream();
  void close_device() noexcept;
  void lose_device(bool stalled) noexcept;
  Status apply_controls();
  Result<bool> try_reopen(Nanoseconds now_ns);

  V4l2CameraConfig config_;
  const Clock& clock_;
  V4l2Negotiated negotiated_;
  int fd_ = -1;
  bool started_ = false;
  std::vector<Buffer> buffers_;  // sized once at the first start (max 32)
  std::size_t mapped_ = 0;
  MjpegDecoder mjpeg_;
  SequenceTracker sequence_;
  Nanoseconds last_frame_ns_ = 0;
  Nanoseconds next_reopen_ns_ = 0;
  Nanoseconds backoff_ns_ = 0;
  Counter frames_ok_, frames_not_decoded_, frames_dropped_, decode_errors_, stalls_, reopens_, io_errors_, vanished_,
      reopen_failures_, controls_set_, controls_unavailable_, controls_rejected_;
};

}  // namespace footing::hal
