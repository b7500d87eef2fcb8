#include <catch2/catch.hpp>

#include <cstring>

#include "c_api_user.h"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

TEST_CASE("C interface: frames in, gait decisions out") {
  c_user_init(0x200);
  TerrainTransmitter tx(0x200);
  PerceptionStatus st;
  st.state = PerceptionState::ok;
  TerrainZones z;
  for (auto& band : z.zone) band[0] = band[1] = {TerrainClass::grass, 90};
  footing_loco_decision d{};
  std::uint32_t t = 0;
  for (int i = 0; i < 6; ++i, t += 100) {
    TxFrame f;
    REQUIRE(tx.make(st, f));
    const int v1 = c_user_frame(f.id, f.data, f.len, t);
    REQUIRE(tx.make(z, f));
    const int v2 = c_user_frame(f.id, f.data, f.len, t);
    CHECK(v1 == (i == 0 ? FOOTING_LOCO_SYNCING : FOOTING_LOCO_ACCEPTED));
    CHECK(v2 == v1);
    d = c_user_decide(t);
  }
  CHECK(d.gait == FOOTING_LOCO_TROT);
  CHECK(d.active_class == static_cast<std::uint8_t>(TerrainClass::grass));
  CHECK_FALSE(d.fallback);
  CHECK(d.step_height_m == Approx(default_gait_table().for_class(TerrainClass::grass).step_height_m));
  CHECK(std::strcmp(footing_loco_reason_name(d.reason), "steady") == 0);

  TxFrame f;
  REQUIRE(tx.make(st, f));
  f.data[2] ^= 1;
  CHECK(c_user_frame(f.id, f.data, f.len, t) == FOOTING_LOCO_BAD_CRC);
  CHECK(c_user_frame(0x123, f.data, f.len, t) == FOOTING_LOCO_NOT_OURS);
  d = c_user_decide(t + 300);
  CHECK(d.fallback);
  CHECK(d.gait == FOOTING_LOCO_CRAWL);
  CHECK(std::strcmp(footing_loco_reason_name(d.reason), "no_heartbeat") == 0);
  CHECK(c_user_failures() >= 1);
}

TEST_CASE("C interface: shape messages -> high step, stop; required mode without shape -> fallback") {
  c_user_init_shape_required(0x200);
  TerrainTransmitter tx(0x200);
  PerceptionStatus st;
  st.state = PerceptionState::ok;
  TerrainZones z;
  for (auto& band : z.zone) band[0] = band[1] = {TerrainClass::grass, 90};
  TerrainShape shape[kBandCount];
  for (std::uint8_t b = 0; b < kBandCount; ++b) {
    shape[b].band = static_cast<Band>(b);
    for (ZoneShape& zs : shape[b].zone) zs = {Negotiability::free, 0, 0, 1};
  }
  TerrainHazard h;
  h.kind = HazardKind::none;
  h.search_range_mm = 2000;
  std::uint32_t t = 0;
  auto tick = [&](bool with_shape) {
    TxFrame f;
    REQUIRE(tx.make(st, f));
    c_user_frame(f.id, f.data, f.len, t);
    REQUIRE(tx.make(z, f));
    c_user_frame(f.id, f.data, f.len, t);
    if (with_shape) {
      for (const TerrainShape& m : shape) {
        REQUIRE(tx.make(m, f));
        CHECK(f.id == 0x203 + static_cast<unsigned>(m.band));
        c_user_frame(f.id, f.data, f.len, t);
      }
      REQUIRE(tx.make(h, f));
      c_user_frame(f.id, f.data, f.len, t);
    }
    const footing_loco_decision d = c_user_decide(t);
    t += 100;
    return d;
  };
  footing_loco_decision d{};
  for (int i = 0; i < 6; ++i) d = tick(false);
  CHECK(d.gait == FOOTING_LOCO_CRAWL);  // no shape from a sender that must send it
  CHECK(d.shape == FOOTING_LOCO_SHAPE_UNKNOWN);
  for (int i = 0; i < 6; ++i) d = tick(true);
  CHECK(d.gait == FOOTING_LOCO_TROT);
  CHECK(d.shape == FOOTING_LOCO_SHAPE_CLEAR);
  shape[1].zone[0].step_up_mm = 100;
  d = tick(true);
  CHECK(d.gait == FOOTING_LOCO_HIGH_STEP);
  CHECK(d.step_mm == 100);
  CHECK(std::strcmp(footing_loco_reason_name(d.reason), "step_ahead") == 0);
  shape[0].zone[1].negotiability = Negotiability::gap;
  d = tick(true);
  CHECK(d.gait == FOOTING_LOCO_STAND);
  CHECK(d.shape == FOOTING_LOCO_SHAPE_STOP);
  CHECK(d.speed_limit_m_per_s == 0.0F);
  CHECK(std::strcmp(footing_loco_reason_name(d.reason), "gap_ahead") == 0);
}
