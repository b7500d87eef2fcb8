#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

constexpr TerrainClass G = TerrainClass::grass;
constexpr TerrainClass S = TerrainClass::sand;
constexpr TerrainClass C = TerrainClass::concrete;
constexpr TerrainClass M = TerrainClass::metal;
constexpr TerrainClass U = TerrainClass::unknown;

PerceptionStatus status_ok() {
  PerceptionStatus s;
  s.state = PerceptionState::ok;
  s.laser = s.tilt = s.camera = s.can = Health::ok;
  s.processing_latency_ms = 120;
  return s;
}

TerrainZones near(TerrainClass left, TerrainClass right, std::uint8_t conf) {
  TerrainZones z;
  for (auto& band : z.zone) band[0] = band[1] = {left, conf};
  z.at(Band::near, Side::left) = {left, conf};
  z.at(Band::near, Side::right) = {right, conf};
  return z;
}

// Drives the selector at 100 ms steps; returns the decisions.
struct Script {
  GaitSelector sel;
  PerceptionStatus status = status_ok();
  std::uint32_t t_ms = 0;
  explicit Script(const SelectorConfig& c = SelectorConfig{}) : sel(c) {}

  GaitDecision step(const TerrainZones& z, const TerrainChange* change = nullptr, bool status_fresh = true) {
    SelectorInputs in;
    in.status = status_fresh ? &status : nullptr;
    in.zones = &z;
    in.change = change;
    const GaitDecision d = sel.update(in, t_ms);
    t_ms += 100;
    return d;
  }
  // Feeds the same label n times; returns the last decision.
  GaitDecision hold(const TerrainZones& z, int n, const TerrainChange* change = nullptr) {
    GaitDecision d;
    for (int i = 0; i < n; ++i) d = step(z, change);
    return d;
  }
};

}  // namespace

TEST_CASE("default table: concrete fast trot, grass higher steps, sand slow and wide, metal careful") {
  const GaitTable t = default_gait_table();
  const GaitParams& c = t.for_class(C);
  const GaitParams& g = t.for_class(G);
  const GaitParams& s = t.for_class(S);
  const GaitParams& m = t.for_class(M);
  CHECK(c.gait == Gait::trot);
  CHECK(g.gait == Gait::trot);
  CHECK(c.speed_limit_m_per_s > g.speed_limit_m_per_s);
  CHECK(g.step_height_m > c.step_height_m);
  CHECK(s.speed_limit_m_per_s < g.speed_limit_m_per_s);
  CHECK(s.stance_width_m > c.stance_width_m);
  CHECK(m.speed_limit_m_per_s < s.speed_limit_m_per_s);
  CHECK(m.duty_factor > c.duty_factor);
  CHECK(t.fallback.gait == Gait::crawl);
  CHECK(t.for_class(U).gait == Gait::crawl);
  for (std::uint8_t i = 1; i < kTerrainClassCount; ++i) {
    CHECK(t.fallback.speed_limit_m_per_s <= t.per_class[i].speed_limit_m_per_s);
  }
}

TEST_CASE("start-up: fallback until a class is confirmed, then switch") {
  Script s;
  const TerrainZones grass = near(G, G, 90);
  GaitDecision d = s.step(grass);
  CHECK(d.fallback);
  CHECK(d.reason == DecisionReason::hold_confirm);
  CHECK(d.params.gait == Gait::crawl);
  d = s.hold(grass, 2);  // t = 200 ms
  CHECK(d.reason == DecisionReason::hold_confirm);
  d = s.step(grass);  // t = 300 ms: confirmed
  CHECK(d.reason == DecisionReason::switched);
  CHECK(d.changed);
  CHECK(d.active_class == G);
  CHECK(d.params.gait == Gait::trot);
  d = s.step(grass);
  CHECK(d.reason == DecisionReason::steady);
  CHECK_FALSE(d.changed);
}

