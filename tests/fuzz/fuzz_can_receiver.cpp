// libFuzzer target: the CAN receiver's E2E check (locomotion_if receiver.cpp, codec.cpp):
// frames with fuzzed ids, lengths, bytes and arrival times into a TerrainReceiver.
// Input: [base id lo, hi, max counter delta, timeout 0, 1, 2] then 12 bytes per frame:
// [selector, flags, dt, len, 8 data bytes] (message k's timeout is byte 3 + k % 3; selector
// bits 0..2 the id offset, 7 = just above the block, bit 3 a foreign id); flags bit 0 extended, bit 1 "write
// the correct CRC" (so frames get past the CRC into the counter logic), bit 2 poll first, bit 3 a long time
// step. The data is handed over in a buffer of exactly len bytes. Properties, from receiver.hpp's contract,
// checked against a shadow of each channel:
//   - routing: ours exactly for base + 0..6 (terrain-2), standard frames; not_ours counted;
//   - a frame that fails length, CRC or value checks gets that verdict and never changes
//     what is stored; an accepted frame is what the codec decodes from it;
//   - counter rules: accepted only when (counter - previous good counter) mod 16 is
//     1..max_delta, accepted_lost exactly when that step is > 1, repeated when it is 0;
//     the first good frame after start, a timeout or an out-of-sequence frame only syncs;
//   - a message is handed out only while its last accepted frame is within the timeout;
//   - every counter equals the number of events of its kind.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/receiver.hpp"

using namespace footing::loco;

