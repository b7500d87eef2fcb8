#include "footing/daemon/can_monitor.hpp"

#include <algorithm>
#include <cstring>

#include "footing/core/time_math.hpp"

namespace footing::daemon {

namespace {

void fnv(std::uint64_t& h, std::uint8_t byte) noexcept {
  h ^= byte;
  h *= 0x100000001b3ULL;
}

bool same(const loco::TerrainZones& a, const loco::TerrainZones& b) noexcept {
  for (std::uint8_t band = 0; band < loco::kBandCount; ++band) {
    for (std::uint8_t side = 0; side < loco::kSideCount; ++side) {
      if (a.zone[band][side].terrain_class != b.zone[band][side].terrain_class) return false;
    }
  }
  return true;
}

}  // namespace

CanMonitor::CanMonitor(hal::SimCanWire& wire, platform::Logger& log) : bus_(wire, 1024), log_(log) {
  (void)bus_.open();
}

void CanMonitor::poll(Nanoseconds now_ns) noexcept {
  // now_ns may be a recorded stamp (a replay): no arithmetic here may overflow for any
  // value, so differences saturate and the frame clamp never inverts its bounds.
  if (!started_) {
    started_ = true;
    t0_ns_ = now_ns;
  }
  const Nanoseconds latest_ns = std::max(now_ns, t0_ns_);
  // The receiver counts milliseconds modulo 2^32 (locomotion_if's clock); the conversion
  // of the non-negative difference to uint32_t wraps, as intended.
  const auto ms = [this](Nanoseconds t) {
    return static_cast<std::uint32_t>(std::max<Nanoseconds>(saturating_sub_ns(t, t0_ns_), 0) / kNsPerMs);
  };
  hal::CanFrame f;
  for (;;) {
    auto r = bus_.receive(f, 0);
    if (!r || !*r) break;
    ++frames_;
    for (int i = 0; i < 4; ++i) fnv(digest_, static_cast<std::uint8_t>(f.id >> (8 * i)));
    fnv(digest_, f.len);
    for (std::size_t i = 0; i < f.len; ++i) fnv(digest_, f.data[i]);
    // The wire stamps a frame when its transmission ends, which can be a little after
    // `now_ns`: a stamp from the future would look ancient to the receiver's age check.
    (void)receiver_.on_frame(f.id, f.extended, f.data.data(), f.len,
                             ms(std::clamp(f.stamp_ns, t0_ns_, latest_ns)));
  }
  if (const loco::TerrainZones* z = receiver_.zones(ms(now_ns));
      z != nullptr && (!have_zones_ || !same(*z, last_zones_))) {
    last_zones_ = *z;
    have_zones_ = true;
    using loco::Band;
    using loco::Side;
    FOOTING_LOG(log_, platform::LogLevel::info, "terrain.zones", "terrain ahead (left/right)",
                {"near", loco::to_string(z->at(Band::near, Side::left).terrain_class)},
                {"near_r", loco::to_string(z->at(Band::near, Side::right).terrain_class)},
                {"mid", loco::to_string(z->at(Band::mid, Side::left).terrain_class)},
                {"mid_r", loco::to_string(z->at(Band::mid, Side::right).terrain_class)},
                {"far", loco::to_string(z->at(Band::far, Side::left).terrain_class)},
                {"far_r", loco::to_string(z->at(Band::far, Side::right).terrain_class)},
                {"near_conf_pct", z->at(Band::near, Side::left).confidence_pct});
  }
  if (now_ns < next_decision_ns_) return;
  next_decision_ns_ = saturating_add_ns(now_ns, 20 * kNsPerMs);
  const loco::GaitDecision d = selector_.update(receiver_, ms(now_ns));
  if (!decided_ || d.reason != last_reason_ || d.active_class != last_active_) {
    decided_ = true;
    last_reason_ = d.reason;
    last_active_ = d.active_class;
    FOOTING_LOG(log_, platform::LogLevel::info, "gait.decision", "gait selector",
                {"gait", loco::to_string(d.params.gait)}, {"class", loco::to_string(d.active_class)},
                {"reason", loco::to_string(d.reason)}, {"fallback", d.fallback});
  }
}

}  // namespace footing::daemon
