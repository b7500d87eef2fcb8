// One live-view channel's bounded queue: publishers copy a message in, the server's
// thread takes it out. Capacity (slots) and the largest message (bytes) are fixed at
// construction; nothing allocates afterwards.
//
// Producers: any thread. publish() never blocks and never allocates: it takes a
// try-lock (a second producer at the same instant is refused and counted as contended,
// as the logger does), copies the bytes into the next free slot and publishes it with a
// release store. A full queue refuses the message (counted as dropped_full): the newest
// message is the one lost, so what the server already holds stays in order.
// Consumer: one thread (the server's), through drain().
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "footing/core/clock.hpp"

namespace footing::live_view {

struct ChannelQueueCounters {
  std::uint64_t published = 0;          // accepted into the queue
  std::uint64_t dropped_full = 0;       // refused: every slot was taken
  std::uint64_t dropped_oversized = 0;  // refused: larger than the slot size
  std::uint64_t dropped_contended = 0;  // refused: another producer was writing
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_full + dropped_oversized + dropped_contended;
  }
};

class ChannelQueue {
 public:
  // Allocates capacity x max_message_bytes. capacity >= 1.
  ChannelQueue(std::size_t capacity, std::size_t max_message_bytes);
  ChannelQueue(const ChannelQueue&) = delete;
  ChannelQueue& operator=(const ChannelQueue&) = delete;

  // Copies one message in. true: queued; false: dropped and counted (see above).
  // Real-time safe: O(bytes), no allocation, no lock wait, no exception.
  bool publish(Nanoseconds stamp_ns, std::span<const std::byte> bytes) noexcept;

  // Consumer thread only: calls f(stamp_ns, bytes) for every queued message in order and
  // frees each slot after f returns. Returns how many were taken.
  template <typename F>
  std::size_t drain(F&& f) {
    std::size_t n = 0;
    std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    for (; tail != head; ++tail, ++n) {
      const std::size_t slot = static_cast<std::size_t>(tail % capacity_);
      f(stamps_[slot], std::span<const std::byte>(storage_.data() + slot * max_bytes_, sizes_[slot]));
      tail_.store(tail + 1, std::memory_order_release);
    }
    return n;
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::size_t max_message_bytes() const noexcept { return max_bytes_; }
  // Messages queued and not yet drained (a snapshot).
  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] ChannelQueueCounters counters() const noexcept;

 private:
  std::size_t capacity_;
  std::size_t max_bytes_;
  std::vector<std::byte> storage_;  // capacity_ slots of max_bytes_
  std::vector<Nanoseconds> stamps_;
  std::vector<std::size_t> sizes_;
  std::atomic_flag writing_{};
  std::atomic<std::uint64_t> head_{0};  // next slot to write (producers, under writing_)
  std::atomic<std::uint64_t> tail_{0};  // next slot to read (the consumer)
  std::atomic<std::uint64_t> published_{0}, dropped_full_{0}, dropped_oversized_{0}, dropped_contended_{0};
};

}  // namespace footing::live_view
