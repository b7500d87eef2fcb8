#include "footing/tilt/tilt_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "footing/core/time_math.hpp"

namespace footing::tilt {

double TiltWave::angle_at_phase(double p) const noexcept {
  const double f = p - std::floor(p);
  // Triangle: min at phase 0, max at 0.5, constant angular speed in between, so the scan
  // lines are spread evenly over the ground.
  const double up = f < 0.5 ? 2.0 * f : 2.0 * (1.0 - f);
  return min_angle_rad + (max_angle_rad - min_angle_rad) * up;
}

const TiltModel::Anchor& TiltModel::at(std::size_t i) const noexcept {
  return ring_[(head_ + kHistory - size_ + i) % kHistory];
}

TiltModel::TiltModel(TiltWave wave) noexcept : wave_(wave) {
  wave_.period_ns = std::clamp(wave_.period_ns, TiltWave::kMinPeriodNs, TiltWave::kMaxPeriodNs);
}

void TiltModel::reset() noexcept {
  head_ = size_ = 0;
  period_ns_ = 0.0;
}

void TiltModel::add_index(Nanoseconds t_ns) noexcept {
  const double nominal = static_cast<double>(wave_.period_ns);
  std::int64_t cycle = 0;
  if (size_ > 0) {
    const Anchor& last = at(size_ - 1);
    const double period = period_ns_ > 0 ? period_ns_ : nominal;
    // Saturated, the difference of any two stamps is finite; so is `cycles`.
    const double cycles = static_cast<double>(saturating_sub_ns(t_ns, last.t_ns)) / period;
    if (cycles < -1.0 || cycles > static_cast<double>(kMaxGapCycles)) {
      // Time jumped (a clock reset, a replay spliced from two runs, a dead switch): the
      // old anchors say nothing about the new cycles.
      ++counters_.restarts;
      if (cycles > 0.0) {
        const double gap = std::min(cycles - 1.0, 1e18);
        const auto lost = static_cast<std::uint64_t>(gap);
        counters_.missed = lost > std::numeric_limits<std::uint64_t>::max() - counters_.missed
                               ? std::numeric_limits<std::uint64_t>::max()
                               : counters_.missed + lost;
      }
      head_ = size_ = 0;
    } else if (cycles < 0.5) {
      ++counters_.bounces;
      return;
    } else {
      const auto step = static_cast<std::int64_t>(std::llround(cycles));  // 1..kMaxGapCycles
      if (step > 1) counters_.missed += static_cast<std::uint64_t>(step - 1);
      cycle = last.cycle + step;
    }
  }
  ring_[head_] = Anchor{cycle, t_ns};
  head_ = (head_ + 1) % kHistory;
  if (size_ < kHistory) ++size_;
  ++counters_.index_events;
  refit();
}

void TiltModel::refit() noexcept {
  const double nominal = static_cast<double>(wave_.period_ns);
  const std::size_t n = size_ < kFitEvents ? size_ : kFitEvents;
  const Anchor& newest = at(size_ - 1);
  if (n < 2) {
    period_ns_ = nominal;
    newest_fit_ns_ = 0.0;
    return;
  }
  // Least squares t = origin + cycle * period, relative to the newest event for precision.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = size_ - n; i < size_; ++i) {
    const double x = static_cast<double>(at(i).cycle - newest.cycle);
    const double y = static_cast<double>(at(i).t_ns - newest.t_ns);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double dn = static_cast<double>(n);
  const double den = dn * sxx - sx * sx;
  double period = den > 0 ? (dn * sxy - sx * sy) / den : nominal;
  // A servo runs a little off its command, not at half or twice the speed: a fit outside
  // that is an artefact of few or odd events (and would stretch the cycle counts).
  if (!(period >= 0.5 * nominal && period <= 2.0 * nominal)) period = nominal;
  period_ns_ = period;
  newest_fit_ns_ = (sy - period * sx) / dn;  // fitted time of the newest cycle
}

Result<float> TiltModel::angle_at(Nanoseconds t_ns) const noexcept {
  if (size_ == 0) return fail(Error::not_connected);
  if (t_ns < at(0).t_ns) return fail(Error::stale);
  const Anchor& newest = at(size_ - 1);
  // Ring anchors are at most kHistory * kMaxGapCycles periods apart and t_ns is not
  // before the oldest: the difference is small, except for a far-future t_ns, which
  // saturates and is stale.
  const double since_ns = static_cast<double>(saturating_sub_ns(t_ns, newest.t_ns));
  if (since_ns > 2.0 * period_ns_) return fail(Error::stale);
  // The newest event's cycle number is a whole number: only the fraction counts.
  const double cycles = (since_ns - newest_fit_ns_) / period_ns_;
  return static_cast<float>(wave_.angle_at_phase(wave_.index_phase + cycles));
}

}  // namespace footing::tilt
