// footing-terrain-2 shape messages: codec (layout, unknown values, rounding, saturation,
// refusals) and the receiver's E2E / freshness checks on them.
#include <catch2/catch.hpp>

#include <cstdint>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/receiver.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

ZoneShape zone(Negotiability n, std::uint16_t up_mm, std::uint16_t down_mm, std::uint8_t slope_deg) {
  ZoneShape z;
  z.negotiability = n;
  z.step_up_mm = up_mm;
  z.step_down_mm = down_mm;
  z.slope_deg = slope_deg;
  return z;
}

TerrainShape shape_of(Band b, const ZoneShape& left, const ZoneShape& right) {
  TerrainShape m;
  m.band = b;
  m.at(Side::left) = left;
  m.at(Side::right) = right;
  return m;
}

bool same(const ZoneShape& a, const ZoneShape& b) {
  return a.negotiability == b.negotiability && a.step_up_mm == b.step_up_mm &&
         a.step_down_mm == b.step_down_mm && a.slope_deg == b.slope_deg;
}

TerrainShape round_trip(const TerrainShape& in, std::uint8_t* sat = nullptr) {
  std::uint8_t f[8];
  REQUIRE(encode(in, 3, f, sat));
  TerrainShape out;
  REQUIRE(decode(f, 8, in.band, out) == DecodeStatus::ok);
  CHECK(out.band == in.band);
  return out;
}

TerrainHazard round_trip(const TerrainHazard& in, std::uint8_t* sat = nullptr) {
  std::uint8_t f[8];
  REQUIRE(encode(in, 3, f, sat));
  TerrainHazard out;
  out.kind = HazardKind::gap;  // overwritten by a good decode
  REQUIRE(decode(f, 8, out) == DecodeStatus::ok);
  return out;
}

}  // namespace

TEST_CASE("shape messages: new ids after the terrain-1 block, their own data ids") {
  CHECK(kTerrain1MessageCount == 3);
  CHECK(info(MessageKind::terrain_zones).id_offset == 0);  // terrain-1 ids unchanged
  CHECK(info(MessageKind::perception_status).id_offset == 2);
  CHECK(info(MessageKind::terrain_shape_near).id_offset == 3);
  CHECK(info(MessageKind::terrain_shape_far).id_offset == 5);
  CHECK(info(MessageKind::terrain_hazard).id_offset == 6);
  for (std::uint8_t k = 0; k < kMessageCount; ++k) {
    CHECK(kMessages[k].id_offset == k);
    CHECK(kMessages[k].data_id == 0x1F01 + k);
  }
  CHECK(shape_kind(Band::mid) == MessageKind::terrain_shape_mid);
}

TEST_CASE("TerrainShape: golden frame pins the layout") {
  const TerrainShape m = shape_of(Band::near, zone(Negotiability::rough, 100, 5, 12),
                                  zone(Negotiability::gap, kStepUnknown_mm, 630, kSlopeUnknown_deg));
  std::uint8_t f[8];
  REQUIRE(encode(m, 9, f));
  CHECK(get_bits_le(f, 8, 4) == 9);
  CHECK(get_bits_le(f, 12, 3) == 2);    // left negotiability rough
  CHECK(get_bits_le(f, 15, 3) == 4);    // right negotiability gap
  CHECK(get_bits_le(f, 18, 7) == 20);   // left step up 100 mm / 5
  CHECK(get_bits_le(f, 25, 7) == 1);    // left step down 5 mm
  CHECK(get_bits_le(f, 32, 6) == 12);   // left slope
  CHECK(get_bits_le(f, 38, 7) == 127);  // right step up unknown
  CHECK(get_bits_le(f, 45, 7) == 126);  // right step down 630 mm
  CHECK(get_bits_le(f, 52, 6) == 63);   // right slope unknown
  CHECK(get_bits_le(f, 58, 6) == 0);    // reserved
  CHECK(f[0] == e2e_crc(0x1F04, f));
}

TEST_CASE("TerrainShape round trip: every signal at its limits and unknown, every band") {
  for (const Band b : {Band::near, Band::mid, Band::far}) {
    for (const Negotiability n : {Negotiability::unknown, Negotiability::free, Negotiability::rough,
                                  Negotiability::obstacle, Negotiability::gap}) {
      const ZoneShape lo = zone(n, 0, 0, 0);
      const ZoneShape hi = zone(n, kMaxStep_mm, kMaxStep_mm, kMaxSlope_deg);
      const ZoneShape unk = zone(n, kStepUnknown_mm, kStepUnknown_mm, kSlopeUnknown_deg);
      for (const ZoneShape& a : {lo, hi, unk}) {
        for (const ZoneShape& c : {lo, hi, unk, zone(Negotiability::free, 315, 45, 31)}) {
          const TerrainShape out = round_trip(shape_of(b, a, c));
          CHECK(same(out.at(Side::left), a));
          CHECK(same(out.at(Side::right), c));
        }
      }
    }
  }
}