namespace {

struct Shadow {
  bool has_good = false;  // a good (decoded) frame since start or the last timeout
  std::uint8_t last_good = 0;
  bool synced = false;
  bool has_data = false;
  std::uint32_t last_accepted_ms = 0;
  std::uint8_t stored[kFrameLen] = {};  // encoding of the stored message
  bool stored_valid = false;
  ChannelCounters expect{};
};

template <typename Msg>
bool reencode(const Msg& m, std::uint8_t out[kFrameLen]) {
  return encode(m, 0, out);
}

// The stored message of channel k as bytes (counter 0), or false when none is handed out.
bool stored_bytes(const TerrainReceiver& rx, MessageKind k, std::uint32_t now, std::uint8_t out[kFrameLen]) {
  switch (k) {
    case MessageKind::terrain_zones: return rx.zones(now) != nullptr && reencode(*rx.zones(now), out);
    case MessageKind::terrain_change: return rx.change(now) != nullptr && reencode(*rx.change(now), out);
    case MessageKind::perception_status: return rx.status(now) != nullptr && reencode(*rx.status(now), out);
    case MessageKind::terrain_shape_near:
    case MessageKind::terrain_shape_mid:
    case MessageKind::terrain_shape_far: {
      const auto b = static_cast<Band>(static_cast<std::uint8_t>(k) -
                                       static_cast<std::uint8_t>(MessageKind::terrain_shape_near));
      return rx.shape(b, now) != nullptr && reencode(*rx.shape(b, now), out);
    }
    case MessageKind::terrain_hazard: return rx.hazard(now) != nullptr && reencode(*rx.hazard(now), out);
  }
  return false;
}

DecodeStatus decode_as(MessageKind k, const std::uint8_t* d, std::size_t len, std::uint8_t out[kFrameLen]) {
  DecodeStatus st = DecodeStatus::ok;
  switch (k) {
    case MessageKind::terrain_zones: {
      TerrainZones m;
      st = decode(d, len, m);
      if (st == DecodeStatus::ok && !reencode(m, out)) std::abort();  // decoded values must be encodable
      break;
    }
    case MessageKind::terrain_change: {
      TerrainChange m;
      st = decode(d, len, m);
      if (st == DecodeStatus::ok && !reencode(m, out)) std::abort();
      break;
    }
    case MessageKind::perception_status: {
      PerceptionStatus m;
      st = decode(d, len, m);
      if (st == DecodeStatus::ok && !reencode(m, out)) std::abort();
      break;
    }
    case MessageKind::terrain_shape_near:
    case MessageKind::terrain_shape_mid:
    case MessageKind::terrain_shape_far: {
      TerrainShape m;
      const auto b = static_cast<Band>(static_cast<std::uint8_t>(k) -
                                       static_cast<std::uint8_t>(MessageKind::terrain_shape_near));
      st = decode(d, len, b, m);
      if (st == DecodeStatus::ok && (m.band != b || !reencode(m, out))) std::abort();
      break;
    }
    case MessageKind::terrain_hazard: {
      TerrainHazard m;
      st = decode(d, len, m);
      if (st == DecodeStatus::ok && !reencode(m, out)) std::abort();
      break;
    }
  }
  return st;
}

bool same_counters(const ChannelCounters& a, const ChannelCounters& b) {
  return a.accepted == b.accepted && a.syncing == b.syncing && a.lost == b.lost && a.repeated == b.repeated &&
         a.out_of_sequence == b.out_of_sequence && a.wrong_length == b.wrong_length &&
         a.bad_crc == b.bad_crc && a.invalid_value == b.invalid_value && a.timeouts == b.timeouts;
}

void expire(Shadow& s, std::uint16_t timeout_ms, std::uint32_t now) {
  if (s.has_data && now - s.last_accepted_ms > timeout_ms) {
    s.has_data = false;
    s.synced = false;
    s.has_good = false;
    ++s.expect.timeouts;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 6) return 0;
  ReceiverConfig cfg;
  cfg.base_id = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
  cfg.max_counter_delta = data[2];
  for (int k = 0; k < kMessageCount; ++k)
    cfg.timeout_ms[k] = static_cast<std::uint16_t>(data[3 + k % 3] * 8U);
  TerrainReceiver rx(cfg);
  const std::uint16_t base = rx.base_id();
  if (base + kMessageCount - 1 > kMaxStandardId) std::abort();
  if (rx.base_id_rejected() != (cfg.base_id > kMaxStandardId - (kMessageCount - 1))) std::abort();
  const std::uint8_t max_delta =
      cfg.max_counter_delta < 1 ? 1 : (cfg.max_counter_delta > 14 ? 14 : cfg.max_counter_delta);

  Shadow sh[kMessageCount];
  std::uint32_t not_ours = 0;
  std::uint32_t now = 0xFFFFF000U;  // close to the wrap, so that arrival times wrap too
  data += 6;
  size -= 6;
  for (; size >= 12; data += 12, size -= 12) {
    const std::uint8_t sel = data[0], flags = data[1];
    now += (flags & 8U) != 0 ? static_cast<std::uint32_t>(data[2]) << 12 : data[2];
    const std::size_t len = data[3] % 10U;
    std::uint8_t frame[kFrameLen];
    std::memcpy(frame, data + 4, kFrameLen);
    std::uint32_t id = base + (sel & 7U);  // 7: the id just above our block
    if ((sel & 8U) != 0) id = (static_cast<std::uint32_t>(sel) << 3) ^ data[4];
    const bool extended = (flags & 1U) != 0;
    const bool ours = !extended && id >= base && id < base + kMessageCount;
    if ((flags & 2U) != 0 && ours) frame[0] = e2e_crc(kMessages[id - base].data_id, frame);
    if ((flags & 4U) != 0) {
      rx.poll(now);
      for (int k = 0; k < kMessageCount; ++k)
        expire(sh[k], rx.monitor(static_cast<MessageKind>(k)).timeout_ms(), now);
    }
    std::vector<std::uint8_t> buf(frame, frame + (len < kFrameLen ? len : kFrameLen));
    buf.resize(len, 0xA5);  // lengths 9: one byte more than a frame holds

    const RxResult r = rx.on_frame(id, extended, buf.data(), buf.size(), now);
    if (r.ours != ours) std::abort();
    if (!ours) {
      ++not_ours;
      if (r.verdict != FrameVerdict::not_ours || rx.not_ours() != not_ours) std::abort();
      continue;
    }
    const auto k = static_cast<MessageKind>(id - base);
    if (r.kind != k) std::abort();
    Shadow& s = sh[id - base];
    const std::uint16_t timeout = rx.monitor(k).timeout_ms();
    std::uint8_t decoded[kFrameLen] = {};
    const DecodeStatus st = decode_as(k, buf.data(), buf.size(), decoded);
    expire(s, timeout, now);
    if (st != DecodeStatus::ok) {
      const FrameVerdict want = st == DecodeStatus::wrong_length ? FrameVerdict::wrong_length
                                : st == DecodeStatus::bad_crc    ? FrameVerdict::bad_crc
                                                                 : FrameVerdict::invalid_value;
      if (r.verdict != want) std::abort();
      if (st == DecodeStatus::wrong_length) ++s.expect.wrong_length;
      if (st == DecodeStatus::bad_crc) ++s.expect.bad_crc;
      if (st == DecodeStatus::invalid_value) ++s.expect.invalid_value;
    } else {
      const std::uint8_t c = alive_counter(buf.data());
      const auto delta = static_cast<std::uint8_t>((c - s.last_good) & 0x0FU);
      const bool steps = s.has_good && delta >= 1 && delta <= max_delta;
      FrameVerdict want;
      if (s.has_good && delta == 0) {
        want = FrameVerdict::repeated;
        ++s.expect.repeated;
      } else if (!s.synced && !steps) {
        want = FrameVerdict::syncing;
        ++s.expect.syncing;
      } else if (!steps) {
        want = FrameVerdict::out_of_sequence;
        ++s.expect.out_of_sequence;
        s.synced = false;
      } else {
        want = delta > 1 ? FrameVerdict::accepted_lost : FrameVerdict::accepted;
        ++s.expect.accepted;
        s.expect.lost += delta - 1U;
        s.synced = true;
        s.has_data = true;
        s.last_accepted_ms = now;
        std::memcpy(s.stored, decoded, kFrameLen);
        s.stored_valid = true;
      }
      if (r.verdict != want) std::abort();
      s.has_good = true;
      s.last_good = c;
    }
    if (!same_counters(rx.monitor(k).counters(), s.expect)) std::abort();
    // What is handed out: only fresh, and only what an accepted frame carried.
    for (int j = 0; j < kMessageCount; ++j) {
      std::uint8_t got[kFrameLen];
      const auto kj = static_cast<MessageKind>(j);
      const bool out = stored_bytes(rx, kj, now, got);
      const bool fresh = sh[j].has_data && now - sh[j].last_accepted_ms <= rx.monitor(kj).timeout_ms();
      if (out != fresh) std::abort();
      if (out && (!sh[j].stored_valid || std::memcmp(got, sh[j].stored, kFrameLen) != 0)) std::abort();
    }
  }
  return 0;
}
