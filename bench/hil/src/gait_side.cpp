// See gait_side.hpp.
#include "gait_side.hpp"

#include <cstdio>

#include "footing/platform/candump_log.hpp"

namespace footing::bench::hil {

namespace {

constexpr Nanoseconds kDecisionPeriodNs = 20 * kNsPerMs;

}  // namespace

void GaitSide::receive(hal::CanBus& rx, ScenarioResult& result) {
  while (true) {
    auto r = rx.receive(frame_, 0);
    if (!r || !*r) break;
    ++result.can_frames;
    result.can_trace.push_back(platform::format_candump_line(frame_, "vcan0", frame_.stamp_ns - t0_ns_));
    (void)receiver_.on_frame(frame_.id, frame_.extended, frame_.data.data(), frame_.len,
                             static_cast<std::uint32_t>((frame_.stamp_ns - t0_ns_) / kNsPerMs));
  }
}

const loco::GaitDecision* GaitSide::decide(Nanoseconds now_ns, ScenarioResult& result) {
  if (now_ns < next_decision_ns_) return nullptr;
  const auto now_ms = static_cast<std::uint32_t>((now_ns - t0_ns_) / kNsPerMs);
  receiver_.poll(now_ms);
  decision_ = selector_.update(receiver_, now_ms);
  const loco::GaitDecision& d = decision_;
  if (d.reason != last_reason_ || d.active_class != last_active_) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3f %s %s %s", static_cast<double>(now_ms) / 1000.0,
                  loco::to_string(d.params.gait), loco::to_string(d.active_class), loco::to_string(d.reason));
    result.gait_log.emplace_back(buf);
    last_reason_ = d.reason;
    last_active_ = d.active_class;
  }
  next_decision_ns_ += kDecisionPeriodNs;
  return &decision_;
}

}  // namespace footing::bench::hil
