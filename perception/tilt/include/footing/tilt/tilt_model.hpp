// The tilt unit's angle as a function of time. The servo nods along a commanded triangle
// profile between two angles; an index switch fires once per cycle at a known phase.
// The model fits period and phase to the recent index events (least squares over the
// last kFitEvents, which averages out the switch's jitter and follows a servo that runs
// slower or faster than commanded) and reads the angle off the profile. Pure: no clock,
// no I/O, fixed capacity, O(kHistory) per call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::hal::tilt {

struct TiltProfile {
  double min_angle_rad = 0.0;     // one end of the nod (positive pitches the plane down)
  double max_angle_rad = 0.5236;  // the other end (30 degrees)
  Nanoseconds period_ns = 2 * kNsPerS;  // commanded: min -> max -> min
  // Where in the cycle the index switch fires (0: at min_angle, 0.5: at max_angle).
  double index_phase = 0.05;

  // The profile's angle at cycle phase p (any real; only its fraction counts).
  [[nodiscard]] double angle_at_phase(double p) const noexcept;
};

struct TiltModelCounters {
  std::uint64_t index_events = 0;  // accepted
  std::uint64_t bounces = 0;       // events too soon after the previous one (switch bounce)
  std::uint64_t missed = 0;        // cycles without an index event
};

class TiltModel {
 public:
  static constexpr std::size_t kHistory = 32;   // index events kept (the history angle_at serves)
  static constexpr std::size_t kFitEvents = 8;  // events the period/phase fit uses

  explicit TiltModel(TiltProfile profile) : profile_(profile) {}

  // An index event at host time t_ns (in increasing order).
  void add_index(Nanoseconds t_ns) noexcept;
  // Angle at t_ns. not_connected before the first index event; stale before the oldest
  // retained event or more than two cycles after the newest (the switch stopped firing).
  [[nodiscard]] Result<float> angle_at(Nanoseconds t_ns) const noexcept;
  [[nodiscard]] double period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] const TiltModelCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const TiltProfile& profile() const noexcept { return profile_; }
  void reset() noexcept;

 private:
  struct Anchor {
    std::int64_t cycle;
    Nanoseconds t_ns;
  };
  void refit() noexcept;
  [[nodiscard]] const Anchor& at(std::size_t i) const noexcept;  // 0 = oldest

  TiltProfile profile_;
  std::array<Anchor, kHistory> ring_{};
  std::size_t head_ = 0, size_ = 0;
  double period_ns_ = 0.0;  // fitted
  double origin_ns_ = 0.0;  // fitted time of cycle 0's index event
  TiltModelCounters counters_{};
};

}  // namespace footing::hal::tilt
