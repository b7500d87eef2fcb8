// Feeds the simulated Hokuyo from the simulated world: each scan the sensor emits is
// ray-cast in the World at the sensor's time, each step at the tilt angle of its own time
// (the servo keeps nodding during the 25 ms of a scan), and the ground truth of every step is kept for scoring, keyed by the sensor stamp the scan
// carries on the wire.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::sim {

// The ground truth of one emitted scan.
struct ScanTruth {
  std::uint32_t stamp_ms = 0;   // 24-bit sensor stamp, as sent
  Nanoseconds world_ns = 0;     // world time of the scan's first step
  float tilt_rad = 0.0F;
  std::uint16_t first_step = 0;
  std::uint16_t cluster = 1;
  std::vector<world::SimReturn> steps;  // one per value sent
};

// The tilt servo's mean rate over the scan that starts at t_ns: the secant of the world's
// tilt profile across the scan period (exact for a triangle wave away from its ends).
// Step i of that scan is cast at tilt(t) + rate * (its time - t).
[[nodiscard]] double tilt_rate_radps(const world::World& world, Nanoseconds t_ns,
                                     Nanoseconds scan_period_ns = 25 * kNsPerMs) noexcept;

class WorldRangeSource final : public hal::sim::RangeSource {
 public:
  // history: how many scans of truth to keep (older ones are forgotten).
  WorldRangeSource(const world::World& world, std::size_t history = 4096);

  // The sensor whose stamp tells the time of each scan (set once, after constructing it).
  void attach(const hal::sim::SimScipSensor& sensor, std::uint32_t initial_stamp_ms) noexcept {
    sensor_ = &sensor;
    initial_stamp_ms_ = initial_stamp_ms;
  }

  void fill_scan(std::uint64_t scan_index, std::uint16_t first_step, std::uint16_t cluster,
                 std::span<std::uint32_t> range_mm, std::span<std::uint32_t> intensity) override;

  // The truth of the scan sent with this 24-bit stamp, if still kept.
  [[nodiscard]] const ScanTruth* truth_for_stamp(std::uint32_t stamp_ms) const noexcept;
  [[nodiscard]] std::uint64_t scans_cast() const noexcept { return scans_cast_; }

 private:
  const world::World& world_;
  const hal::sim::SimScipSensor* sensor_ = nullptr;
  std::uint32_t initial_stamp_ms_ = 0;
  std::size_t history_;
  std::deque<ScanTruth> truth_;
  std::vector<world::SimReturn> scratch_;
  std::uint64_t scans_cast_ = 0;
};

}  // namespace footing::sim
