#include "footing/locomotion_if/gait_selector.hpp"

namespace footing::loco {

const char* to_string(Gait g) noexcept {
  switch (g) {
    case Gait::trot: return "trot";
    case Gait::walk: return "walk";
    case Gait::crawl: return "crawl";
    case Gait::high_step: return "high_step";
    case Gait::stand: return "stand";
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
    case DecisionReason::shape_unknown: return "shape_unknown";
    case DecisionReason::shape_stale: return "shape_stale";
    case DecisionReason::step_ahead: return "step_ahead";
    case DecisionReason::rough_ahead: return "rough_ahead";
    case DecisionReason::step_too_high: return "step_too_high";
    case DecisionReason::step_too_deep: return "step_too_deep";
    case DecisionReason::slope_too_steep: return "slope_too_steep";
    case DecisionReason::obstacle_ahead: return "obstacle_ahead";
    case DecisionReason::gap_ahead: return "gap_ahead";
    case DecisionReason::shape_hold: return "shape_hold";
  }
  return "?";
}

const char* to_string(ShapeVerdict v) noexcept {
  switch (v) {
    case ShapeVerdict::not_used: return "not_used";
    case ShapeVerdict::clear: return "clear";
    case ShapeVerdict::unknown: return "unknown";
    case ShapeVerdict::high_step: return "high_step";
    case ShapeVerdict::stop: return "stop";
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
  // As slow and as long in stance as the crawl, so it is never less careful than the
  // fallback; the clearance is raised per step (step + step_clearance_mm).
  t.high_step = {Gait::high_step, 0.12F, 0.80F, 0.10F, 0.24F, 0.10F};
  t.stand = {Gait::stand, 0.0F, 1.0F, 0.0F, 0.24F, 0.0F};
  return t;
}

namespace {

struct ShapeWant {
  ShapeVerdict verdict = ShapeVerdict::clear;
  DecisionReason reason = DecisionReason::steady;
  uint16_t step_mm = 0;
};

// Keeps the most careful verdict; among high steps, the highest step.
void raise(ShapeWant& w, ShapeVerdict v, DecisionReason r, uint16_t step_mm = 0) noexcept {
  if (v > w.verdict) {
    w = {v, r, step_mm};
  } else if (v == ShapeVerdict::high_step && w.verdict == ShapeVerdict::high_step && step_mm > w.step_mm) {
    w.step_mm = step_mm;
    w.reason = r;
  }
}

bool all_known(const ZoneShape& z) noexcept {
  return z.negotiability != Negotiability::unknown && z.step_up_mm != kStepUnknown_mm &&
         z.step_down_mm != kStepUnknown_mm && z.slope_deg != kSlopeUnknown_deg;
}

// The shape rule's wish for this update, before holding. Stop conditions are checked on every
// known value even when others are unknown: a known gap next to an unknown zone is a gap.
ShapeWant evaluate(const SelectorConfig& c, const SelectorInputs& in) noexcept {
  ShapeWant w;
  // The lookahead: near and mid, 0..0.6 m, about two strides of the fastest gait.
  for (uint8_t b = 0; b <= static_cast<uint8_t>(Band::mid); ++b) {
    const TerrainShape* shape = in.shape[b];
    if (shape == nullptr) {
      raise(w, ShapeVerdict::unknown, DecisionReason::shape_stale);
      continue;
    }
    for (const ZoneShape& z : shape->zone) {
      if (z.negotiability == Negotiability::gap) raise(w, ShapeVerdict::stop, DecisionReason::gap_ahead);
      if (z.negotiability == Negotiability::obstacle)
        raise(w, ShapeVerdict::stop, DecisionReason::obstacle_ahead);
      if (z.step_up_mm != kStepUnknown_mm && z.step_up_mm > c.max_step_up_mm) {
        raise(w, ShapeVerdict::stop, DecisionReason::step_too_high);
      }
      if (z.step_down_mm != kStepUnknown_mm && z.step_down_mm > c.max_step_down_mm) {
        raise(w, ShapeVerdict::stop, DecisionReason::step_too_deep);
      }
      if (z.slope_deg != kSlopeUnknown_deg && z.slope_deg > c.max_slope_deg) {
        raise(w, ShapeVerdict::stop, DecisionReason::slope_too_steep);
      }
      if (!all_known(z)) {
        raise(w, ShapeVerdict::unknown, DecisionReason::shape_unknown);
        continue;
      }
      const uint16_t step = z.step_up_mm > z.step_down_mm ? z.step_up_mm : z.step_down_mm;
      if (step >= c.high_step_min_mm) raise(w, ShapeVerdict::high_step, DecisionReason::step_ahead, step);
      if (z.negotiability == Negotiability::rough)
        raise(w, ShapeVerdict::high_step, DecisionReason::rough_ahead, step);
    }
  }
  const TerrainHazard* h = in.hazard;
  if (h == nullptr) {
    raise(w, ShapeVerdict::unknown, DecisionReason::shape_stale);
  } else {
    switch (h->kind) {
      case HazardKind::none:
        // "None within 0.4 m" says nothing about 0.4..0.6 m.
        if (h->search_range_mm < c.stop_distance_mm)
          raise(w, ShapeVerdict::unknown, DecisionReason::shape_unknown);
        break;
      case HazardKind::obstacle:
      case HazardKind::gap:
        if (h->distance_mm == kHazardNoDistance_mm) {
          raise(w, ShapeVerdict::unknown, DecisionReason::shape_unknown);
        } else if (h->distance_mm <= c.stop_distance_mm) {
          raise(w, ShapeVerdict::stop,
                h->kind == HazardKind::gap ? DecisionReason::gap_ahead : DecisionReason::obstacle_ahead);
        }
        break;
      case HazardKind::unknown:
      default: raise(w, ShapeVerdict::unknown, DecisionReason::shape_unknown); break;
    }
  }
  return w;
}

}  // namespace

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
  GaitDecision d = update_class(in, now_ms);
  apply_shape(in, now_ms, d);
  return d;
}

void GaitSelector::apply_shape(const SelectorInputs& in, uint32_t now_ms, GaitDecision& d) noexcept {
  d.class_reason = d.reason;
  if (config_.shape_mode != ShapeMode::required && !in.shape_sender) {
    shape_ = ShapeVerdict::not_used;  // terrain-1 sender: rules 1-3 exactly as before
    d.shape = shape_;
    return;
  }
  const ShapeWant w = evaluate(config_, in);
  const ShapeVerdict before = shape_ == ShapeVerdict::not_used ? ShapeVerdict::clear : shape_;
  bool held = false;
  if (w.verdict >= before) {
    shape_step_mm_ = w.verdict == ShapeVerdict::high_step && before == ShapeVerdict::high_step &&
                             shape_step_mm_ > w.step_mm
                         ? shape_step_mm_
                         : w.step_mm;
    shape_ = w.verdict;
    shape_reason_ = w.reason;
    shape_since_ms_ = now_ms;
  } else {
    const uint32_t hold_ms =
        before == ShapeVerdict::high_step ? config_.high_step_hold_ms : config_.confirm_ms;
    if (now_ms - shape_since_ms_ >= hold_ms) {
      shape_ = w.verdict;
      shape_reason_ = w.reason;
      shape_since_ms_ = now_ms;
      shape_step_mm_ = w.step_mm;
    } else {
      shape_ = before;
      held = true;
    }
  }
  d.shape = shape_;
  d.changed = d.changed || shape_ != before;
  const DecisionReason why = held ? DecisionReason::shape_hold : shape_reason_;
  switch (shape_) {
    case ShapeVerdict::unknown:
      if (!d.fallback) {
        d.params = config_.table.fallback;
        d.fallback = true;
        d.reason = why;
      }
      break;
    case ShapeVerdict::high_step: {
      d.params = config_.table.high_step;
      const float needed_m = static_cast<float>(shape_step_mm_ + config_.step_clearance_mm) / 1000.0F;
      if (needed_m > d.params.step_height_m) d.params.step_height_m = needed_m;
      d.fallback = false;
      d.reason = why;
      d.step_mm = shape_step_mm_;
      break;
    }
    case ShapeVerdict::stop:
      d.params = config_.table.stand;
      d.fallback = false;
      d.reason = why;
      break;
    case ShapeVerdict::clear:
    case ShapeVerdict::not_used: break;
  }
}

GaitDecision GaitSelector::update_class(const SelectorInputs& in, uint32_t now_ms) noexcept {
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
  if (conf < config_.min_confidence_pct)
    return go_fallback(DecisionReason::low_confidence, label, conf, now_ms);
  if (label == active_) planned_hold_ = false;  // the feet have reached the planned terrain

  // Planned switch ahead of an announced change within one stride of the active gait.
  // After a planned switch the gait is held while the change is still announced ahead
  // (the near band still shows the old terrain until the feet cross the boundary).
  if (in.change != nullptr && active_ != none) {
    const TerrainChange& c = *in.change;
    const unsigned needed = static_cast<unsigned>(config_.min_confidence_pct) + config_.confidence_margin_pct;
    const bool announced =
        c.distance_mm != kNoChange_mm && c.next_class != none && c.next_confidence_pct >= needed;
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
  for (uint8_t b = 0; b < kBandCount; ++b) in.shape[b] = rx.shape(static_cast<Band>(b), now_ms);
  in.hazard = rx.hazard(now_ms);
  in.shape_sender = rx.shape_seen();
  return update(in, now_ms);
}

}  // namespace footing::loco
