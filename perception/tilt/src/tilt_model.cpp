#include "footing/tilt/tilt_model.hpp"

#include <cmath>

namespace footing::hal::tilt {

double TiltProfile::angle_at_phase(double p) const noexcept {
  const double f = p - std::floor(p);
  // Triangle: min at phase 0, max at 0.5, constant angular speed in between, so the scan
  // lines are spread evenly over the ground.
  const double up = f < 0.5 ? 2.0 * f : 2.0 * (1.0 - f);
  return min_angle_rad + (max_angle_rad - min_angle_rad) * up;
}

const TiltModel::Anchor& TiltModel::at(std::size_t i) const noexcept {
  return ring_[(head_ + kHistory - size_ + i) % kHistory];
}

void TiltModel::reset() noexcept {
  head_ = size_ = 0;
  period_ns_ = 0.0;
}

void TiltModel::add_index(Nanoseconds t_ns) noexcept {
  const double nominal = static_cast<double>(profile_.period_ns);
  std::int64_t cycle = 0;
  if (size_ > 0) {
    const Anchor& last = at(size_ - 1);
    const double period = period_ns_ > 0 ? period_ns_ : nominal;
    const double cycles = static_cast<double>(t_ns - last.t_ns) / period;
    if (cycles < 0.5) {
      ++counters_.bounces;
      return;
    }
    const auto step = static_cast<std::int64_t>(std::llround(cycles));
    if (step > 1) counters_.missed += static_cast<std::uint64_t>(step - 1);
    cycle = last.cycle + step;
  }
  ring_[head_] = Anchor{cycle, t_ns};
  head_ = (head_ + 1) % kHistory;
  if (size_ < kHistory) ++size_;
  ++counters_.index_events;
  refit();
}

void TiltModel::refit() noexcept {
  const double nominal = static_cast<double>(profile_.period_ns);
  const std::size_t n = size_ < kFitEvents ? size_ : kFitEvents;
  const Anchor& newest = at(size_ - 1);
  if (n < 2) {
    period_ns_ = nominal;
    origin_ns_ = static_cast<double>(newest.t_ns) - static_cast<double>(newest.cycle) * nominal;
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
  const double period = den > 0 ? (dn * sxy - sx * sy) / den : nominal;
  const double intercept = (sy - period * sx) / dn;  // fitted time of the newest cycle
  period_ns_ = period;
  origin_ns_ = static_cast<double>(newest.t_ns) + intercept - static_cast<double>(newest.cycle) * period;
}

Result<float> TiltModel::angle_at(Nanoseconds t_ns) const noexcept {
  if (size_ == 0) return fail(Error::not_connected);
  if (t_ns < at(0).t_ns) return fail(Error::stale);
  if (static_cast<double>(t_ns - at(size_ - 1).t_ns) > 2.0 * period_ns_) return fail(Error::stale);
  const double cycles = (static_cast<double>(t_ns) - origin_ns_) / period_ns_;
  return static_cast<float>(profile_.angle_at_phase(profile_.index_phase + cycles));
}

}  // namespace footing::hal::tilt