TEST_CASE("unknown never decodes as free or as a zero step") {
  const TerrainShape out = round_trip(TerrainShape{});  // default: everything unknown
  for (const ZoneShape& z : out.zone) {
    CHECK(z.negotiability == Negotiability::unknown);
    CHECK(z.step_up_mm == kStepUnknown_mm);
    CHECK(z.step_down_mm == kStepUnknown_mm);
    CHECK(z.slope_deg == kSlopeUnknown_deg);
  }
  // All-zero payload bytes (a sender that forgot to fill the frame) say: unknown
  // negotiability, and steps of 0 only because they were sent as 0.
  std::uint8_t f[8] = {};
  f[0] = e2e_crc(info(MessageKind::terrain_shape_near).data_id, f);
  TerrainShape z;
  REQUIRE(decode(f, 8, Band::near, z) == DecodeStatus::ok);
  CHECK(z.at(Side::left).negotiability == Negotiability::unknown);
  const TerrainHazard h = round_trip(TerrainHazard{});
  CHECK(h.kind == HazardKind::unknown);
  CHECK(h.distance_mm == kHazardNoDistance_mm);
  CHECK(h.height_mm == kStepUnknown_mm);
}

TEST_CASE("steps round to 5 mm, slopes and steps saturate and say how many") {
  std::uint8_t sat = 99;
  TerrainShape out = round_trip(
      shape_of(Band::mid, zone(Negotiability::free, 102, 103, 7), zone(Negotiability::free, 2, 628, 0)),
      &sat);
  CHECK(sat == 0);
  CHECK(out.at(Side::left).step_up_mm == 100);
  CHECK(out.at(Side::left).step_down_mm == 105);  // halves up
  CHECK(out.at(Side::right).step_up_mm == 0);
  CHECK(out.at(Side::right).step_down_mm == 630);
  out = round_trip(
      shape_of(Band::far, zone(Negotiability::obstacle, 631, 5000, 63), zone(Negotiability::free, 0, 0, 90)),
      &sat);
  CHECK(sat == 4);
  CHECK(out.at(Side::left).step_up_mm == kMaxStep_mm);  // saturated, not unknown
  CHECK(out.at(Side::left).step_down_mm == kMaxStep_mm);
  CHECK(out.at(Side::left).slope_deg == kMaxSlope_deg);
  CHECK(out.at(Side::right).slope_deg == kMaxSlope_deg);

  TerrainTransmitter tx;
  TxFrame fr;
  REQUIRE(tx.make(
      shape_of(Band::far, zone(Negotiability::free, 700, 0, 0), zone(Negotiability::free, 0, 0, 0)), fr));
  CHECK(fr.id == kDefaultBaseId + 5);
  CHECK(tx.saturated() == 1);
  TerrainHazard h;
  h.kind = HazardKind::obstacle;
  h.distance_mm = 20000;
  h.search_range_mm = 20000;
  h.height_mm = 640;
  REQUIRE(tx.make(h, fr));
  CHECK(fr.id == kDefaultBaseId + 6);
  CHECK(tx.saturated() == 4);
  CHECK(tx.rejected() == 0);
}

