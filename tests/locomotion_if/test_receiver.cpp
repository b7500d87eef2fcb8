#include <catch2/catch.hpp>

#include <cstdint>

#include "footing/locomotion_if/receiver.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

TerrainZones zones_of(TerrainClass c, std::uint8_t conf) {
  TerrainZones z;
  for (auto& band : z.zone) {
    for (auto& s : band) s = {c, conf};
  }
  return z;
}

// A zones frame with an explicit counter (bypassing the transmitter's sequence).
TxFrame zones_frame(std::uint8_t counter, TerrainClass c = TerrainClass::grass) {
  TxFrame f;
  f.id = kDefaultBaseId;
  f.len = 8;
  REQUIRE(encode(zones_of(c, 90), counter, f.data));
  return f;
}

RxResult feed(TerrainReceiver& rx, const TxFrame& f, std::uint32_t now_ms) {
  return rx.on_frame(f.id, false, f.data, f.len, now_ms);
}

const ChannelCounters& zc(const TerrainReceiver& rx) {
  return rx.monitor(MessageKind::terrain_zones).counters();
}

}  // namespace

TEST_CASE("first frame only synchronises; the next in sequence is accepted") {
  TerrainReceiver rx;
  CHECK(rx.zones(0) == nullptr);
  CHECK(feed(rx, zones_frame(5), 0).verdict == FrameVerdict::syncing);
  CHECK(rx.zones(0) == nullptr);
  const RxResult r = feed(rx, zones_frame(6), 100);
  CHECK(r.ours);
  CHECK(r.kind == MessageKind::terrain_zones);
  CHECK(r.verdict == FrameVerdict::accepted);
  REQUIRE(rx.zones(100) != nullptr);
  CHECK(rx.zones(100)->at(Band::near, Side::left).terrain_class == TerrainClass::grass);
  CHECK(zc(rx).syncing == 1);
  CHECK(zc(rx).accepted == 1);
}

TEST_CASE("alive counter wraps 15 -> 0 without loss") {
  TerrainReceiver rx;
  std::uint32_t t = 0;
  for (unsigned i = 0; i < 40; ++i, t += 100) {
    const FrameVerdict v = feed(rx, zones_frame(static_cast<std::uint8_t>((10 + i) % 16)), t).verdict;
    CHECK(v == (i == 0 ? FrameVerdict::syncing : FrameVerdict::accepted));
  }
  CHECK(zc(rx).accepted == 39);
  CHECK(zc(rx).lost == 0);
  CHECK(rx.total_failures() == 0);
}

TEST_CASE("one lost frame is tolerated and counted; two are out of sequence") {
  TerrainReceiver rx;  // max_counter_delta 2
  feed(rx, zones_frame(0), 0);
  feed(rx, zones_frame(1), 100);
  CHECK(feed(rx, zones_frame(3), 300).verdict == FrameVerdict::accepted_lost);
  CHECK(zc(rx).lost == 1);
  // Across the wrap: 15 -> 1 is a step of 2.
  feed(rx, zones_frame(15, TerrainClass::sand), 300);  // delta 12: out of sequence
  CHECK(zc(rx).out_of_sequence == 1);
  CHECK(rx.zones(300)->at(Band::near, Side::left).terrain_class == TerrainClass::grass);  // not stored
  CHECK(feed(rx, zones_frame(1, TerrainClass::sand), 400).verdict == FrameVerdict::accepted_lost);
  CHECK(rx.zones(400)->at(Band::near, Side::left).terrain_class == TerrainClass::sand);
  // Three frames lost (delta 4): refused, channel re-synchronises on the next step.
  CHECK(feed(rx, zones_frame(5, TerrainClass::metal), 500).verdict == FrameVerdict::out_of_sequence);
  CHECK(rx.zones(500)->at(Band::near, Side::left).terrain_class == TerrainClass::sand);
  CHECK(feed(rx, zones_frame(6, TerrainClass::metal), 550).verdict == FrameVerdict::accepted);
  CHECK(rx.zones(550)->at(Band::near, Side::left).terrain_class == TerrainClass::metal);
  CHECK(zc(rx).out_of_sequence == 2);
}

TEST_CASE("repeated and out-of-order frames are dropped and counted") {
  TerrainReceiver rx;
  feed(rx, zones_frame(7), 0);
  feed(rx, zones_frame(8), 100);
  CHECK(feed(rx, zones_frame(8, TerrainClass::metal), 150).verdict == FrameVerdict::repeated);
  CHECK(zc(rx).repeated == 1);
  CHECK(feed(rx, zones_frame(7, TerrainClass::metal), 160).verdict == FrameVerdict::out_of_sequence);
  CHECK(zc(rx).out_of_sequence == 1);
  CHECK(rx.zones(160)->at(Band::near, Side::left).terrain_class == TerrainClass::grass);
  // The old frame became the reference; 8 steps from it and is accepted.
  CHECK(feed(rx, zones_frame(8, TerrainClass::concrete), 200).verdict == FrameVerdict::accepted);
  CHECK(rx.zones(200)->at(Band::near, Side::left).terrain_class == TerrainClass::concrete);
  // A repeat while unsynchronised is still a repeat.
  TerrainReceiver rx2;
  feed(rx2, zones_frame(3), 0);
  CHECK(feed(rx2, zones_frame(3), 10).verdict == FrameVerdict::repeated);
  CHECK(rx2.zones(10) == nullptr);
}