TEST_CASE("flicker at a boundary never makes the gait chatter") {
  Script s;
  s.hold(near(C, C, 90), 4);
  REQUIRE(s.sel.active_class() == C);
  const std::uint32_t switches = s.sel.switches();
  // Concrete and grass alternate every frame for 10 s.
  for (int i = 0; i < 100; ++i) {
    const GaitDecision d = s.step(near(i % 2 == 0 ? G : C, i % 2 == 0 ? G : C, 85));
    CHECK(d.active_class == C);
    CHECK_FALSE(d.changed);
  }
  CHECK(s.sel.switches() == switches);
  // Flicker at low confidence (below the margin) is not even a candidate.
  for (int i = 0; i < 30; ++i) {
    const GaitDecision d = s.hold(near(G, G, 70), 1);
    CHECK(d.reason == DecisionReason::hold_margin);
    CHECK(d.active_class == C);
  }
}

TEST_CASE("a real change is adopted after the confirmation time, then dwell holds") {
  Script s;
  s.hold(near(C, C, 90), 20);  // switched at 300 ms, now past the dwell
  REQUIRE(s.sel.active_class() == C);
  const TerrainZones sand = near(S, S, 90);
  int steps_to_switch = 0;
  GaitDecision d;
  do {
    d = s.step(sand);
    ++steps_to_switch;
  } while (!d.changed && steps_to_switch < 50);
  CHECK(steps_to_switch == 4);  // seen at 0, 100, 200 ms; adopted at 300 ms
  CHECK(d.active_class == S);
  CHECK(d.params.gait == Gait::walk);
  // Straight back to concrete: confirmed after 300 ms but held by the 1 s dwell.
  const TerrainZones concrete = near(C, C, 95);
  std::vector<DecisionReason> reasons;
  for (int i = 0; i < 12; ++i) reasons.push_back(s.step(concrete).reason);
  CHECK(reasons[0] == DecisionReason::hold_confirm);
  CHECK(reasons[3] == DecisionReason::hold_dwell);
  CHECK(reasons[8] == DecisionReason::hold_dwell);  // 900 ms after the switch
  CHECK(reasons[9] == DecisionReason::switched);   // 1000 ms after the switch
  CHECK(s.sel.active_class() == C);
}

TEST_CASE("left and right disagree: the more careful class") {
  Script s;
  const GaitDecision d = s.hold(near(C, M, 90), 4);
  CHECK(d.active_class == M);
  CHECK(d.params.gait == Gait::walk);
}

TEST_CASE("loss of perception: conservative gait at once, leaving it takes dwell") {
  Script s;
  s.hold(near(G, G, 90), 4);
  REQUIRE(s.sel.active_class() == G);
  const TerrainZones grass = near(G, G, 90);

  GaitDecision d = s.step(grass, nullptr, false);  // heartbeat stale
  CHECK(d.reason == DecisionReason::no_heartbeat);
  CHECK(d.fallback);
  CHECK(d.changed);
  CHECK(d.params.gait == Gait::crawl);
  // Back after one cycle: held in the fallback for the dwell time.
  d = s.hold(grass, 9);
  CHECK(d.fallback);
  CHECK(d.reason == DecisionReason::hold_dwell);
  d = s.step(grass);
  CHECK(d.reason == DecisionReason::switched);
  CHECK(d.active_class == G);

  s.status.state = PerceptionState::degraded;
  CHECK(s.step(grass).reason == DecisionReason::perception_degraded);
  s.status.state = PerceptionState::fault;
  CHECK(s.step(grass).reason == DecisionReason::perception_fault);
  s.status.state = PerceptionState::starting;
  CHECK(s.step(grass).reason == DecisionReason::perception_starting);
  s.status.state = PerceptionState::ok;
  s.status.processing_latency_ms = 800;
  CHECK(s.step(grass).reason == DecisionReason::latency_too_high);
  s.status.processing_latency_ms = 100;
  CHECK(s.step(near(U, G, 90)).reason == DecisionReason::terrain_unknown);
  CHECK(s.step(near(G, G, 40)).reason == DecisionReason::low_confidence);
  SelectorInputs no_zones;
  no_zones.status = &s.status;
  d = s.sel.update(no_zones, s.t_ms);
  CHECK(d.reason == DecisionReason::zones_stale);
  CHECK(d.fallback);
}