TEST_CASE("TerrainHazard round trip: kinds, distances, none within range, unknown height") {
  for (const HazardKind k : {HazardKind::unknown, HazardKind::none, HazardKind::obstacle, HazardKind::gap}) {
    for (const std::uint16_t d :
         {std::uint16_t{0}, std::uint16_t{1230}, kMaxHazardDistance_mm, kHazardNoDistance_mm}) {
      for (const std::uint16_t range : {std::uint16_t{0}, std::uint16_t{4000}, kMaxSearchRange_mm}) {
        for (const std::uint16_t height :
             {std::uint16_t{0}, std::uint16_t{120}, kMaxStep_mm, kStepUnknown_mm}) {
          TerrainHazard in;
          in.kind = k;
          in.distance_mm = d;
          in.search_range_mm = range;
          in.height_mm = height;
          std::uint8_t sat = 99;
          const TerrainHazard out = round_trip(in, &sat);
          CHECK(sat == 0);
          CHECK(out.kind == k);
          CHECK(out.distance_mm == d);
          CHECK(out.search_range_mm == range);
          CHECK(out.height_mm == height);
        }
      }
    }
  }
  TerrainHazard in;
  in.kind = HazardKind::gap;
  in.distance_mm = 1234;  // rounds to 10 mm
  in.search_range_mm = 10225;
  in.height_mm = 152;
  std::uint8_t sat = 99;
  const TerrainHazard out = round_trip(in, &sat);
  CHECK(sat == 0);
  CHECK(out.distance_mm == 1230);
  CHECK(out.search_range_mm == kMaxSearchRange_mm);
  CHECK(out.height_mm == 150);
  in.distance_mm = kMaxHazardDistance_mm + 1;  // saturates, never becomes "not applicable"
  CHECK(round_trip(in, &sat).distance_mm == kMaxHazardDistance_mm);
  CHECK(sat == 1);
}

TEST_CASE("shape encoders refuse undefined enums and bands and leave the output alone") {
  std::uint8_t f[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  TerrainShape bad_neg;
  bad_neg.at(Side::right).negotiability = static_cast<Negotiability>(5);
  CHECK_FALSE(encode(bad_neg, 0, f));
  TerrainShape bad_band;
  bad_band.band = static_cast<Band>(3);
  CHECK_FALSE(encode(bad_band, 0, f));
  TerrainHazard bad_kind;
  bad_kind.kind = static_cast<HazardKind>(4);
  CHECK_FALSE(encode(bad_kind, 0, f));
  for (std::uint8_t i = 0; i < 8; ++i) CHECK(f[i] == i + 1);
  TerrainTransmitter tx;
  TxFrame fr;
  CHECK_FALSE(tx.make(bad_band, fr));
  CHECK_FALSE(tx.make(bad_kind, fr));
  CHECK(tx.rejected() == 2);
  CHECK(tx.next_counter(MessageKind::terrain_hazard) == 0);
}

TEST_CASE("shape decoders refuse wrong length, any flipped bit, another band's frame, undefined values") {
  const TerrainShape m =
      shape_of(Band::mid, zone(Negotiability::free, 80, 0, 3), zone(Negotiability::rough, 20, 40, 5));
  std::uint8_t f[8];
  REQUIRE(encode(m, 4, f));
  TerrainShape out;
  out.at(Side::left).negotiability = Negotiability::gap;  // sentinel: must stay untouched
  CHECK(decode(f, 7, Band::mid, out) == DecodeStatus::wrong_length);
  CHECK(decode(nullptr, 8, Band::mid, out) == DecodeStatus::wrong_length);
  for (unsigned bit = 0; bit < 64; ++bit) {
    std::uint8_t g[8];
    for (unsigned i = 0; i < 8; ++i) g[i] = f[i];
    g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1U << (bit % 8)));
    CHECK(decode(g, 8, Band::mid, out) == DecodeStatus::bad_crc);
  }
  // The mid frame read as near or far (or as the hazard) fails on the data id.
  CHECK(decode(f, 8, Band::near, out) == DecodeStatus::bad_crc);
  CHECK(decode(f, 8, Band::far, out) == DecodeStatus::bad_crc);
  TerrainHazard h;
  CHECK(decode(f, 8, h) == DecodeStatus::bad_crc);
  CHECK(out.at(Side::left).negotiability == Negotiability::gap);

  put_bits_le(f, 15, 3, 5);  // right negotiability 5: undefined
  f[0] = e2e_crc(info(MessageKind::terrain_shape_mid).data_id, f);
  CHECK(decode(f, 8, Band::mid, out) == DecodeStatus::invalid_value);

  REQUIRE(encode(TerrainHazard{}, 0, f));
  put_bits_le(f, 12, 3, 4);  // hazard kind 4: undefined
  f[0] = e2e_crc(info(MessageKind::terrain_hazard).data_id, f);
  CHECK(decode(f, 8, h) == DecodeStatus::invalid_value);
  for (unsigned bit = 0; bit < 64; ++bit) {
    std::uint8_t g[8];
    REQUIRE(encode(TerrainHazard{}, 0, g));
    g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1U << (bit % 8)));
    CHECK(decode(g, 8, h) == DecodeStatus::bad_crc);
  }
}

