// Scan-to-CAN latency, counted into fixed 0.1 ms bins (0..500 ms, the last bin holds
// everything above) so percentiles cost no allocation and no sorting in the loop.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "footing/core/clock.hpp"

namespace footing::daemon {

class LatencyHistogram {
 public:
  static constexpr Nanoseconds kBinNs = 100'000;  // 0.1 ms
  static constexpr std::size_t kBins = 5000;

  void add(Nanoseconds latency_ns) noexcept {
    const auto bin = latency_ns <= 0
                         ? std::size_t{0}
                         : static_cast<std::size_t>(std::min<Nanoseconds>(latency_ns / kBinNs, kBins - 1));
    ++bins_[bin];
    ++count_;
    if (latency_ns > max_ns_) max_ns_ = latency_ns;
  }
  // The q-quantile (0..1) as the upper edge of its bin, in ms; 0 when empty.
  [[nodiscard]] double quantile_ms(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= target) return static_cast<double>(i + 1) * static_cast<double>(kBinNs) / 1e6;
    }
    return static_cast<double>(kBins) * static_cast<double>(kBinNs) / 1e6;
  }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] double max_ms() const noexcept { return static_cast<double>(max_ns_) / 1e6; }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  Nanoseconds max_ns_ = 0;
};

}  // namespace footing::daemon
