#include <catch2/catch.hpp>

#include <cstdint>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/crc8.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

TerrainZones zones_all(TerrainClass c, std::uint8_t conf) {
  TerrainZones z;
  for (auto& band : z.zone) {
    for (auto& s : band) s = {c, conf};
  }
  return z;
}

bool same(const TerrainZones& a, const TerrainZones& b) {
  for (unsigned i = 0; i < kBandCount; ++i) {
    for (unsigned j = 0; j < kSideCount; ++j) {
      if (a.zone[i][j].terrain_class != b.zone[i][j].terrain_class ||
          a.zone[i][j].confidence_pct != b.zone[i][j].confidence_pct) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

TEST_CASE("bit access in Intel order") {
  std::uint8_t d[8] = {};
  put_bits_le(d, 12, 12, 0xABC);
  CHECK(d[1] == 0xC0);
  CHECK(d[2] == 0xAB);
  CHECK(get_bits_le(d, 12, 12) == 0xABC);
  put_bits_le(d, 12, 12, 0);
  for (const auto b : d) CHECK(b == 0);
  put_bits_le(d, 60, 4, 0xF);
  CHECK(d[7] == 0xF0);
}

TEST_CASE("E2E CRC mixes in the data id and covers bytes 1..7") {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  REQUIRE(crc8_j1850(check, sizeof check) == 0x4B);
  std::uint8_t f[8] = {0x00, 1, 2, 3, 4, 5, 6, 7};
  const std::uint8_t expect_bytes[] = {0x01, 0x1F, 1, 2, 3, 4, 5, 6, 7};
  CHECK(e2e_crc(0x1F01, f) == crc8_j1850(expect_bytes, sizeof expect_bytes));
  f[0] = 0xAA;  // byte 0 (the CRC itself) is not covered
  CHECK(e2e_crc(0x1F01, f) == crc8_j1850(expect_bytes, sizeof expect_bytes));
  CHECK(e2e_crc(0x1F01, f) != e2e_crc(0x1F02, f));
}

TEST_CASE("TerrainZones: golden frame pins the layout") {
  TerrainZones z;
  z.at(Band::near, Side::left) = {TerrainClass::grass, 100};    // raw 1, 20
  z.at(Band::near, Side::right) = {TerrainClass::sand, 5};      // raw 2, 1
  z.at(Band::mid, Side::left) = {TerrainClass::concrete, 50};   // raw 3, 10
  z.at(Band::mid, Side::right) = {TerrainClass::metal, 0};      // raw 4, 0
  z.at(Band::far, Side::left) = {TerrainClass::unknown, 95};    // raw 0, 19
  z.at(Band::far, Side::right) = {TerrainClass::grass, 60};     // raw 1, 12
  std::uint8_t f[8];
  REQUIRE(encode(z, 0x13, f));  // counter taken mod 16 -> 3
  CHECK(f[1] == 0x03);
  CHECK(f[2] == (1 | (20 << 3)));
  CHECK(f[3] == (2 | (1 << 3)));
  CHECK(f[4] == (3 | (10 << 3)));
  CHECK(f[5] == 4);
  CHECK(f[6] == (19 << 3));
  CHECK(f[7] == (1 | (12 << 3)));
  CHECK(f[0] == e2e_crc(0x1F01, f));
  TerrainZones back;
  REQUIRE(decode(f, 8, back) == DecodeStatus::ok);
  CHECK(same(z, back));
}

TEST_CASE("TerrainZones round trip at every signal's limits") {
  for (std::uint8_t c = 0; c < kTerrainClassCount; ++c) {
    for (const std::uint8_t conf : {std::uint8_t{0}, std::uint8_t{50}, std::uint8_t{100}}) {
      for (unsigned zone = 0; zone < kBandCount * kSideCount; ++zone) {
        TerrainZones z = zones_all(TerrainClass::concrete, 75);
        z.zone[zone / 2][zone % 2] = {static_cast<TerrainClass>(c), conf};
        std::uint8_t f[8];
        REQUIRE(encode(z, 0, f));
        TerrainZones back = zones_all(TerrainClass::unknown, 0);
        REQUIRE(decode(f, 8, back) == DecodeStatus::ok);
        CHECK(same(z, back));
      }
    }
  }
}

TEST_CASE("confidence rounds to the 5 % wire step") {
  std::uint8_t f[8];
  TerrainZones back;
  REQUIRE(encode(zones_all(TerrainClass::grass, 37), 0, f));
  REQUIRE(decode(f, 8, back) == DecodeStatus::ok);
  CHECK(back.zone[0][0].confidence_pct == 35);
  REQUIRE(encode(zones_all(TerrainClass::grass, 38), 0, f));
  REQUIRE(decode(f, 8, back) == DecodeStatus::ok);
  CHECK(back.zone[0][0].confidence_pct == 40);
}

TEST_CASE("encoders refuse values outside the contract and leave the output alone") {
  std::uint8_t f[8] = {0xEE, 0xEE, 0xEE, 0xEE, 0xEE, 0xEE, 0xEE, 0xEE};
  CHECK_FALSE(encode(zones_all(TerrainClass::grass, 101), 0, f));
  CHECK_FALSE(encode(zones_all(static_cast<TerrainClass>(5), 50), 0, f));
  TerrainChange c;
  c.distance_mm = 4096;
  CHECK_FALSE(encode(c, 0, f));
  c.distance_mm = 100;
  c.distance_sigma_mm = 511;
  CHECK_FALSE(encode(c, 0, f));
  c.distance_sigma_mm = 0;
  c.next_class = static_cast<TerrainClass>(7);
  CHECK_FALSE(encode(c, 0, f));
  PerceptionStatus s;
  s.state = static_cast<PerceptionState>(4);
  CHECK_FALSE(encode(s, 0, f));
  for (const auto b : f) CHECK(b == 0xEE);
}

TEST_CASE("TerrainChange round trip at every signal's limits") {
  const std::uint16_t distances[] = {0, 2047, kMaxChangeDistance_mm, kNoChange_mm};
  const std::uint16_t sigmas[] = {0, 256, kMaxChangeSigma_mm};
  for (const auto d : distances) {
    for (const auto s : sigmas) {
      for (std::uint8_t c = 0; c < kTerrainClassCount; ++c) {
        TerrainChange m;
        m.distance_mm = d;
        m.distance_sigma_mm = s;
        m.current_class = static_cast<TerrainClass>(c);
        m.current_confidence_pct = c % 2 == 0 ? 100 : 0;
        m.next_class = static_cast<TerrainClass>(4 - c);
        m.next_confidence_pct = c % 2 == 0 ? 0 : 100;
        std::uint8_t f[8];
        REQUIRE(encode(m, c, f));
        TerrainChange b;
        REQUIRE(decode(f, 8, b) == DecodeStatus::ok);
        CHECK(b.distance_mm == d);
        CHECK(b.distance_sigma_mm == s);
        CHECK(b.current_class == m.current_class);
        CHECK(b.current_confidence_pct == m.current_confidence_pct);
        CHECK(b.next_class == m.next_class);
        CHECK(b.next_confidence_pct == m.next_confidence_pct);
      }
    }
  }
  TerrainChange m;
  m.distance_sigma_mm = 7;  // rounds to 8 (2 mm step, halves up)
  std::uint8_t f[8];
  REQUIRE(encode(m, 0, f));
  TerrainChange b;
  REQUIRE(decode(f, 8, b) == DecodeStatus::ok);
  CHECK(b.distance_sigma_mm == 8);
  CHECK(b.distance_mm == kNoChange_mm);
}

TEST_CASE("PerceptionStatus round trip at every signal's limits") {
  for (std::uint8_t st = 0; st < 4; ++st) {
    for (std::uint8_t h = 0; h < 4; ++h) {
      for (const std::uint16_t v : {std::uint16_t{0}, std::uint16_t{511}, std::uint16_t{1023}}) {
        PerceptionStatus m;
        m.state = static_cast<PerceptionState>(st);
        m.laser = static_cast<Health>(h);
        m.tilt = static_cast<Health>(3 - h);
        m.camera = static_cast<Health>((h + 1) % 4);
        m.can = static_cast<Health>((h + 2) % 4);
        m.processing_latency_ms = v;
        m.dropped_laser_scans_total = static_cast<std::uint16_t>(v * 4U + 3U);       // up to 4095
        m.dropped_camera_frames_total = static_cast<std::uint16_t>(4095U - v * 4U);  // down to 3
        std::uint8_t f[8];
        REQUIRE(encode(m, 15, f));
        PerceptionStatus b;
        REQUIRE(decode(f, 8, b) == DecodeStatus::ok);
        CHECK(b.state == m.state);
        CHECK(b.laser == m.laser);
        CHECK(b.tilt == m.tilt);
        CHECK(b.camera == m.camera);
        CHECK(b.can == m.can);
        CHECK(b.processing_latency_ms == v);
        CHECK(b.dropped_laser_scans_total == m.dropped_laser_scans_total);
        CHECK(b.dropped_camera_frames_total == m.dropped_camera_frames_total);
        CHECK(alive_counter(f) == 15);
      }
    }
  }
  PerceptionStatus m;
  m.processing_latency_ms = 5000;          // saturates
  m.dropped_laser_scans_total = 4096 + 7;  // wraps mod 4096
  std::uint8_t f[8];
  REQUIRE(encode(m, 0, f));
  PerceptionStatus b;
  REQUIRE(decode(f, 8, b) == DecodeStatus::ok);
  CHECK(b.processing_latency_ms == kMaxLatency_ms);
  CHECK(b.dropped_laser_scans_total == 7);
}

TEST_CASE("decoders refuse wrong length, any single-bit error and undefined values") {
  TerrainZones z = zones_all(TerrainClass::sand, 80);
  std::uint8_t f[8];
  REQUIRE(encode(z, 4, f));
  TerrainZones out = zones_all(TerrainClass::unknown, 0);
  CHECK(decode(f, 7, out) == DecodeStatus::wrong_length);
  CHECK(decode(f, 0, out) == DecodeStatus::wrong_length);
  CHECK(decode(nullptr, 8, out) == DecodeStatus::wrong_length);
  for (unsigned bit = 0; bit < 64; ++bit) {
    std::uint8_t g[8];
    for (unsigned i = 0; i < 8; ++i) g[i] = f[i];
    g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1U << (bit % 8)));
    CHECK(decode(g, 8, out) == DecodeStatus::bad_crc);
  }
  CHECK(out.zone[0][0].terrain_class == TerrainClass::unknown);  // untouched

  // A TerrainZones frame presented as another message fails on the data id.
  TerrainChange c;
  PerceptionStatus s;
  CHECK(decode(f, 8, c) == DecodeStatus::bad_crc);
  CHECK(decode(f, 8, s) == DecodeStatus::bad_crc);

  // Good CRC, undefined class 5: invalid_value.
  put_bits_le(f, 16, 3, 5);
  f[0] = e2e_crc(info(MessageKind::terrain_zones).data_id, f);
  CHECK(decode(f, 8, out) == DecodeStatus::invalid_value);
  // Good CRC, confidence raw 21 (105 %): invalid_value.
  REQUIRE(encode(z, 4, f));
  put_bits_le(f, 19, 5, 21);
  f[0] = e2e_crc(info(MessageKind::terrain_zones).data_id, f);
  CHECK(decode(f, 8, out) == DecodeStatus::invalid_value);
  // Perception state 4: invalid_value.
  REQUIRE(encode(PerceptionStatus{}, 0, f));
  put_bits_le(f, 12, 3, 4);
  f[0] = e2e_crc(info(MessageKind::perception_status).data_id, f);
  CHECK(decode(f, 8, s) == DecodeStatus::invalid_value);
}

TEST_CASE("transmitter: ids from the base, counter per message wraps mod 16") {
  TerrainTransmitter tx(0x300);
  TxFrame fr;
  for (unsigned i = 0; i < 20; ++i) {
    REQUIRE(tx.make(TerrainZones{}, fr));
    CHECK(fr.id == 0x300);
    CHECK(fr.len == 8);
    CHECK(alive_counter(fr.data) == i % 16);
  }
  REQUIRE(tx.make(TerrainChange{}, fr));
  CHECK(fr.id == 0x301);
  CHECK(alive_counter(fr.data) == 0);
  REQUIRE(tx.make(PerceptionStatus{}, fr));
  CHECK(fr.id == 0x302);
  // A refused message does not advance the counter.
  CHECK_FALSE(tx.make(zones_all(TerrainClass::grass, 200), fr));
  CHECK(tx.rejected() == 1);
  CHECK(tx.next_counter(MessageKind::terrain_zones) == 20 % 16);

  TerrainTransmitter bad(0x7FE);
  CHECK(bad.base_id_rejected());
  CHECK(bad.id(MessageKind::terrain_zones) == kDefaultBaseId);
}