TEST_CASE("receiver: shape frames get the same E2E and freshness checks") {
  TerrainTransmitter tx;
  TerrainReceiver rx;
  CHECK_FALSE(rx.shape_seen());
  const TerrainShape m =
      shape_of(Band::near, zone(Negotiability::free, 0, 0, 2), zone(Negotiability::free, 0, 0, 2));
  TxFrame f;
  REQUIRE(tx.make(m, f));
  CHECK(rx.on_frame(f.id, false, f.data, f.len, 0).verdict == FrameVerdict::syncing);
  CHECK(rx.shape_seen());  // a good frame, even one only synchronising, shows a terrain-2 sender
  CHECK(rx.shape(Band::near, 0) == nullptr);
  REQUIRE(tx.make(m, f));
  const RxResult r = rx.on_frame(f.id, false, f.data, f.len, 100);
  CHECK(r.kind == MessageKind::terrain_shape_near);
  CHECK(r.verdict == FrameVerdict::accepted);
  REQUIRE(rx.shape(Band::near, 100) != nullptr);
  CHECK(rx.shape(Band::near, 100)->at(Side::left).negotiability == Negotiability::free);
  CHECK(rx.shape(Band::mid, 100) == nullptr);  // never received

  // A flipped bit: dropped, counted, the stored shape is the old one.
  REQUIRE(
      tx.make(shape_of(Band::near, zone(Negotiability::gap, 0, 0, 0), zone(Negotiability::gap, 0, 0, 0)), f));
  TxFrame bad = f;
  bad.data[5] ^= 0x04;
  CHECK(rx.on_frame(bad.id, false, bad.data, bad.len, 150).verdict == FrameVerdict::bad_crc);
  CHECK(rx.shape(Band::near, 150)->at(Side::left).negotiability == Negotiability::free);
  // A wrong (repeated) counter: the frame that was accepted at 100 ms again.
  TxFrame again;
  REQUIRE(encode(m, 1, again.data));
  CHECK(rx.on_frame(f.id, false, again.data, 8, 160).verdict == FrameVerdict::repeated);
  // A counter jump beyond max_delta: out of sequence, dropped.
  TxFrame jump;
  REQUIRE(encode(shape_of(Band::near, zone(Negotiability::gap, 0, 0, 0), zone(Negotiability::gap, 0, 0, 0)),
                 9, jump.data));
  CHECK(rx.on_frame(f.id, false, jump.data, 8, 170).verdict == FrameVerdict::out_of_sequence);
  CHECK(rx.shape(Band::near, 170)->at(Side::left).negotiability == Negotiability::free);
  const ChannelCounters& c = rx.monitor(MessageKind::terrain_shape_near).counters();
  CHECK(c.bad_crc == 1);
  CHECK(c.repeated == 1);
  CHECK(c.out_of_sequence == 1);
  CHECK(rx.total_failures() == 3);

  // Stale: after the 250 ms timeout the shape is gone (the selector reads unknown).
  CHECK(rx.shape(Band::near, 350) != nullptr);
  CHECK(rx.shape(Band::near, 351) == nullptr);
  rx.poll(400);
  CHECK(c.timeouts == 1);
  CHECK(rx.shape_seen());

  // The hazard channel.
  TerrainHazard h;
  h.kind = HazardKind::gap;
  h.distance_mm = 800;
  h.search_range_mm = 3000;
  for (std::uint32_t t = 500; t <= 600; t += 100) {
    REQUIRE(tx.make(h, f));
    rx.on_frame(f.id, false, f.data, f.len, t);
  }
  REQUIRE(rx.hazard(600) != nullptr);
  CHECK(rx.hazard(600)->kind == HazardKind::gap);
  CHECK(rx.hazard(600)->distance_mm == 800);
  CHECK(rx.hazard(851) == nullptr);
}

TEST_CASE("receiver: a terrain-1 receiver's ids are unchanged; the block is base + 0..6") {
  ReceiverConfig cfg;
  cfg.base_id = 0x7F9;  // the highest base that fits seven ids
  TerrainReceiver top(cfg);
  CHECK_FALSE(top.base_id_rejected());
  cfg.base_id = 0x7FA;
  TerrainReceiver over(cfg);
  CHECK(over.base_id_rejected());
  TerrainReceiver rx;
  std::uint8_t f[8] = {};
  CHECK(rx.on_frame(kDefaultBaseId + 7, false, f, 8, 0).verdict == FrameVerdict::not_ours);
  CHECK(rx.on_frame(kDefaultBaseId + 6, false, f, 8, 0).ours);
}
