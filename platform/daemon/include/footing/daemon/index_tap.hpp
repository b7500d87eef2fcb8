// The tilt index switch as the daemon sees it: a GpioInput decorator that passes every
// edge on to its reader (the tilt unit, which keeps its own model) and keeps a copy in
// a fixed ring, so the loop can hand the same edges to the terrain pipeline and the
// recorder. One thread (the loop) reads and drains it. No allocation after construction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "footing/hal/gpio.hpp"

namespace footing::daemon {

class IndexTap final : public hal::GpioInput {
 public:
  explicit IndexTap(hal::GpioInput& line) : line_(line) {}

  Result<bool> wait_event(hal::GpioEvent& out, Nanoseconds timeout_ns) override {
    auto r = line_.wait_event(out, timeout_ns);
    if (r && *r) {
      if (count_ == ring_.size()) {
        ++overflows_;  // the loop did not drain in time: the oldest copy is lost
        head_ = (head_ + 1) % ring_.size();
        --count_;
      }
      ring_[(head_ + count_) % ring_.size()] = out;
      ++count_;
    }
    return r;
  }
  [[nodiscard]] Result<bool> level() const override { return line_.level(); }

  // Reads every pending edge from the line (when nobody else does), at most `max`.
  // Returns false when the line reported an error.
  bool pump(std::size_t max = 16) noexcept {
    hal::GpioEvent ev{};
    for (std::size_t i = 0; i < max; ++i) {
      auto r = wait_event(ev, 0);
      if (!r) return false;
      if (!*r) break;
    }
    return true;
  }
  // Calls f(event) for each copied edge, oldest first, and forgets them.
  template <typename F>
  void drain(F&& f) {
    while (count_ > 0) {
      const hal::GpioEvent ev = ring_[head_];
      head_ = (head_ + 1) % ring_.size();
      --count_;
      f(ev);
    }
  }
  [[nodiscard]] std::uint64_t overflows() const noexcept { return overflows_; }

 private:
  hal::GpioInput& line_;
  std::array<hal::GpioEvent, 64> ring_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t overflows_ = 0;
};

// The simulated tilt unit's index switch: a rising edge at first_ns + n * period_ns on
// the given clock, as the servo's end switch closes once per nod. Never waits (the loop
// polls it with timeout 0).
class ClockedIndexLine final : public hal::GpioInput {
 public:
  ClockedIndexLine(const Clock& clock, Nanoseconds first_ns, Nanoseconds period_ns)
      : clock_(clock), next_ns_(first_ns), period_ns_(period_ns) {}
  Result<bool> wait_event(hal::GpioEvent& out, Nanoseconds /*timeout_ns*/) override {
    if (clock_.now_ns() < next_ns_) return false;
    out = {hal::Edge::rising, next_ns_};
    next_ns_ += period_ns_;
    return true;
  }
  [[nodiscard]] Result<bool> level() const override { return false; }

 private:
  const Clock& clock_;
  Nanoseconds next_ns_;
  Nanoseconds period_ns_;
};

}  // namespace footing::daemon
