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
