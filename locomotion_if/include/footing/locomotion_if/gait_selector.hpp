// Reference gait selector: terrain labels from the TerrainReceiver in, gait parameters out.
//
// Rules, in order (each decision carries the reason that decided it):
//  1. Safety gates -> the fallback (conservative) gait at once, no dwell, no confirmation:
//     no fresh heartbeat, perception state starting/degraded/fault, processing latency
//     above max_latency_ms, no fresh TerrainZones, near-band label unknown, or its
//     confidence below min_confidence_pct.
//  2. Desired terrain: the near band's class (left and right; when they disagree, the more
//     careful one = lower speed limit in the table; confidence = the lower of the two).
//     Planned switch: when a fresh TerrainChange announces a known next class with
//     confidence >= min_confidence_pct + confidence_margin_pct at a distance within one
//     stride of the active gait (stride_length_m), the next class is desired instead.
//     After a planned switch the new gait is held while the change is still announced,
//     until the near band reports the new class (the feet have crossed).
//  3. Hysteresis for any switch away from the active class (including leaving fallback):
//     confidence >= min_confidence_pct + confidence_margin_pct (hold_margin), the same
//     desired class continuously for confirm_ms (hold_confirm; a planned switch needs no
//     confirmation, the forecast is its confirmation), and at least min_dwell_ms since the
//     last switch (hold_dwell).
// Going conservative is immediate; leaving it is subject to the hysteresis, so a label
// that flickers between two classes or to unknown can never make the gait chatter faster
// than min_dwell_ms, and a class seen for less than confirm_ms is never adopted.
//
// Freestanding: no allocation, O(1) per update; not thread-safe (one owner).
#pragma once

#include <stdint.h>

#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/receiver.hpp"

namespace footing::loco {

enum class Gait : uint8_t { trot = 0, walk = 1, crawl = 2 };
const char* to_string(Gait g) noexcept;

struct GaitParams {
  Gait gait = Gait::crawl;
  float step_height_m = 0.08F;        // foot clearance at mid-swing
  float duty_factor = 0.8F;           // stance time / cycle time, 0..1
  float speed_limit_m_per_s = 0.10F;  // forward speed ceiling
  float stance_width_m = 0.24F;       // lateral distance between left and right feet
  float stride_length_m = 0.10F;      // distance covered in one gait cycle (planning horizon)
};

struct GaitTable {
  GaitParams per_class[kTerrainClassCount];  // indexed by TerrainClass; [unknown] is unused
  GaitParams fallback;                       // stale, unknown, degraded, faulty perception
  const GaitParams& for_class(TerrainClass c) const noexcept {
    return c == TerrainClass::unknown ? fallback : per_class[static_cast<uint8_t>(c)];
  }
};

// Defaults for a small (~10 kg, 0.25 m leg) quadruped: concrete fast trot; grass trot with
// higher steps; sand slower walk with a wider stance; metal careful walk (slippery);
// fallback a slow crawl with high clearance.
GaitTable default_gait_table() noexcept;

struct SelectorConfig {
  GaitTable table = default_gait_table();
  uint32_t min_dwell_ms = 1000;       // minimum time between two switches
  uint32_t confirm_ms = 300;          // a new class must persist this long (unplanned switch)
  uint8_t min_confidence_pct = 60;    // below: treated as unknown -> fallback
  uint8_t confidence_margin_pct = 15; // extra confidence needed to switch class
  uint16_t max_latency_ms = 400;      // heartbeat latency above this -> fallback
};

enum class DecisionReason : uint8_t {
  no_heartbeat,         // no fresh PerceptionStatus
  perception_starting,
  perception_degraded,
  perception_fault,
  latency_too_high,
  zones_stale,          // no fresh TerrainZones
  terrain_unknown,      // near-band class unknown
  low_confidence,       // near-band confidence below min_confidence_pct
  steady,               // desired class is the active one
  switched,             // switched to the desired class
  planned_switch,       // switched ahead of an announced terrain change
  hold_margin,          // desired class not confident enough to switch
  hold_confirm,         // desired class not yet seen for confirm_ms
  hold_dwell,           // last switch less than min_dwell_ms ago
};
const char* to_string(DecisionReason r) noexcept;

struct GaitDecision {
  GaitParams params;                                 // what to walk with now
  TerrainClass active_class = TerrainClass::unknown; // unknown = fallback gait
  TerrainClass desired_class = TerrainClass::unknown;
  uint8_t desired_confidence_pct = 0;
  DecisionReason reason = DecisionReason::no_heartbeat;
  bool fallback = true;  // params are the fallback gait
  bool changed = false;  // params differ from the previous decision's class
};

struct SelectorInputs {
  const PerceptionStatus* status = nullptr;  // nullptr: not fresh
  const TerrainZones* zones = nullptr;
  const TerrainChange* change = nullptr;
};

class GaitSelector {
 public:
  explicit GaitSelector(const SelectorConfig& config = SelectorConfig{}) noexcept;

  // One decision at now_ms (monotonic ms, may wrap). O(1), no allocation.
  GaitDecision update(const SelectorInputs& in, uint32_t now_ms) noexcept;
  // Convenience: polls the receiver's timeouts and uses its fresh messages.
  GaitDecision update(TerrainReceiver& rx, uint32_t now_ms) noexcept;

  TerrainClass active_class() const noexcept { return active_; }
  uint32_t switches() const noexcept { return switches_; }  // changes of active class
  const SelectorConfig& config() const noexcept { return config_; }

 private:
  GaitDecision decide(TerrainClass desired, uint8_t conf, DecisionReason reason, uint32_t now_ms) noexcept;
  GaitDecision go_fallback(DecisionReason reason, TerrainClass desired, uint8_t conf, uint32_t now_ms) noexcept;
  GaitDecision make(DecisionReason reason, TerrainClass desired, uint8_t conf, bool changed) const noexcept;
  void activate(TerrainClass c, uint32_t now_ms) noexcept;

  SelectorConfig config_;
  TerrainClass active_ = TerrainClass::unknown;
  uint32_t active_since_ms_ = 0;
  bool ever_switched_ = false;  // the dwell applies only after a first switch
  TerrainClass candidate_ = TerrainClass::unknown;
  bool has_candidate_ = false;
  uint32_t candidate_since_ms_ = 0;
  uint32_t switches_ = 0;
  bool planned_hold_ = false;  // active class was adopted by a planned switch, feet not there yet
};

}  // namespace footing::loco
