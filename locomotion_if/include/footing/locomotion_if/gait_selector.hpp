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
//  4. Shape (footing-terrain-2: TerrainShapeNear/Mid/Far, TerrainHazard), on top of 1-3,
//     over the lookahead = the near and mid bands (0..0.6 m ahead of the front hips):
//     stop (Gait::stand) before a gap, an obstacle, a step up above max_step_up_mm, a step
//     down below max_step_down_mm or a slope above max_slope_deg in the lookahead, or a
//     hazard (obstacle/gap) reported within stop_distance_mm; else the high-step gait
//     before a climbable step >= high_step_min_mm (or rough ground), with the swing
//     height raised to clear it; else, when any lookahead zone or the hazard message is
//     unknown or stale, the fallback gait (unknown shape is never free); else the class
//     gait of 1-3. Becoming more careful is immediate; stepping back down waits
//     confirm_ms (high_step_hold_ms after a high step: the hind feet still have to cross).
//     Old senders: while no shape frame has ever been seen (TerrainReceiver::shape_seen)
//     and shape_mode is legacy_until_seen (the default), the shape rule is off and the selector
//     behaves exactly as on footing-terrain-1; with ShapeMode::required, or once a shape
//     frame has been seen, absent or stale shape is unknown shape.
//
// Freestanding: no allocation, O(1) per update; not thread-safe (one owner).
#pragma once

#include <stdint.h>

#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/receiver.hpp"

namespace footing::loco {

// high_step: slow, high-clearance walk over a step; stand: stopped (speed limit 0), feet down.
enum class Gait : uint8_t { trot = 0, walk = 1, crawl = 2, high_step = 3, stand = 4 };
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
  GaitParams high_step;                      // a climbable step or rough ground ahead
  GaitParams stand;                          // stop: obstacle, gap, step too high or too deep
  const GaitParams& for_class(TerrainClass c) const noexcept {
    return c == TerrainClass::unknown ? fallback : per_class[static_cast<uint8_t>(c)];
  }
};

// Defaults for a small (~10 kg, 0.25 m leg) quadruped: concrete fast trot; grass trot with
// higher steps; sand slower walk with a wider stance; metal careful walk (slippery);
// fallback a slow crawl with high clearance; high_step as slow as the crawl with 0.12 m
// clearance (raised per step); stand speed 0.
GaitTable default_gait_table() noexcept;

// What the selector does when no shape message has been seen yet (see rule 4).
enum class ShapeMode : uint8_t {
  legacy_until_seen = 0,  // old (terrain-1) sender assumed until a shape frame arrives
  required = 1,           // the sender is known to be terrain-2: absent shape = unknown shape
};

struct SelectorConfig {
  GaitTable table = default_gait_table();
  uint32_t min_dwell_ms = 1000;        // minimum time between two switches
  uint32_t confirm_ms = 300;           // a new class must persist this long (unplanned switch)
  uint8_t min_confidence_pct = 60;     // below: treated as unknown -> fallback
  uint8_t confidence_margin_pct = 15;  // extra confidence needed to switch class
  uint16_t max_latency_ms = 400;       // heartbeat latency above this -> fallback
  // Shape (the shape rule), for a ~10 kg quadruped with 0.25 m legs.
  ShapeMode shape_mode = ShapeMode::legacy_until_seen;
  uint16_t high_step_min_mm = 50;  // a step this high (up or down) needs the high-step gait
  // The robot's abilities: the same as the terrain map's (mapping::RobotAbility) and the
  // simulator's ground truth (sim::world::RobotAbility); docs/terrain-map.md, "One robot".
  uint16_t max_step_up_mm = 160;      // higher: stop (what the high-step gait climbs)
  uint16_t max_step_down_mm = 160;    // deeper: stop (the same limit down)
  uint8_t max_slope_deg = 20;         // steeper: stop
  uint16_t step_clearance_mm = 40;    // swing height above the step being climbed
  uint16_t stop_distance_mm = 600;    // TerrainHazard obstacle/gap this close: stop
  uint32_t high_step_hold_ms = 3000;  // keep high-stepping this long after the step left the lookahead
};

