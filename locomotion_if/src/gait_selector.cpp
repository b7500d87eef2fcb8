#include "footing/locomotion_if/gait_selector.hpp"

namespace footing::loco {

const char* to_string(Gait g) noexcept {
  switch (g) {
    case Gait::trot: return "trot";
    case Gait::walk: return "walk";
    case Gait::crawl: return "crawl";
  }
  return "?";
}

const char* to_string(DecisionReason r) noexcept {
  switch (r) {
    case DecisionReason::no_heartbeat: return "no_heartbeat";
    case DecisionReason::perception_starting: return "perception_starting";
    case DecisionReason::perception_degraded: return "perception_degraded";
    case DecisionReason::perception_fault: return "perception_fault";
    case DecisionReason::latency_too_high: return "latency_too_high";
    case DecisionReason::zones_stale: return "zones_stale";
    case DecisionReason::terrain_unknown: return "terrain_unknown";
    case DecisionReason::low_confidence: return "low_confidence";
    case DecisionReason::steady: return "steady";
    case DecisionReason::switched: return "switched";
    case DecisionReason::planned_switch: return "planned_switch";
    case DecisionReason::hold_margin: return "hold_margin";
    case DecisionReason::hold_confirm: return "hold_confirm";
    case DecisionReason::hold_dwell: return "hold_dwell";
  }
  return "?";
}

GaitTable default_gait_table() noexcept {
  GaitTable t{};
  //                 gait        step_m  duty   speed  stance stride
  t.per_class[static_cast<uint8_t>(TerrainClass::unknown)] = {Gait::crawl, 0.08F, 0.80F, 0.10F, 0.24F, 0.10F};
  t.per_class[static_cast<uint8_t>(TerrainClass::grass)] = {Gait::trot, 0.09F, 0.55F, 0.40F, 0.20F, 0.22F};
  t.per_class[static_cast<uint8_t>(TerrainClass::sand)] = {Gait::walk, 0.07F, 0.65F, 0.25F, 0.26F, 0.16F};
  t.per_class[static_cast<uint8_t>(TerrainClass::concrete)] = {Gait::trot, 0.05F, 0.50F, 0.60F, 0.20F, 0.25F};
  t.per_class[static_cast<uint8_t>(TerrainClass::metal)] = {Gait::walk, 0.04F, 0.70F, 0.20F, 0.22F, 0.14F};
  t.fallback = {Gait::crawl, 0.08F, 0.80F, 0.10F, 0.24F, 0.10F};
  return t;
}

GaitSelector::GaitSelector(const SelectorConfig& config) noexcept : config_(config) {}

void GaitSelector::activate(TerrainClass c, uint32_t now_ms) noexcept {
  active_ = c;
  active_since_ms_ = now_ms;
  ever_switched_ = true;
  has_candidate_ = false;
  ++switches_;
}

GaitDecision GaitSelector::make(DecisionReason reason, TerrainClass desired, uint8_t conf,
                                bool changed) const noexcept {
  GaitDecision d;
  d.params = config_.table.for_class(active_);
  d.active_class = active_;
  d.desired_class = desired;
  d.desired_confidence_pct = conf;
  d.reason = reason;
  d.fallback = active_ == TerrainClass::unknown;
  d.changed = changed;
  return d;
}

GaitDecision GaitSelector::go_fallback(DecisionReason reason, TerrainClass desired, uint8_t conf,
                                       uint32_t now_ms) noexcept {
  has_candidate_ = false;
  planned_hold_ = false;
  const bool changed = active_ != TerrainClass::unknown;
  if (changed) activate(TerrainClass::unknown, now_ms);
  return make(reason, desired, conf, changed);
}

GaitDecision GaitSelector::decide(TerrainClass desired, uint8_t conf, DecisionReason switch_reason,
                                  uint32_t now_ms) noexcept {
  if (desired == active_) {
    has_candidate_ = false;
    return make(DecisionReason::steady, desired, conf, false);
  }
  const unsigned needed = static_cast<unsigned>(config_.min_confidence_pct) + config_.confidence_margin_pct;
  if (conf < needed) {
    has_candidate_ = false;
    return make(DecisionReason::hold_margin, desired, conf, false);
  }
  if (!has_candidate_ || candidate_ != desired) {
    has_candidate_ = true;
    candidate_ = desired;
    candidate_since_ms_ = now_ms;
  }
  const bool planned = switch_reason == DecisionReason::planned_switch;
  if (!planned && now_ms - candidate_since_ms_ < config_.confirm_ms) {
    return make(DecisionReason::hold_confirm, desired, conf, false);
  }
  if (ever_switched_ && now_ms - active_since_ms_ < config_.min_dwell_ms) {
    return make(DecisionReason::hold_dwell, desired, conf, false);
  }
  activate(desired, now_ms);
  return make(switch_reason, desired, conf, true);
}

GaitDecision GaitSelector::update(const SelectorInputs& in, uint32_t now_ms) noexcept {
  const auto none = TerrainClass::unknown;
  if (in.status == nullptr) return go_fallback(DecisionReason::no_heartbeat, none, 0, now_ms);
  switch (in.status->state) {
    case PerceptionState::ok: break;
    case PerceptionState::starting: return go_fallback(DecisionReason::perception_starting, none, 0, now_ms);
    case PerceptionState::degraded: return go_fallback(DecisionReason::perception_degraded, none, 0, now_ms);
    case PerceptionState::fault:
    default: return go_fallback(DecisionReason::perception_fault, none, 0, now_ms);
  }
  if (in.status->processing_latency_ms > config_.max_latency_ms) {
    return go_fallback(DecisionReason::latency_too_high, none, 0, now_ms);
  }
  if (in.zones == nullptr) return go_fallback(DecisionReason::zones_stale, none, 0, now_ms);

  // Near band: the more careful of left and right, with the lower confidence.
  const ZoneLabel& l = in.zones->at(Band::near, Side::left);
  const ZoneLabel& r = in.zones->at(Band::near, Side::right);
  const uint8_t conf = l.confidence_pct < r.confidence_pct ? l.confidence_pct : r.confidence_pct;
  TerrainClass label = l.terrain_class;
  if (l.terrain_class == none || r.terrain_class == none) {
    label = none;
  } else if (l.terrain_class != r.terrain_class) {
    const float sl = config_.table.for_class(l.terrain_class).speed_limit_m_per_s;
    const float sr = config_.table.for_class(r.terrain_class).speed_limit_m_per_s;
    label = sr < sl ? r.terrain_class : l.terrain_class;
  }

  if (label == none) return go_fallback(DecisionReason::terrain_unknown, label, conf, now_ms);
  if (conf < config_.min_confidence_pct) return go_fallback(DecisionReason::low_confidence, label, conf, now_ms);
  if (label == active_) planned_hold_ = false;  // the feet have reached the planned terrain

  // Planned switch ahead of an announced change within one stride of the active gait.
  // After a planned switch the gait is held while the change is still announced ahead
  // (the near band still shows the old terrain until the feet cross the boundary).
  if (in.change != nullptr && active_ != none) {
    const TerrainChange& c = *in.change;
    const unsigned needed = static_cast<unsigned>(config_.min_confidence_pct) + config_.confidence_margin_pct;
    const bool announced = c.distance_mm != kNoChange_mm && c.next_class != none && c.next_confidence_pct >= needed;
    const float stride_mm = config_.table.for_class(active_).stride_length_m * 1000.0F;
    if (announced && c.next_class == active_ && planned_hold_) {
      has_candidate_ = false;
      return make(DecisionReason::steady, c.next_class, c.next_confidence_pct, false);
    }
    if (announced && c.next_class != active_ && static_cast<float>(c.distance_mm) <= stride_mm) {
      GaitDecision d = decide(c.next_class, c.next_confidence_pct, DecisionReason::planned_switch, now_ms);
      if (d.changed) planned_hold_ = true;
      return d;
    }
  }
  planned_hold_ = false;

  return decide(label, conf, DecisionReason::switched, now_ms);
}

GaitDecision GaitSelector::update(TerrainReceiver& rx, uint32_t now_ms) noexcept {
  rx.poll(now_ms);
  SelectorInputs in;
  in.status = rx.status(now_ms);
  in.zones = rx.zones(now_ms);
  in.change = rx.change(now_ms);
  return update(in, now_ms);
}

}  // namespace footing::loco
