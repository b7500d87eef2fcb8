// Lock-free single-producer single-consumer queues of fixed capacity, over
// boost::lockfree::spsc_queue. Two shapes:
//
//   SpscQueue<T>  small trivially copyable items (events, labels, slot indices) by value.
//   SpscPool<T>   large items (LaserScan, ImageRgb8) that own heap buffers: N slots are
//                 built once at start; producer and consumer exchange slot indices, so
//                 nothing is copied and nothing allocates after construction.
//
// Overrun policy: REFUSE-NEWEST. An SPSC producer may not remove items (that is the
// consumer's side), so when the queue is full the producer's new item is refused and
// `overruns()` is incremented; the items already queued are kept. Consumers that want the
// freshest data call `consume_latest()`, which drains the queue and keeps only the newest
// item, so a slow consumer sees new data again as soon as it catches up. Size the capacity
// (configuration `queues.*`) so that overruns stay at zero in normal operation.
//
// Thread safety: exactly one producer thread and one consumer thread per queue; the
// counters may be read from any thread. Allocation: only in the constructor. Every
// operation is O(1) and wait-free except consume_latest(), O(items queued).
#pragma once

#include <boost/lockfree/spsc_queue.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <utility>
#include <vector>

#include "footing/core/counters.hpp"

namespace footing::platform {

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "SpscQueue copies items: use SpscPool for items that own memory");

 public:
  // Allocates room for `capacity` items (capacity >= 1).
  explicit SpscQueue(std::size_t capacity) : queue_(capacity), capacity_(capacity) {}

  // Producer. true: queued. false: full; the item was refused and counted as an overrun.
  bool push(const T& item) noexcept {
    if (queue_.push(item)) return true;
    overruns_.increment();
    return false;
  }

  // Consumer. true: `out` holds the oldest item. false: empty (not an error).
  bool pop(T& out) noexcept { return queue_.pop(out); }

  // Consumer. Drains the queue; true: `out` holds the newest item (older ones are
  // discarded and counted in `discarded()`).
  bool pop_latest(T& out) noexcept {
    if (!queue_.pop(out)) return false;
    T next;
    while (queue_.pop(next)) {
      out = next;
      discarded_.increment();
    }
    return true;
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  // Items queued now; exact only from the producer or consumer thread.
  [[nodiscard]] std::size_t size() const noexcept { return queue_.read_available(); }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_.value(); }
  [[nodiscard]] std::uint64_t discarded() const noexcept { return discarded_.value(); }

 private:
  boost::lockfree::spsc_queue<T> queue_;
  std::size_t capacity_;
  Counter overruns_;
  Counter discarded_;
};

// N preallocated slots of T circulating between one producer and one consumer.
//
//   Producer:  T& s = pool.producer_slot();  fill s;  pool.publish();
//   Consumer:  if (T* s = pool.consume_latest()) { use *s until the next consume call }
//
// At any time the producer owns one slot, the consumer at most one, and the rest are
// queued or free, so slots >= 3 lets the producer always publish while the consumer holds
// one. When every other slot is queued (the consumer is behind), publish() refuses the
// newest data (the producer's slot is kept and reused) and counts an overrun.
template <typename T>
class SpscPool {
 public:
  // Builds `slots` items with make(index) (start-up: may allocate). slots >= 3.
  template <typename Make>
  SpscPool(std::size_t slots, Make&& make) : filled_(slots), free_(slots) {
    slots_.reserve(slots);
    for (std::size_t i = 0; i < slots; ++i) slots_.push_back(make(i));
    producer_ = 0;
    for (std::size_t i = 1; i < slots; ++i) (void)free_.push(static_cast<std::uint32_t>(i));
  }
  explicit SpscPool(std::size_t slots) : SpscPool(slots, [](std::size_t) { return T{}; }) {}

  // Producer: the slot to fill next. Its previous contents are stale data to overwrite.
  T& producer_slot() noexcept { return slots_[producer_]; }

  // Producer: hands the filled slot to the consumer. true: published. false: the consumer
  // is behind and no slot is free; the data was refused (overrun) and the slot is reused.
  bool publish() noexcept {
    std::uint32_t next = 0;
    if (!free_.pop(next)) {
      overruns_.increment();
      return false;
    }
    (void)filled_.push(producer_);  // cannot fail: filled_ holds every slot index
    producer_ = next;
    published_.increment();
    return true;
  }

  // Consumer: the oldest published slot, or nullptr when none. Releases the slot returned
  // by the previous consume call, which must no longer be used.
  T* consume() noexcept {
    release();
    std::uint32_t i = 0;
    if (!filled_.pop(i)) return nullptr;
    consumer_ = i;
    return &slots_[i];
  }

  // Consumer: the newest published slot (older ones are released, counted in
  // discarded()), or nullptr when none was published since the last call.
  T* consume_latest() noexcept {
    release();
    std::uint32_t i = 0;
    if (!filled_.pop(i)) return nullptr;
    std::uint32_t newer = 0;
    while (filled_.pop(newer)) {
      (void)free_.push(i);
      discarded_.increment();
      i = newer;
    }
    consumer_ = i;
    return &slots_[i];
  }

  // Consumer: gives back the slot held from the last consume call (optional; the next
  // consume call does it too).
  void release() noexcept {
    if (consumer_ != kNone) {
      (void)free_.push(consumer_);
      consumer_ = kNone;
    }
  }

  [[nodiscard]] std::size_t slots() const noexcept { return slots_.size(); }
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.value(); }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_.value(); }
  [[nodiscard]] std::uint64_t discarded() const noexcept { return discarded_.value(); }

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;
  std::vector<T> slots_;
  boost::lockfree::spsc_queue<std::uint32_t> filled_;  // producer -> consumer
  boost::lockfree::spsc_queue<std::uint32_t> free_;    // consumer -> producer
  std::uint32_t producer_ = 0;                        // producer thread only
  std::uint32_t consumer_ = kNone;                    // consumer thread only
  Counter published_;
  Counter overruns_;
  Counter discarded_;
};

}  // namespace footing::platform
