#include "footing/sim/devices/world_range_source.hpp"

#include <algorithm>

#include "footing/core/laser_scan.hpp"

namespace footing::sim {

double tilt_rate_radps(const world::World& world, Nanoseconds t_ns, Nanoseconds scan_period_ns) noexcept {
  if (scan_period_ns <= 0) return 0.0;
  const double d_rad = world.tilt_at_rad(t_ns + scan_period_ns) - world.tilt_at_rad(t_ns);
  return d_rad / (static_cast<double>(scan_period_ns) * 1e-9);
}

WorldRangeSource::WorldRangeSource(const world::World& world, std::size_t history)
    : world_(world), history_(std::max<std::size_t>(history, 1)) {
  scratch_.resize(kUtm30lxStepCount);
}

void WorldRangeSource::fill_scan(std::uint64_t /*scan_index*/, std::uint16_t first_step, std::uint16_t cluster,
                                 std::span<std::uint32_t> range_mm, std::span<std::uint32_t> intensity) {
  const std::uint32_t stamp_ms = sensor_ != nullptr ? sensor_->stamp_ms() : 0U;
  const std::uint32_t elapsed_ms = (stamp_ms - initial_stamp_ms_) & 0xFFFFFFU;
  // The stamp marks the mirror at step 0 (as the driver reads it); a window's first step
  // comes first_step step periods later.
  const Nanoseconds t_ns = static_cast<Nanoseconds>(elapsed_ms) * kNsPerMs +
                           static_cast<Nanoseconds>(first_step) * world::ScanGeometry{}.step_period_ns();
  const auto tilt_rad = static_cast<float>(world_.tilt_at_rad(t_ns));

  // Cast every step of the window, then merge clusters as the sensor does (the nearest
  // range of the cluster; intensity of that step).
  const std::size_t values = range_mm.size();
  const auto c = static_cast<std::size_t>(std::max<std::uint16_t>(cluster, 1));
  world::ScanGeometry geom;
  geom.first_step = first_step;
  geom.last_step = static_cast<std::uint16_t>(first_step + values * c - 1);
  // The servo does not stop for a scan: at 0.67 rad/s (kerb_road) the last step of a full
  // scan is 12 mrad further on than the first.
  geom.tilt_rate_radps = tilt_rate_radps(world_, t_ns, geom.scan_period_ns);
  scratch_.resize(geom.step_count());
  ScanTruth truth;
  truth.stamp_ms = stamp_ms;
  truth.world_ns = t_ns;
  truth.tilt_rad = tilt_rad;
  truth.first_step = first_step;
  truth.cluster = cluster;
  truth.steps.resize(values);
  if (!world_.scan(t_ns, tilt_rad, scratch_, geom)) {
    std::fill(range_mm.begin(), range_mm.end(), 0U);
    std::fill(intensity.begin(), intensity.end(), 0U);
  } else {
    for (std::size_t v = 0; v < values; ++v) {
      std::size_t best = v * c;
      for (std::size_t k = v * c; k < (v + 1) * c; ++k) {
        const bool k_valid = scratch_[k].range_mm_or_code >= world::kScipDminMm;
        const bool best_valid = scratch_[best].range_mm_or_code >= world::kScipDminMm;
        if (k_valid && (!best_valid || scratch_[k].range_mm_or_code < scratch_[best].range_mm_or_code)) best = k;
      }
      range_mm[v] = scratch_[best].range_mm_or_code;
      if (v < intensity.size()) intensity[v] = scratch_[best].intensity;
      truth.steps[v] = scratch_[best];
    }
  }
  truth_.push_back(std::move(truth));
  while (truth_.size() > history_) truth_.pop_front();
  ++scans_cast_;
}

const ScanTruth* WorldRangeSource::truth_for_stamp(std::uint32_t stamp_ms) const noexcept {
  for (auto it = truth_.rbegin(); it != truth_.rend(); ++it) {
    if (it->stamp_ms == (stamp_ms & 0xFFFFFFU)) return &*it;
  }
  return nullptr;
}

}  // namespace footing::sim
