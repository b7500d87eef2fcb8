#include "footing/hal/hokuyo/time_sync.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace footing::hal::hokuyo {
namespace {
constexpr std::int64_t kNsPerMs = 1'000'000;
}

std::int64_t StampUnwrapper::unwrap(std::uint32_t raw) noexcept {
  raw &= kStampModulus - 1U;
  if (!has_) {
    has_ = true;
    last_raw_ = raw;
    last_ = raw;
    return last_;
  }
  const std::uint32_t delta = (raw - last_raw_) & (kStampModulus - 1U);
  last_raw_ = raw;
  if (delta >= kStampModulus / 2U) {
    ++discontinuities_;  // went backwards: hold still, continue from here
    return last_;
  }
  last_ += delta;
  return last_;
}

void SensorClockModel::add_exchange(std::int64_t sent_ns, std::int64_t sensor_ms,
                                    std::int64_t received_ns) noexcept {
  const std::int64_t rtt = received_ns - sent_ns;
  if (rtt < 0) return;
  if (has_exchange_ && rtt >= exchange_rtt_ns_) return;
  has_exchange_ = true;
  exchange_rtt_ns_ = rtt;
  exchange_ref_ms_ = sensor_ms;
  // The sensor read its clock somewhere in the round trip; the midpoint is the best guess.
  // +0.5 ms: the stamp counts whole milliseconds, so on average it is half a ms behind.
  exchange_ref_ns_ = sent_ns + rtt / 2 - kNsPerMs / 2;
  latency_known_ = false;
  count_ = 0;
  head_ = 0;
}

double SensorClockModel::residual(const Sample& s) const noexcept {
  return static_cast<double>(s.arrival_ns - ref_ns_) -
         static_cast<double>(s.sensor_ms - ref_ms_) * static_cast<double>(kNsPerMs);
}

void SensorClockModel::add_arrival(std::int64_t sensor_ms, std::int64_t arrival_ns) noexcept {
  if (has_exchange_ && !latency_known_) {
    // The first scans after the exchange measure the link latency (stamp -> arrival), which
    // the arrival-based fit must subtract. Lowest value over the first bucket wins.
    const std::int64_t tm_host = exchange_ref_ns_ + (sensor_ms - exchange_ref_ms_) * kNsPerMs;
    const std::int64_t latency = std::max<std::int64_t>(0, arrival_ns - tm_host);
    if (count_ == 0 || latency < latency_ns_) latency_ns_ = latency;
    if (sensor_ms - exchange_ref_ms_ > kBucketMs) latency_known_ = true;
  }
  const Sample s{sensor_ms, arrival_ns};
  if (count_ == 0) {
    ref_ms_ = sensor_ms;
    ref_ns_ = arrival_ns;
  }
  const std::size_t newest = (head_ + kSamples - 1) % kSamples;
  if (count_ > 0 && sensor_ms / kBucketMs == ring_[newest].sensor_ms / kBucketMs) {
    // Same bucket: keep the sample that arrived with the least delay (the lower envelope
    // is where the true clock relation lies; jitter only ever adds delay).
    if (residual(s) < residual(ring_[newest])) ring_[newest] = s;
  } else {
    ring_[head_] = s;
    head_ = (head_ + 1) % kSamples;
    count_ = std::min(count_ + 1, kSamples);
  }
  refit();
}

void SensorClockModel::refit() noexcept {
  if (count_ == 0) return;
  const std::size_t oldest = (head_ + kSamples - count_) % kSamples;
  const std::size_t newest = (head_ + kSamples - 1) % kSamples;
  // Drift: least squares on the per-bucket minima, once they span enough time.
  const std::int64_t span_ms = ring_[newest].sensor_ms - ring_[oldest].sensor_ms;
  if (count_ >= 3 && span_ms >= kMinDriftSpanMs) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < count_; ++k) {
      const Sample& s = ring_[(oldest + k) % kSamples];
      const double x = static_cast<double>(s.sensor_ms - ref_ms_);
      const double y = residual(s);
      sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    const double n = static_cast<double>(count_);
    const double den = n * sxx - sx * sx;
    if (den > 0) slope_residual_ns_per_ms_ = (n * sxy - sx * sy) / den;
  }
  // Offset: the lowest sample under the fitted slope.
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < count_; ++k) {
    const Sample& s = ring_[(oldest + k) % kSamples];
    const double x = static_cast<double>(s.sensor_ms - ref_ms_);
    lowest = std::min(lowest, residual(s) - slope_residual_ns_per_ms_ * x);
  }
  intercept_ns_ = lowest - static_cast<double>(latency_ns_);
}

std::int64_t SensorClockModel::to_host_ns(std::int64_t sensor_ms) const noexcept {
  return to_host_ns(static_cast<double>(sensor_ms));
}

std::int64_t SensorClockModel::to_host_ns(double sensor_ms) const noexcept {
  if (count_ == 0) {
    if (!has_exchange_) return 0;
    return exchange_ref_ns_ +
           static_cast<std::int64_t>(std::llround((sensor_ms - static_cast<double>(exchange_ref_ms_)) * 1e6));
  }
  const double x = sensor_ms - static_cast<double>(ref_ms_);
  return ref_ns_ + static_cast<std::int64_t>(std::llround(intercept_ns_ + x * (1e6 + slope_residual_ns_per_ms_)));
}

}  // namespace footing::hal::hokuyo