TEST_CASE("planned switch when the next change comes within a stride") {
  Script s;
  s.hold(near(C, C, 90), 20);  // past the dwell
  REQUIRE(s.sel.active_class() == C);
  TerrainChange ch;
  ch.current_class = C;
  ch.current_confidence_pct = 90;
  ch.next_class = S;
  ch.next_confidence_pct = 85;
  ch.distance_mm = 600;  // beyond the concrete stride (0.25 m): nothing yet
  GaitDecision d = s.step(near(C, C, 90), &ch);
  CHECK(d.reason == DecisionReason::steady);
  ch.distance_mm = 240;  // within one stride: switch now, no confirmation needed
  d = s.step(near(C, C, 90), &ch);
  CHECK(d.reason == DecisionReason::planned_switch);
  CHECK(d.changed);
  CHECK(d.active_class == S);
  // Near band still shows concrete while the change is still announced: hold sand.
  for (int i = 0; i < 20; ++i) {
    ch.distance_mm = static_cast<std::uint16_t>(ch.distance_mm > 20 ? ch.distance_mm - 10 : 10);
    d = s.step(near(C, C, 90), &ch);
    CHECK(d.active_class == S);
    CHECK_FALSE(d.changed);
  }
  // Feet on sand, next change none.
  TerrainChange none;
  none.current_class = S;
  none.current_confidence_pct = 90;
  d = s.hold(near(S, S, 90), 5, &none);
  CHECK(d.reason == DecisionReason::steady);
  CHECK(d.active_class == S);

  // A weak forecast does not plan.
  Script w;
  w.hold(near(C, C, 90), 20);
  ch.distance_mm = 100;
  ch.next_confidence_pct = 70;
  CHECK(w.step(near(C, C, 90), &ch).reason == DecisionReason::steady);
}

TEST_CASE("every value of the table is configurable") {
  SelectorConfig cfg;
  cfg.table.per_class[static_cast<std::uint8_t>(G)] = {Gait::walk, 0.12F, 0.7F, 0.3F, 0.25F, 0.2F};
  cfg.confirm_ms = 0;
  cfg.min_dwell_ms = 0;
  Script s(cfg);
  const GaitDecision d = s.step(near(G, G, 90));
  CHECK(d.reason == DecisionReason::switched);
  CHECK(d.params.gait == Gait::walk);
  CHECK(d.params.step_height_m == Approx(0.12F));
  CHECK(d.params.duty_factor == Approx(0.7F));
}

TEST_CASE("end to end: transmitter -> receiver -> selector, then the sender goes silent") {
  TerrainTransmitter tx;
  TerrainReceiver rx;
  GaitSelector sel;
  std::uint32_t t = 0;
  GaitDecision d;
  auto send = [&](const auto& msg) {
    TxFrame f;
    REQUIRE(tx.make(msg, f));
    rx.on_frame(f.id, false, f.data, f.len, t);
  };
  for (int i = 0; i < 10; ++i, t += 100) {
    send(status_ok());
    send(near(C, C, 90));
    d = sel.update(rx, t);
  }
  CHECK(d.active_class == C);
  CHECK(d.params.gait == Gait::trot);
  // Sender silent: after the 250 ms timeout the selector falls back.
  std::vector<DecisionReason> reasons;
  for (int i = 0; i < 4; ++i, t += 100) reasons.push_back(sel.update(rx, t).reason);
  CHECK(reasons[0] == DecisionReason::steady);  // 100 ms old
  CHECK(reasons[1] == DecisionReason::steady);  // 200 ms old
  CHECK(reasons[2] == DecisionReason::no_heartbeat);  // 300 ms old
  CHECK(sel.active_class() == U);
  CHECK(rx.monitor(MessageKind::perception_status).counters().timeouts == 1);
  CHECK(rx.monitor(MessageKind::terrain_zones).counters().timeouts == 1);
  // A corrupted stream is never acted on.
  for (int i = 0; i < 20; ++i, t += 100) {
    TxFrame f;
    REQUIRE(tx.make(status_ok(), f));
    f.data[3] ^= 0x10;
    rx.on_frame(f.id, false, f.data, f.len, t);
    d = sel.update(rx, t);
    CHECK(d.fallback);
  }
  CHECK(rx.monitor(MessageKind::perception_status).counters().bad_crc == 20);
}
