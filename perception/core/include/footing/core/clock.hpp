// Time in Footing: signed 64-bit nanoseconds on a monotonic clock. Every sample carries
// a stamp from this clock. Code never reads the system clock directly: it is handed a
// Clock, so tests and the bench run on SimClock and are reproducible.
#pragma once

#include <atomic>
#include <cstdint>

namespace footing {

using Nanoseconds = std::int64_t;

inline constexpr Nanoseconds kNsPerUs = 1'000;
inline constexpr Nanoseconds kNsPerMs = 1'000'000;
inline constexpr Nanoseconds kNsPerS = 1'000'000'000;

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic nanoseconds since an arbitrary epoch. Thread-safe, never blocks.
  [[nodiscard]] virtual Nanoseconds now_ns() const noexcept = 0;
};

// A clock that moves only when told to. Thread-safe: readers on other threads see
// the latest set_ns/advance_ns. Time never goes backwards (set_ns to the past is ignored).
class SimClock final : public Clock {
 public:
  explicit SimClock(Nanoseconds start_ns = 0) noexcept : now_ns_(start_ns) {}

  [[nodiscard]] Nanoseconds now_ns() const noexcept override {
    return now_ns_.load(std::memory_order_acquire);
  }
  void advance_ns(Nanoseconds delta_ns) noexcept {
    if (delta_ns > 0) now_ns_.fetch_add(delta_ns, std::memory_order_acq_rel);
  }
  void set_ns(Nanoseconds t_ns) noexcept {
    Nanoseconds cur = now_ns_.load(std::memory_order_acquire);
    while (t_ns > cur && !now_ns_.compare_exchange_weak(cur, t_ns, std::memory_order_acq_rel)) {
    }
  }

 private:
  std::atomic<Nanoseconds> now_ns_;
};

}  // namespace footing
