// The tilt unit's angle as a function of time. The servo nods along a commanded triangle
// wave between two angles; an index switch fires once per cycle at a known phase.
// The model fits period and phase to the recent index events (least squares over the
// last kFitEvents, which averages out the switch's jitter and follows a servo that runs
// slower or faster than commanded) and reads the angle off the wave. Pure: no clock,
// no I/O, fixed capacity, O(kHistory) per call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::tilt {

// The commanded nod: a triangle wave of the tilt angle against time, one cycle
// min -> max -> min per period. (The history of measured or placed angles is
// geometry::TiltHistory.)
struct TiltWave {
  // The commanded period's range: a servo nods in 0.2 s at the fastest and a full nod
  // slower than a minute is no sweep. The loaders refuse anything outside it by field
  // name (tilt.period_s in the configuration and in scenes); TiltModel clamps to it.
  static constexpr Nanoseconds kMinPeriodNs = 200 * kNsPerMs;
  static constexpr Nanoseconds kMaxPeriodNs = 60 * kNsPerS;

  double min_angle_rad = 0.0;           // one end of the nod (positive pitches the plane down)
  double max_angle_rad = 0.5236;        // the other end (30 degrees)
  Nanoseconds period_ns = 2 * kNsPerS;  // commanded: min -> max -> min
  // Where in the cycle the index switch fires (0: at min_angle, 0.5: at max_angle).
  double index_phase = 0.05;

  // The wave's angle at cycle phase p (any real; only its fraction counts).
  [[nodiscard]] double angle_at_phase(double p) const noexcept;
};

struct TiltModelCounters {
  std::uint64_t index_events = 0;  // accepted
  std::uint64_t bounces = 0;       // events too soon after the previous one (switch bounce)
  std::uint64_t missed = 0;        // cycles without an index event (saturates)
  std::uint64_t restarts = 0;      // history dropped: an event out of order by more than a
                                   // cycle, or after a gap of more than kMaxGapCycles
};

class TiltModel {
 public:
  static constexpr std::size_t kHistory = 32;   // index events kept (the history angle_at serves)
  static constexpr std::size_t kFitEvents = 8;  // events the period/phase fit uses
  // A longer silence of the switch starts the history afresh, which keeps every cycle
  // count and time difference the fit sees small (no overflow for any stamps).
  static constexpr std::int64_t kMaxGapCycles = 1000;

  // wave.period_ns is clamped to [kMinPeriodNs, kMaxPeriodNs].
  explicit TiltModel(TiltWave wave) noexcept;

  // An index event at host time t_ns (in increasing order; any value is safe).
  void add_index(Nanoseconds t_ns) noexcept;
  // Angle at t_ns. not_connected before the first index event; stale before the oldest
  // retained event or more than two cycles after the newest (the switch stopped firing).
  // The phase is computed relative to the newest event, so it is as precise at any stamp.
  [[nodiscard]] Result<float> angle_at(Nanoseconds t_ns) const noexcept;
  [[nodiscard]] double period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] const TiltModelCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const TiltWave& wave() const noexcept { return wave_; }
  void reset() noexcept;

 private:
  struct Anchor {
    std::int64_t cycle;
    Nanoseconds t_ns;
  };
  void refit() noexcept;
  [[nodiscard]] const Anchor& at(std::size_t i) const noexcept;  // 0 = oldest

  TiltWave wave_;
  std::array<Anchor, kHistory> ring_{};
  std::size_t head_ = 0, size_ = 0;
  double period_ns_ = 0.0;      // fitted
  double newest_fit_ns_ = 0.0;  // fitted time of the newest event's cycle, minus its stamp
  TiltModelCounters counters_{};
};

}  // namespace footing::tilt
