// Fault counters. Every fault a component sees increments a named counter; counters
// are read from other threads (health, heartbeat), so they are relaxed atomics.
#pragma once

#include <atomic>
#include <cstdint>

namespace footing {

class Counter {
 public:
  void increment(std::uint64_t n = 1) noexcept { value_.fetch_add(n, std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t value() const noexcept { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> value_{0};
};

}  // namespace footing
