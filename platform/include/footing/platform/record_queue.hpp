// The recorder: raw reads from acquisition threads, written to disk on a thread of its
// own so that file I/O never delays acquisition or the loop.
//
//   Recorder rec(std::move(writer));
//   RecordChannel& laser = rec.add_channel(16, 4096);      // start-up, per producer thread
//   RecordChannel& camera = rec.add_channel(8, 640 * 480 * 2 + 16);
//   rec.start();
//   laser.submit(StreamId::scip_bytes, stamp_ns, bytes);  // acquisition thread
//   rec.stop();                                            // drains, then joins
//
// A RecordChannel is one SpscPool of preallocated buffers: submit() copies the bytes
// into the producer's slot and publishes it. A full channel (the disk is slower than
// the sensor) or a payload over the channel's max_payload refuses the record and counts
// it in dropped(); acquisition is never held up. The recorder thread drains every
// channel, writes in arrival order per channel, and sleeps on an eventfd (woken by
// submit, at most 100 ms) when there is nothing to do.
//
// Allocation: add_channel() and start() allocate; submit() does not. Thread safety: one
// producer thread per channel; add_channel() only before start().
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "footing/core/counters.hpp"
#include "footing/platform/queue.hpp"
#include "footing/platform/record.hpp"

namespace footing::platform {

class RecordChannel {
 public:
  // Records submitted but refused: channel full or payload over max_payload.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.value(); }
  [[nodiscard]] std::uint64_t submitted() const noexcept { return submitted_.value(); }
  [[nodiscard]] std::size_t max_payload() const noexcept { return max_payload_; }

  // Producer thread. true: queued for the disk; false: refused and counted.
  bool submit(StreamId stream, Nanoseconds stamp_ns, std::span<const std::byte> payload) noexcept;

 private:
  friend class Recorder;
  struct Chunk {
    StreamId stream = StreamId::annotation;
    Nanoseconds stamp_ns = 0;
    std::size_t size = 0;
    std::vector<std::byte> data;
  };
  RecordChannel(std::size_t slots, std::size_t max_payload, int wake_fd);

  std::size_t max_payload_;
  int wake_fd_;
  SpscPool<Chunk> pool_;
  Counter submitted_;
  Counter dropped_;
};

class Recorder {
 public:
  explicit Recorder(std::unique_ptr<RecordWriter> writer);
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Before start(): a channel with `slots` buffers (>= 3) of max_payload bytes each.
  RecordChannel& add_channel(std::size_t slots, std::size_t max_payload);
  void start();
  // Writes what is queued, then joins the thread. Idempotent.
  void stop();

  [[nodiscard]] std::uint64_t written() const noexcept { return written_.value(); }
  [[nodiscard]] std::uint64_t write_errors() const noexcept { return write_errors_.value(); }
  // The writer's counters are read only after stop().
  [[nodiscard]] RecordWriter& writer() noexcept { return *writer_; }

 private:
  bool drain() noexcept;  // true if anything was written
  void run() noexcept;

  std::unique_ptr<RecordWriter> writer_;
  std::vector<std::unique_ptr<RecordChannel>> channels_;
  int wake_fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  Counter written_;
  Counter write_errors_;
};

}  // namespace footing::platform
