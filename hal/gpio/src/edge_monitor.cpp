#include "footing/hal/gpio/edge_monitor.hpp"

#include <algorithm>

namespace footing::hal::gpio {

void EStopMonitor::poll() noexcept {
  GpioEvent ev{};
  for (int i = 0; i < 64; ++i) {  // bounded: a chattering line cannot hold the loop
    auto r = input_.wait_event(ev, 0);
    if (!r) {
      ++read_errors_;
      faulted_ = true;
      return;
    }
    if (!*r) break;
    faulted_ = false;
    const bool engage = ev.edge == engage_;
    if (engage && !engaged_) ++engagements_;
    engaged_ = engage;
  }
}

void SyncPulseMatcher::add_pulse(Nanoseconds stamp_ns) noexcept {
  ring_[head_] = stamp_ns;
  head_ = (head_ + 1) % kPulses;
  ++count_;
}

void SyncPulseMatcher::poll(GpioInput& input) noexcept {
  GpioEvent ev{};
  for (int i = 0; i < 64; ++i) {
    auto r = input.wait_event(ev, 0);
    if (!r || !*r) return;
    if (ev.edge == Edge::rising) add_pulse(ev.stamp_ns);
  }
}

std::optional<Nanoseconds> SyncPulseMatcher::match(Nanoseconds arrival_ns, Nanoseconds max_latency_ns) const noexcept {
  std::optional<Nanoseconds> best;
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count_, kPulses));
  for (std::size_t i = 0; i < n; ++i) {
    const Nanoseconds p = ring_[i];
    if (p <= arrival_ns && arrival_ns - p <= max_latency_ns && (!best || p > *best)) best = p;
  }
  return best;
}

}  // namespace footing::hal::gpio