enum class DecisionReason : uint8_t {
  no_heartbeat,  // no fresh PerceptionStatus
  perception_starting,
  perception_degraded,
  perception_fault,
  latency_too_high,
  zones_stale,      // no fresh TerrainZones
  terrain_unknown,  // near-band class unknown
  low_confidence,   // near-band confidence below min_confidence_pct
  steady,           // desired class is the active one
  switched,         // switched to the desired class
  planned_switch,   // switched ahead of an announced terrain change
  hold_margin,      // desired class not confident enough to switch
  hold_confirm,     // desired class not yet seen for confirm_ms
  hold_dwell,       // last switch less than min_dwell_ms ago
  // Shape (the shape rule); appended so the values above keep their numbers.
  shape_unknown,    // a lookahead zone or the hazard message unknown -> fallback gait
  shape_stale,      // a shape message not fresh (terrain-2 sender) -> fallback gait
  step_ahead,       // climbable step in the lookahead -> high-step gait
  rough_ahead,      // rough ground in the lookahead -> high-step gait
  step_too_high,    // step up above max_step_up_mm -> stop
  step_too_deep,    // step down below max_step_down_mm -> stop
  slope_too_steep,  // slope above max_slope_deg -> stop
  obstacle_ahead,   // obstacle in the lookahead or within stop_distance_mm -> stop
  gap_ahead,        // gap in the lookahead or within stop_distance_mm -> stop
  shape_hold,       // the shape reason has cleared, still held (confirm_ms / high_step_hold_ms)
};
const char* to_string(DecisionReason r) noexcept;

// The shape layer's part in a decision, least to most careful from `clear`.
enum class ShapeVerdict : uint8_t {
  not_used = 0,   // legacy: no shape sender seen, shape_mode legacy_until_seen
  clear = 1,      // shape known and benign: the class gait
  unknown = 2,    // fallback gait
  high_step = 3,  // high-step gait
  stop = 4,       // stand
};
const char* to_string(ShapeVerdict v) noexcept;

struct GaitDecision {
  GaitParams params;                                  // what to walk with now
  TerrainClass active_class = TerrainClass::unknown;  // unknown = fallback gait
  TerrainClass desired_class = TerrainClass::unknown;
  uint8_t desired_confidence_pct = 0;
  DecisionReason reason = DecisionReason::no_heartbeat;
  bool fallback = true;  // params are the fallback gait
  bool changed = false;  // params differ from the previous decision's class or shape verdict
  ShapeVerdict shape = ShapeVerdict::not_used;
  DecisionReason class_reason = DecisionReason::no_heartbeat;  // rules 1-3's reason (reason may be rule 4's)
  uint16_t step_mm = 0;  // the step the high-step gait is sized for (ShapeVerdict::high_step)
};

struct SelectorInputs {
  const PerceptionStatus* status = nullptr;  // nullptr: not fresh
  const TerrainZones* zones = nullptr;
  const TerrainChange* change = nullptr;
  // footing-terrain-2 (nullptr: not fresh). shape_sender: a shape frame has been seen.
  const TerrainShape* shape[kBandCount] = {nullptr, nullptr, nullptr};
  const TerrainHazard* hazard = nullptr;
  bool shape_sender = false;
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
  GaitDecision go_fallback(DecisionReason reason, TerrainClass desired, uint8_t conf,
                           uint32_t now_ms) noexcept;
  GaitDecision make(DecisionReason reason, TerrainClass desired, uint8_t conf, bool changed) const noexcept;
  void activate(TerrainClass c, uint32_t now_ms) noexcept;
  GaitDecision update_class(const SelectorInputs& in, uint32_t now_ms) noexcept;
  void apply_shape(const SelectorInputs& in, uint32_t now_ms, GaitDecision& d) noexcept;

  SelectorConfig config_;
  TerrainClass active_ = TerrainClass::unknown;
  uint32_t active_since_ms_ = 0;
  bool ever_switched_ = false;  // the dwell applies only after a first switch
  TerrainClass candidate_ = TerrainClass::unknown;
  bool has_candidate_ = false;
  uint32_t candidate_since_ms_ = 0;
  uint32_t switches_ = 0;
  bool planned_hold_ = false;  // active class was adopted by a planned switch, feet not there yet
  ShapeVerdict shape_ = ShapeVerdict::not_used;  // the shape verdict in force
  DecisionReason shape_reason_ = DecisionReason::steady;
  uint32_t shape_since_ms_ = 0;  // last time the verdict in force was wanted
  uint16_t shape_step_mm_ = 0;
};

}  // namespace footing::loco
