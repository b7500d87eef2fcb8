// The gait selector's shape rule (footing-terrain-2; docs/can-contract.md): high step before a climbable
// step, stop before one it cannot climb and before a gap, unknown shape never free, and
// the class-only behaviour for old senders.
#include <catch2/catch.hpp>

#include <cstdint>

#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

constexpr TerrainClass C = TerrainClass::concrete;

PerceptionStatus status_ok() {
  PerceptionStatus s;
  s.state = PerceptionState::ok;
  s.laser = s.tilt = s.camera = s.can = Health::ok;
  s.processing_latency_ms = 120;
  return s;
}

TerrainZones zones_of(TerrainClass c, std::uint8_t conf) {
  TerrainZones z;
  for (auto& band : z.zone) band[0] = band[1] = {c, conf};
  return z;
}

ZoneShape flat() {
  ZoneShape z;
  z.negotiability = Negotiability::free;
  z.step_up_mm = 10;
  z.step_down_mm = 10;
  z.slope_deg = 2;
  return z;
}

TerrainHazard none_within(std::uint16_t range_mm) {
  TerrainHazard h;
  h.kind = HazardKind::none;
  h.search_range_mm = range_mm;
  return h;
}

// Flat, free, concrete ground all round; tests change one thing at a time.
struct World {
  PerceptionStatus status = status_ok();
  TerrainZones zones = zones_of(C, 90);
  TerrainShape shape[kBandCount];
  bool shape_fresh[kBandCount] = {true, true, true};
  TerrainHazard hazard = none_within(3000);
  bool hazard_fresh = true;
  bool sender = true;  // a terrain-2 sender
  World() {
    for (std::uint8_t b = 0; b < kBandCount; ++b) {
      shape[b].band = static_cast<Band>(b);
      shape[b].zone[0] = shape[b].zone[1] = flat();
    }
  }
  ZoneShape& z(Band b, Side s) { return shape[static_cast<std::uint8_t>(b)].at(s); }
  SelectorInputs inputs() const {
    SelectorInputs in;
    in.status = &status;
    in.zones = &zones;
    for (std::uint8_t b = 0; b < kBandCount; ++b) in.shape[b] = shape_fresh[b] ? &shape[b] : nullptr;
    in.hazard = hazard_fresh ? &hazard : nullptr;
    in.shape_sender = sender;
    return in;
  }
};

struct Script {
  GaitSelector sel;
  World w;
  std::uint32_t t_ms = 0;
  explicit Script(const SelectorConfig& c = SelectorConfig{}) : sel(c) {}
  GaitDecision step() {
    const GaitDecision d = sel.update(w.inputs(), t_ms);
    t_ms += 100;
    return d;
  }
  GaitDecision hold(int n) {
    GaitDecision d;
    for (int i = 0; i < n; ++i) d = step();
    return d;
  }
  // Walking on concrete with the class gait adopted.
  void settle() {
    const GaitDecision d = hold(6);
    REQUIRE(d.params.gait == Gait::trot);
    REQUIRE(d.shape == ShapeVerdict::clear);
  }
};

}  // namespace

TEST_CASE("flat free ground: the class gait, no stop, no high step") {
  Script s;
  for (int i = 0; i < 50; ++i) {
    const GaitDecision d = s.step();
    CHECK(d.params.gait != Gait::stand);
    CHECK(d.params.gait != Gait::high_step);
    if (i >= 4) {
      CHECK(d.params.gait == Gait::trot);
      CHECK(d.shape == ShapeVerdict::clear);
      CHECK(d.params.speed_limit_m_per_s == Approx(0.60F));
    }
  }
  // Free ground with a small rise (a paving joint) and a gentle ramp is still flat ground.
  s.w.z(Band::near, Side::left).step_up_mm = 45;
  s.w.z(Band::mid, Side::right).slope_deg = 12;
  CHECK(s.step().params.gait == Gait::trot);
}

TEST_CASE("a climbable step ahead: high-step gait at once, sized for the step") {
  Script s;
  s.settle();
  s.w.z(Band::mid, Side::left).step_up_mm = 120;  // a kerb 0.3..0.6 m ahead
  GaitDecision d = s.step();
  CHECK(d.params.gait == Gait::high_step);
  CHECK(d.reason == DecisionReason::step_ahead);
  CHECK(d.shape == ShapeVerdict::high_step);
  CHECK(d.changed);
  CHECK(d.step_mm == 120);
  CHECK(d.params.step_height_m == Approx(0.16F));  // 0.12 m step + 0.04 m clearance
  CHECK(d.params.speed_limit_m_per_s <= 0.10F);
  CHECK(d.class_reason == DecisionReason::steady);  // the class layer still says concrete
  CHECK(d.active_class == C);
  // A step down is climbed the same way.
  Script down;
  down.settle();
  down.w.z(Band::near, Side::right).step_down_mm = 100;
  d = down.step();
  CHECK(d.params.gait == Gait::high_step);
  CHECK(d.params.step_height_m == Approx(0.14F));
  // The table's clearance is the floor for a low step.
  Script low;
  low.settle();
  low.w.z(Band::near, Side::right).step_up_mm = 50;
  CHECK(low.step().params.step_height_m == Approx(0.12F));
}

