#include "footing/daemon/stream_taps.hpp"

#include <algorithm>
#include <cstring>

#include "footing/platform/record.hpp"

namespace footing::daemon {

Result<std::size_t> RecordingTransport::read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) {
  auto n = inner_->read(buffer, timeout_ns);
  if (n && *n > 0) {
    // A refused record (channel full) is counted by the channel; the driver goes on.
    (void)channel_.submit(platform::StreamId::scip_bytes, clock_.now_ns(),
                          std::as_bytes(std::span<const std::uint8_t>(buffer.data(), *n)));
  }
  return n;
}

CameraRecordTap::CameraRecordTap(platform::RecordChannel& channel)
    : channel_(channel), storage_(std::make_unique<std::byte[]>(channel.max_payload())) {
  scratch_ = std::span<std::byte>(storage_.get(), channel.max_payload());
}

void CameraRecordTap::on_raw_frame(const hal::RawFrame& frame) noexcept {
  platform::CameraFramePayloadHeader h;
  h.width = static_cast<std::uint16_t>(frame.width);
  h.height = static_cast<std::uint16_t>(frame.height);
  h.fourcc = frame.fourcc;
  h.sequence = frame.sequence;
  h.bytes_per_line = static_cast<std::uint32_t>(frame.bytes_per_line);
  const std::size_t total = sizeof h + frame.size;
  if (total > scratch_.size()) {
    ++oversized_;  // bigger than the channel's buffers (sized from camera.width/height)
    return;
  }
  std::memcpy(scratch_.data(), &h, sizeof h);
  std::memcpy(scratch_.data() + sizeof h, frame.data, frame.size);
  (void)channel_.submit(platform::StreamId::camera_frame, frame.stamp_ns,
                        std::span<const std::byte>(scratch_.data(), total));
}

bool ReplayTransport::push(std::span<const std::byte> bytes) noexcept {
  if (bytes.size() > ring_.size() - size_) {
    ++overflows_;
    return false;
  }
  for (const std::byte b : bytes) ring_[(head_ + size_++) % ring_.size()] = static_cast<std::uint8_t>(b);
  return true;
}

Result<std::size_t> ReplayTransport::read(std::span<std::uint8_t> buffer, Nanoseconds /*timeout_ns*/) {
  if (!open_) return fail(Error::not_connected);
  if (size_ == 0) {
    if (finished_) return fail(Error::not_connected);
    return std::size_t{0};  // the loop delivers the next record when it is due
  }
  const std::size_t n = std::min(buffer.size(), size_);
  for (std::size_t i = 0; i < n; ++i) buffer[i] = ring_[(head_ + i) % ring_.size()];
  head_ = (head_ + n) % ring_.size();
  size_ -= n;
  return n;
}

bool ReplayIndexLine::push(const hal::GpioEvent& ev) noexcept {
  if (size_ == ring_.size()) {
    ++overflows_;
    return false;
  }
  ring_[(head_ + size_++) % ring_.size()] = ev;
  return true;
}

Result<bool> ReplayIndexLine::wait_event(hal::GpioEvent& out, Nanoseconds /*timeout_ns*/) {
  if (size_ == 0) return false;  // the replay delivers the next record when it is due
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --size_;
  level_ = out.edge == hal::Edge::rising;
  return true;
}

}  // namespace footing::daemon
