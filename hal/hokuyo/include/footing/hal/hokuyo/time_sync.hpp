// Sensor time to host time. The Hokuyo stamps each scan with a 24-bit millisecond
// counter (wraps every 2^24 ms = 4 h 39 min 37 s) on its own oscillator. StampUnwrapper
// makes it a 64-bit count that only grows; SensorClockModel maps it onto the host's
// monotonic clock: offset from TM exchanges, drift (and a refined offset) from the
// arrival times of streamed scans, updated with every scan. Pure: no clock, no I/O,
// no allocation (fixed ring of samples).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace footing::hal::hokuyo {

inline constexpr std::uint32_t kStampModulus = 1U << 24U;

class StampUnwrapper {
 public:
  // Unwrapped stamp of `raw` (24 bits). A step backwards of more than half the range is
  // not a wrap but a discontinuity (a sensor reset): the result then holds still and
  // counting resumes from there, so the output never decreases. O(1).
  std::int64_t unwrap(std::uint32_t raw) noexcept;
  void reset() noexcept { has_ = false; }
  [[nodiscard]] std::uint64_t discontinuities() const noexcept { return discontinuities_; }

 private:
  bool has_ = false;
  std::uint32_t last_raw_ = 0;
  std::int64_t last_ = 0;
  std::uint64_t discontinuities_ = 0;
};

class SensorClockModel {
 public:
  static constexpr std::size_t kSamples = 64;            // ring of arrival samples
  static constexpr std::int64_t kBucketMs = 500;         // one (lowest-delay) sample per bucket
  static constexpr std::int64_t kMinDriftSpanMs = 2000;  // fit drift only over this much time

  // One TM1 exchange: host time just before the request was written, the sensor's
  // (unwrapped) stamp in the reply, host time the reply arrived. The exchange with the
  // shortest round trip sets the offset (its midpoint), error <= round trip / 2.
  void add_exchange(std::int64_t sent_ns, std::int64_t sensor_ms, std::int64_t received_ns) noexcept;

  // A streamed scan: its unwrapped stamp and the host time its first byte arrived.
  void add_arrival(std::int64_t sensor_ms, std::int64_t arrival_ns) noexcept;

  // Host time of sensor time `sensor_ms`. Before any sample: 0 (check synced()).
  [[nodiscard]] std::int64_t to_host_ns(std::int64_t sensor_ms) const noexcept;
  [[nodiscard]] std::int64_t to_host_ns(double sensor_ms) const noexcept;
  [[nodiscard]] bool synced() const noexcept { return has_exchange_ || count_ > 0; }
  // Sensor clock rate error: positive when the sensor's millisecond is shorter than the host's.
  [[nodiscard]] double drift_ppm() const noexcept { return -slope_residual_ns_per_ms_; }  // 1 ns per ms = 1 ppm
  // Transmission latency measured right after the TM exchange (0 without one).
  [[nodiscard]] std::int64_t latency_ns() const noexcept { return latency_ns_; }
  void reset() noexcept { *this = SensorClockModel{}; }

 private:
  struct Sample {
    std::int64_t sensor_ms;
    std::int64_t arrival_ns;
  };
  void refit() noexcept;
  // The residual of a sample against the nominal 1 ms = 1e6 ns mapping from the reference.
  [[nodiscard]] double residual(const Sample& s) const noexcept;

  bool has_exchange_ = false;
  std::int64_t exchange_rtt_ns_ = 0;
  std::int64_t exchange_ref_ms_ = 0;
  std::int64_t exchange_ref_ns_ = 0;  // host time of exchange_ref_ms_

  bool latency_known_ = false;
  std::int64_t latency_ns_ = 0;

  std::array<Sample, kSamples> ring_{};
  std::size_t head_ = 0;   // next slot to write
  std::size_t count_ = 0;
  std::int64_t ref_ms_ = 0;  // reference point of the fitted line
  std::int64_t ref_ns_ = 0;
  double slope_residual_ns_per_ms_ = 0.0;  // fitted slope minus 1e6
  double intercept_ns_ = 0.0;              // lower envelope at ref_ms_, latency removed
};

}  // namespace footing::hal::hokuyo