TEST_CASE("after the step: high step held while the hind feet cross, then the class gait") {
  Script s;
  s.settle();
  s.w.z(Band::near, Side::left).step_up_mm = 100;
  CHECK(s.hold(5).params.gait == Gait::high_step);
  s.w.z(Band::near, Side::left) = flat();  // the front hips are past the kerb
  const std::uint32_t cleared = s.t_ms;
  GaitDecision d;
  while (s.t_ms < cleared + SelectorConfig{}.high_step_hold_ms - 100) {
    d = s.step();
    REQUIRE(d.params.gait == Gait::high_step);
    REQUIRE(d.reason == DecisionReason::shape_hold);
  }
  d = s.hold(2);
  CHECK(d.params.gait == Gait::trot);
  CHECK(d.shape == ShapeVerdict::clear);
}

TEST_CASE("a step it cannot climb: stop") {
  Script up;
  up.settle();
  up.w.z(Band::mid, Side::right).step_up_mm = 200;
  GaitDecision d = up.step();
  CHECK(d.params.gait == Gait::stand);
  CHECK(d.params.speed_limit_m_per_s == 0.0F);
  CHECK(d.reason == DecisionReason::step_too_high);
  CHECK(d.shape == ShapeVerdict::stop);
  // It stays stopped while the step is there.
  for (int i = 0; i < 30; ++i) CHECK(up.step().params.gait == Gait::stand);

  Script down;
  down.settle();
  down.w.z(Band::near, Side::left).step_down_mm = 250;
  d = down.step();
  CHECK(d.params.gait == Gait::stand);
  CHECK(d.reason == DecisionReason::step_too_deep);

  Script steep;
  steep.settle();
  steep.w.z(Band::mid, Side::left).slope_deg = 30;
  CHECK(steep.step().reason == DecisionReason::slope_too_steep);

  // A stop outranks a climbable step elsewhere in the lookahead.
  Script both;
  both.settle();
  both.w.z(Band::near, Side::left).step_up_mm = 100;
  both.w.z(Band::mid, Side::left).step_up_mm = 300;
  CHECK(both.step().params.gait == Gait::stand);
}

TEST_CASE("a gap ahead: stop, from the zones or from the hazard message") {
  Script zone_gap;
  zone_gap.settle();
  zone_gap.w.z(Band::mid, Side::left).negotiability = Negotiability::gap;
  GaitDecision d = zone_gap.step();
  CHECK(d.params.gait == Gait::stand);
  CHECK(d.reason == DecisionReason::gap_ahead);

  Script hz;
  hz.settle();
  hz.w.hazard.kind = HazardKind::gap;
  hz.w.hazard.distance_mm = 1500;  // beyond the stop distance: keep walking
  hz.w.hazard.height_mm = 300;
  CHECK(hz.step().params.gait == Gait::trot);
  hz.w.hazard.distance_mm = 550;
  d = hz.step();
  CHECK(d.params.gait == Gait::stand);
  CHECK(d.reason == DecisionReason::gap_ahead);

  Script ob;
  ob.settle();
  ob.w.z(Band::near, Side::right).negotiability = Negotiability::obstacle;
  CHECK(ob.step().reason == DecisionReason::obstacle_ahead);

  // A known gap next to an unknown zone is still a gap: stop, not merely careful.
  Script mixed;
  mixed.settle();
  mixed.w.z(Band::near, Side::left) = ZoneShape{};
  mixed.w.z(Band::near, Side::right).negotiability = Negotiability::gap;
  CHECK(mixed.step().params.gait == Gait::stand);

  // Leaving a stop waits confirm_ms of clear ground (a one-frame dropout cannot restart the robot).
  zone_gap.w.z(Band::mid, Side::left) = flat();
  for (int i = 0; i < 2; ++i) {  // 100 and 200 ms after the last stop wish
    d = zone_gap.step();
    CHECK(d.params.gait == Gait::stand);
    CHECK(d.reason == DecisionReason::shape_hold);
  }
  CHECK(zone_gap.step().params.gait == Gait::trot);  // 300 ms: confirm_ms of clear ground
}