TEST_CASE("timeout: stale data is never returned; recovery needs re-synchronisation") {
  TerrainReceiver rx;  // zones timeout 250 ms
  feed(rx, zones_frame(0), 1000);
  feed(rx, zones_frame(1), 1100);
  CHECK(rx.zones(1350) != nullptr);  // exactly 250 ms old: still fresh
  CHECK(rx.zones(1351) == nullptr);
  rx.poll(1351);
  rx.poll(1400);
  CHECK(zc(rx).timeouts == 1);  // counted once per transition
  CHECK(rx.monitor(MessageKind::terrain_zones).age_ms(1400) == 300);
  // The sender went on counting; the next frame only re-synchronises.
  CHECK(feed(rx, zones_frame(9), 2000).verdict == FrameVerdict::syncing);
  CHECK(rx.zones(2000) == nullptr);
  CHECK(feed(rx, zones_frame(10), 2100).verdict == FrameVerdict::accepted);
  CHECK(rx.zones(2100) != nullptr);
  // Even a frame whose counter happens to step from the stale reference re-synchronises.
  rx.poll(3000);
  CHECK(zc(rx).timeouts == 2);
  CHECK(feed(rx, zones_frame(11), 3000).verdict == FrameVerdict::syncing);
}

TEST_CASE("timeout detection works across the 32-bit millisecond wrap") {
  TerrainReceiver rx;
  const std::uint32_t t0 = 0xFFFFFF00U;
  feed(rx, zones_frame(0), t0);
  feed(rx, zones_frame(1), t0 + 100);
  CHECK(rx.zones(t0 + 300U) != nullptr);  // wrapped past zero
  CHECK(rx.zones(t0 + 351U) == nullptr);
}

TEST_CASE("corrupted frames are never stored and each kind is counted") {
  TerrainReceiver rx;
  feed(rx, zones_frame(0), 0);
  feed(rx, zones_frame(1), 100);
  TxFrame bad = zones_frame(2, TerrainClass::metal);
  bad.data[5] ^= 0x40;
  CHECK(feed(rx, bad, 150).verdict == FrameVerdict::bad_crc);
  TxFrame shrt = zones_frame(2, TerrainClass::metal);
  CHECK(rx.on_frame(shrt.id, false, shrt.data, 6, 160).verdict == FrameVerdict::wrong_length);
  TxFrame inv = zones_frame(2, TerrainClass::metal);
  put_bits_le(inv.data, 16, 3, 6);
  inv.data[0] = e2e_crc(info(MessageKind::terrain_zones).data_id, inv.data);
  CHECK(feed(rx, inv, 170).verdict == FrameVerdict::invalid_value);
  CHECK(zc(rx).bad_crc == 1);
  CHECK(zc(rx).wrong_length == 1);
  CHECK(zc(rx).invalid_value == 1);
  CHECK(rx.zones(170)->at(Band::near, Side::left).terrain_class == TerrainClass::grass);
  // The corrupted frames consumed no counter value: 2 is still the next step.
  CHECK(feed(rx, zones_frame(2, TerrainClass::metal), 200).verdict == FrameVerdict::accepted);
  CHECK(rx.total_failures() == 3);
}

TEST_CASE("routing: base id, foreign, extended and other-message frames") {
  ReceiverConfig cfg;
  cfg.base_id = 0x300;
  TerrainReceiver rx(cfg);
  TerrainTransmitter tx(0x300);
  TxFrame f;
  REQUIRE(tx.make(PerceptionStatus{}, f));
  CHECK(rx.on_frame(0x302, true, f.data, 8, 0).verdict == FrameVerdict::not_ours);  // extended
  // footing-terrain-2: base + 3..6 are the shape messages, so the first foreign id above
  // the block is base + 7 (it was base + 3 in terrain-1).
  CHECK(rx.on_frame(0x307, false, f.data, 8, 0).verdict == FrameVerdict::not_ours);
  // A status frame on a shape id fails that message's data-id CRC.
  CHECK(rx.on_frame(0x303, false, f.data, 8, 0).verdict == FrameVerdict::bad_crc);
  CHECK(rx.on_frame(0x2FF, false, f.data, 8, 0).verdict == FrameVerdict::not_ours);
  CHECK(rx.not_ours() == 3);
  // A status frame arriving on the zones id fails the data-id CRC.
  CHECK(rx.on_frame(0x300, false, f.data, 8, 0).verdict == FrameVerdict::bad_crc);
  CHECK(rx.on_frame(0x302, false, f.data, 8, 0).verdict == FrameVerdict::syncing);
  REQUIRE(tx.make(PerceptionStatus{}, f));
  CHECK(rx.on_frame(0x302, false, f.data, 8, 100).verdict == FrameVerdict::accepted);
  CHECK(rx.status(100) != nullptr);
  CHECK(rx.zones(100) == nullptr);
  CHECK(rx.change(100) == nullptr);
  CHECK_FALSE(rx.base_id_rejected());
  ReceiverConfig bad;
  bad.base_id = 0x7FE;
  const TerrainReceiver rx_bad(bad);
  CHECK(rx_bad.base_id_rejected());
  CHECK(rx_bad.base_id() == kDefaultBaseId);
}

TEST_CASE("max_counter_delta 1 tolerates no loss") {
  ReceiverConfig cfg;
  cfg.max_counter_delta = 1;
  TerrainReceiver rx(cfg);
  feed(rx, zones_frame(0), 0);
  feed(rx, zones_frame(1), 100);
  CHECK(feed(rx, zones_frame(3), 200).verdict == FrameVerdict::out_of_sequence);
}
