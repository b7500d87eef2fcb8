#include "footing/live_view/channel_queue.hpp"

#include <algorithm>
#include <cstring>

namespace footing::live_view {

ChannelQueue::ChannelQueue(std::size_t capacity, std::size_t max_message_bytes)
    : capacity_(std::max<std::size_t>(1, capacity)),
      max_bytes_(max_message_bytes),
      storage_(capacity_ * max_bytes_),
      stamps_(capacity_, 0),
      sizes_(capacity_, 0) {}

bool ChannelQueue::publish(Nanoseconds stamp_ns, std::span<const std::byte> bytes) noexcept {
  if (bytes.size() > max_bytes_) {
    dropped_oversized_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (writing_.test_and_set(std::memory_order_acquire)) {
    dropped_contended_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  bool ok = false;
  if (head - tail_.load(std::memory_order_acquire) >= capacity_) {
    dropped_full_.fetch_add(1, std::memory_order_relaxed);
  } else {
    const std::size_t slot = static_cast<std::size_t>(head % capacity_);
    if (!bytes.empty()) std::memcpy(storage_.data() + slot * max_bytes_, bytes.data(), bytes.size());
    sizes_[slot] = bytes.size();
    stamps_[slot] = stamp_ns;
    head_.store(head + 1, std::memory_order_release);
    published_.fetch_add(1, std::memory_order_relaxed);
    ok = true;
  }
  writing_.clear(std::memory_order_release);
  return ok;
}

std::size_t ChannelQueue::size() const noexcept {
  return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                  tail_.load(std::memory_order_acquire));
}

ChannelQueueCounters ChannelQueue::counters() const noexcept {
  return {published_.load(std::memory_order_relaxed), dropped_full_.load(std::memory_order_relaxed),
          dropped_oversized_.load(std::memory_order_relaxed),
          dropped_contended_.load(std::memory_order_relaxed)};
}

}  // namespace footing::live_view