TEST_CASE("unknown shape is never free: never the fast gait") {
  auto never_fast = [](auto&& make_unknown) {
    Script s;
    s.settle();
    make_unknown(s.w);
    for (int i = 0; i < 40; ++i) {
      const GaitDecision d = s.step();
      CHECK(d.params.gait != Gait::trot);
      CHECK(d.params.speed_limit_m_per_s <= 0.10F);
      CHECK(d.fallback);
      CHECK(d.shape == ShapeVerdict::unknown);
    }
  };
  never_fast([](World& w) { w.z(Band::near, Side::left).negotiability = Negotiability::unknown; });
  never_fast([](World& w) { w.z(Band::mid, Side::right).step_up_mm = kStepUnknown_mm; });
  never_fast([](World& w) { w.z(Band::mid, Side::right).step_down_mm = kStepUnknown_mm; });
  never_fast([](World& w) { w.z(Band::near, Side::right).slope_deg = kSlopeUnknown_deg; });
  never_fast([](World& w) { w.shape_fresh[static_cast<std::uint8_t>(Band::near)] = false; });
  never_fast([](World& w) { w.shape_fresh[static_cast<std::uint8_t>(Band::mid)] = false; });
  never_fast([](World& w) { w.hazard_fresh = false; });
  never_fast([](World& w) { w.hazard.kind = HazardKind::unknown; });
  never_fast([](World& w) { w.hazard = none_within(400); });  // searched less than the stop distance
  never_fast([](World& w) {
    w.hazard.kind = HazardKind::obstacle;  // an obstacle without a distance
    w.hazard.distance_mm = kHazardNoDistance_mm;
  });

  Script s;
  s.settle();
  s.w.shape_fresh[0] = false;
  const GaitDecision d = s.step();
  CHECK(d.reason == DecisionReason::shape_stale);
  CHECK(d.params.gait == Gait::crawl);
  // The far band is beyond the lookahead: unknown there does not slow the robot.
  Script far;
  far.settle();
  far.w.shape_fresh[static_cast<std::uint8_t>(Band::far)] = false;
  CHECK(far.step().params.gait == Gait::trot);
}

TEST_CASE("rough ground ahead: the high-step gait") {
  Script s;
  s.settle();
  s.w.z(Band::near, Side::left).negotiability = Negotiability::rough;
  const GaitDecision d = s.step();
  CHECK(d.params.gait == Gait::high_step);
  CHECK(d.reason == DecisionReason::rough_ahead);
}

TEST_CASE("old senders: no shape seen -> class-only behaviour; required mode -> unknown") {
  Script legacy;
  legacy.w.sender = false;
  legacy.w.shape_fresh[0] = legacy.w.shape_fresh[1] = legacy.w.shape_fresh[2] = false;
  legacy.w.hazard_fresh = false;
  const GaitDecision d = legacy.hold(6);
  CHECK(d.params.gait == Gait::trot);
  CHECK(d.shape == ShapeVerdict::not_used);
  CHECK(d.reason == DecisionReason::steady);

  SelectorConfig cfg;
  cfg.shape_mode = ShapeMode::required;
  Script req(cfg);
  req.w = legacy.w;
  for (int i = 0; i < 20; ++i) {
    const GaitDecision r = req.step();
    CHECK(r.params.gait == Gait::crawl);
    CHECK(r.shape == ShapeVerdict::unknown);
  }
}

TEST_CASE("end to end: a terrain-2 sender, a kerb, then shape frames stop") {
  TerrainTransmitter tx;
  TerrainReceiver rx;
  GaitSelector sel;
  World w;
  std::uint32_t t = 0;
  bool send_shape = true;
  auto tick = [&] {
    TxFrame f;
    REQUIRE(tx.make(w.status, f));
    rx.on_frame(f.id, false, f.data, f.len, t);
    REQUIRE(tx.make(w.zones, f));
    rx.on_frame(f.id, false, f.data, f.len, t);
    if (send_shape) {
      for (const TerrainShape& m : w.shape) {
        REQUIRE(tx.make(m, f));
        rx.on_frame(f.id, false, f.data, f.len, t);
      }
      REQUIRE(tx.make(w.hazard, f));
      rx.on_frame(f.id, false, f.data, f.len, t);
    }
    const GaitDecision d = sel.update(rx, t);
    t += 100;
    return d;
  };
  GaitDecision d;
  for (int i = 0; i < 8; ++i) d = tick();
  CHECK(d.params.gait == Gait::trot);
  CHECK(d.shape == ShapeVerdict::clear);
  w.z(Band::mid, Side::left).step_up_mm = 110;
  d = tick();
  CHECK(d.params.gait == Gait::high_step);
  CHECK(d.step_mm == 110);
  w.z(Band::mid, Side::left) = flat();
  for (int i = 0; i < 40; ++i) d = tick();
  CHECK(d.params.gait == Gait::trot);
  // The sender stops sending shape (zones and heartbeat still fresh): after the timeout
  // the shape is unknown, and the selector is careful.
  send_shape = false;
  d = tick();
  d = tick();
  CHECK(d.params.gait == Gait::trot);  // 200 ms old: still fresh
  d = tick();
  CHECK(d.params.gait == Gait::crawl);
  CHECK(d.reason == DecisionReason::shape_stale);
  CHECK(rx.monitor(MessageKind::terrain_shape_near).counters().timeouts == 1);
}
