// Where raw device streams are copied for --record and served back for --replay:
//
//   RecordingTransport  a ByteTransport decorator: every read's bytes go to a record
//                       channel (scip_bytes) stamped with the same clock the driver uses
//   CameraRecordTap     a RawFrameObserver: every raw frame goes to a record channel
//                       (camera_frame: CameraFramePayloadHeader + the bytes)
//   ReplayTransport     a ByteTransport the replay fills from a recording; the Hokuyo
//                       driver in listen() mode reads it as if from the sensor
//   ReplayIndexLine     a GpioInput the replay fills with the recorded index edges; the
//                       loop's IndexTap reads it as it reads the live switch
//
// Submitting never blocks; a full channel drops the record and counts it (the channel's
// dropped()). No allocation after construction.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "footing/hal/camera.hpp"
#include "footing/hal/gpio.hpp"
#include "footing/hal/hokuyo/transport.hpp"
#include "footing/platform/record_queue.hpp"

namespace footing::daemon {

class RecordingTransport final : public hal::hokuyo::ByteTransport {
 public:
  RecordingTransport(std::unique_ptr<hal::hokuyo::ByteTransport> inner, platform::RecordChannel& channel,
                     const Clock& clock)
      : inner_(std::move(inner)), channel_(channel), clock_(clock) {}
  Status open(Nanoseconds timeout_ns) override { return inner_->open(timeout_ns); }
  void close() noexcept override { inner_->close(); }
  Result<std::size_t> read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) override;
  Status write(std::span<const std::uint8_t> bytes, Nanoseconds timeout_ns) override {
    return inner_->write(bytes, timeout_ns);
  }
  [[nodiscard]] bool is_open() const noexcept override { return inner_->is_open(); }
  [[nodiscard]] std::string describe() const override { return inner_->describe() + " (recorded)"; }

 private:
  std::unique_ptr<hal::hokuyo::ByteTransport> inner_;
  platform::RecordChannel& channel_;
  const Clock& clock_;
};

class CameraRecordTap final : public hal::RawFrameObserver {
 public:
  explicit CameraRecordTap(platform::RecordChannel& channel);
  void on_raw_frame(const hal::RawFrame& frame) noexcept override;
  // Frames not recorded because they exceed the channel's buffers (the channel's
  // dropped() counts the ones refused for a full channel).
  [[nodiscard]] std::uint64_t oversized() const noexcept {
    return oversized_.load(std::memory_order_relaxed);
  }

 private:
  platform::RecordChannel& channel_;
  std::span<std::byte> scratch_;  // header + frame, sized to the channel's max payload
  std::unique_ptr<std::byte[]> storage_;
  std::atomic<std::uint64_t> oversized_{0};  // written by the camera thread, read at stop
};

class ReplayTransport final : public hal::hokuyo::ByteTransport {
 public:
  static constexpr std::size_t kCapacity = 64 * 1024;

  // The loop: bytes of one scip_bytes record. false: no room (counted in overflows()).
  bool push(std::span<const std::byte> bytes) noexcept;
  // The recording has no more laser bytes: once drained, read() reports the end.
  void finish() noexcept { finished_ = true; }

  Status open(Nanoseconds /*timeout_ns*/) override {
    open_ = true;
    return ok();
  }
  void close() noexcept override { open_ = false; }
  Result<std::size_t> read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) override;
  // Commands are not sent anywhere: a recording cannot answer.
  Status write(std::span<const std::uint8_t> /*bytes*/, Nanoseconds /*timeout_ns*/) override {
    ++writes_ignored_;
    return ok();
  }
  [[nodiscard]] bool is_open() const noexcept override { return open_; }
  [[nodiscard]] std::string describe() const override { return "replay"; }
  [[nodiscard]] std::uint64_t overflows() const noexcept { return overflows_; }
  [[nodiscard]] std::uint64_t writes_ignored() const noexcept { return writes_ignored_; }

 private:
  std::array<std::uint8_t, kCapacity> ring_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  bool open_ = false;
  bool finished_ = false;
  std::uint64_t overflows_ = 0;
  std::uint64_t writes_ignored_ = 0;
};

class ReplayIndexLine final : public hal::GpioInput {
 public:
  static constexpr std::size_t kCapacity = 16;

  // The replay: one recorded edge. false: no room (counted in overflows()); the replay
  // hands the loop one record at a time, so a drained line never fills.
  bool push(const hal::GpioEvent& ev) noexcept;

  // The next pushed edge, oldest first; false when none (never waits).
  Result<bool> wait_event(hal::GpioEvent& out, Nanoseconds timeout_ns) override;
  // The level after the last edge read.
  [[nodiscard]] Result<bool> level() const override { return level_; }
  [[nodiscard]] std::uint64_t overflows() const noexcept { return overflows_; }

 private:
  std::array<hal::GpioEvent, kCapacity> ring_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  bool level_ = false;
  std::uint64_t overflows_ = 0;
};

}  // namespace footing::daemon
