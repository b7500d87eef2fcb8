#include "footing/hal/sim_camera/sim_camera.hpp"

#include <algorithm>
#include <cmath>

namespace footing::hal {

SimCamera::SimCamera(const Clock& clock, SimCameraConfig config, FrameSource source)
    : clock_(clock),
      config_(config),
      source_(std::move(source)),
      encoder_(config.format, config.width, config.height, config.jpeg_quality),
      period_ns_(static_cast<Nanoseconds>(std::llround(1e9 / std::max(config.fps, 0.1)))) {
  rendered_.resize(config.width, config.height);
  corrupt_buffer_.reserve(static_cast<std::size_t>(config.width) * static_cast<std::size_t>(config.height) * 3);
}

Status SimCamera::start() {
  if (config_.width <= 0 || config_.height <= 0 || config_.width % 2 != 0) return fail(Error::invalid_argument);
  started_ = true;
  next_frame_ns_ = clock_.now_ns();
  sequence_tracker_.reset();
  return ok();
}

void SimCamera::stop() { started_ = false; }

void SimCamera::inject_stall(Nanoseconds duration_ns) noexcept {
  stall_until_ns_ = std::max(stall_until_ns_, clock_.now_ns() + duration_ns);
}
void SimCamera::inject_drop(std::uint32_t frames) noexcept { drop_pending_ += frames; }
void SimCamera::inject_corrupt(std::uint32_t frames) noexcept { corrupt_pending_ += frames; }

Result<bool> SimCamera::read_frame(ImageRgb8& out, Nanoseconds /*timeout_ns*/, Nanoseconds decode_from_ns) {
  if (!started_) return fail(Error::not_connected);
  const Nanoseconds now = clock_.now_ns();
  if (now < stall_until_ns_) {
    if (!stalled_) stalls_.increment();
    stalled_ = true;
    next_frame_ns_ = stall_until_ns_;
    return false;
  }
  if (stalled_) {
    stalled_ = false;
    reopens_.increment();  // a real backend reopens the device after a stall
    sequence_tracker_.reset();
  }
  if (now < next_frame_ns_) return false;

  // Frame times that passed unread are lost, as in an overrun V4L2 queue.
  const auto missed = static_cast<std::uint32_t>((now - next_frame_ns_) / period_ns_);
  const Nanoseconds stamp_ns = next_frame_ns_ + static_cast<Nanoseconds>(missed) * period_ns_;
  sequence_ += missed + drop_pending_;
  drop_pending_ = 0;
  next_frame_ns_ = stamp_ns + period_ns_;

  source_(stamp_ns, rendered_);
  auto bytes = encoder_.encode(rendered_);
  if (!bytes) return fail(bytes.error());
  std::span<const std::uint8_t> wire = *bytes;
  if (corrupt_pending_ > 0) {
    --corrupt_pending_;
    // Keep the first quarter, then garbage: a frame cut short on a flaky USB cable.
    corrupt_buffer_.assign(wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(wire.size() / 4));
    wire = corrupt_buffer_;
  }

  frames_dropped_.increment(sequence_tracker_.observe(sequence_));
  const std::uint32_t this_sequence = sequence_++;
  notify_raw({.width = config_.width,
              .height = config_.height,
              .bytes_per_line = config_.format == PixelFormat::mjpeg ? 0 : static_cast<int>(encoder_.stride_bytes()),
              .fourcc = fourcc_of(config_.format),
              .sequence = this_sequence,
              .stamp_ns = stamp_ns,
              .data = wire.data(),
              .size = wire.size()});
  if (stamp_ns < decode_from_ns) {
    frames_not_decoded_.increment();
    return false;
  }
  if (out.width != config_.width || out.height != config_.height) out.resize(config_.width, config_.height);
  if (!decode_frame(config_.format, wire, encoder_.stride_bytes(), decoder_, out)) {
    decode_errors_.increment();
    return false;
  }
  out.stamp_ns = stamp_ns;
  out.sequence = this_sequence;
  frames_ok_.increment();
  return true;
}

CameraCounters SimCamera::counters() const {
  return {.frames_ok = frames_ok_.value(),
          .frames_dropped = frames_dropped_.value(),
          .decode_errors = decode_errors_.value(),
          .stalls = stalls_.value(),
          .reopens = reopens_.value(),
          .frames_not_decoded = frames_not_decoded_.value()};
}

}  // namespace footing::hal
