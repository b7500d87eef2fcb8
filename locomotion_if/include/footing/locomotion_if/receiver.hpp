// Receiving side of the terrain contract: a freshness monitor per message (CRC, alive
// counter step, age) and a receiver that routes frames by id and keeps the last message
// that passed every check.
//
// A message is "usable" only when its last frame passed length, CRC, value and counter
// checks AND it is not older than its timeout at the `now_ms` the caller asks about. A
// frame that fails any check is never stored, so it can never be acted on. Every failure
// kind increments its own counter.
//
// Counter rules (AUTOSAR E2E profile 11 style, delta = (counter - last) mod 16):
//   delta 1                 -> accepted
//   delta 2..max_delta      -> accepted, (delta - 1) frames counted as lost
//   delta 0                 -> repeated: dropped, counted
//   delta > max_delta       -> out of sequence (includes older frames): dropped, counted,
//                              and the channel must re-synchronise
// Synchronisation: after start, after an out-of-sequence frame and after a timeout the
// channel has no trusted reference; the first good frame only becomes the reference
// (verdict `syncing`, not stored), the next frame that steps correctly from it is accepted.
// So a sender that restarts, or a bus that glitches, costs one frame, never a wrong label.
//
// Time: `now_ms` is a caller-supplied monotonic millisecond count (the receive time of
// the frame, or the time of the query); it may wrap (differences are taken mod 2^32).
// Freestanding, no allocation; every call is O(1); not thread-safe (one owner).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"

namespace footing::loco {

enum class FrameVerdict : uint8_t {
  accepted,         // stored; usable until its timeout
  accepted_lost,    // stored; one or more frames before it were lost (counted)
  syncing,          // good frame taken as counter reference only (not stored)
  repeated,         // same counter as the last frame: dropped
  out_of_sequence,  // counter jumped beyond max_delta or went backwards: dropped
  wrong_length,     // dropped
  bad_crc,          // dropped
  invalid_value,    // dropped
  not_ours,         // id outside our block, extended or remote: ignored (counted once)
};
const char* to_string(FrameVerdict v) noexcept;
constexpr bool is_accepted(FrameVerdict v) noexcept {
  return v == FrameVerdict::accepted || v == FrameVerdict::accepted_lost;
}

struct ChannelCounters {
  uint32_t accepted = 0;
  uint32_t syncing = 0;  // frames spent (re)synchronising
  uint32_t lost = 0;     // frames inferred lost from counter gaps
  uint32_t repeated = 0;
  uint32_t out_of_sequence = 0;
  uint32_t wrong_length = 0;
  uint32_t bad_crc = 0;
  uint32_t invalid_value = 0;
  uint32_t timeouts = 0;  // transitions from usable to stale
};

// One message's E2E state. Does not decode: the caller decodes (CRC and values) first.
class FreshnessMonitor {
 public:
  FreshnessMonitor() noexcept = default;
  FreshnessMonitor(uint16_t timeout_ms, uint8_t max_delta) noexcept
      : timeout_ms_(timeout_ms), max_delta_(max_delta < 1 ? 1 : (max_delta > 14 ? 14 : max_delta)) {}

  // Call for a frame that already passed length/CRC/value checks; returns accepted,
  // accepted_lost, syncing, repeated or out_of_sequence. Expires a stale reference first.
  FrameVerdict on_good_frame(uint8_t counter, uint32_t now_ms) noexcept;
  // Counts a frame that failed decoding (wrong_length, bad_crc or invalid_value).
  void on_bad_frame(DecodeStatus why) noexcept;
  // Counts a timeout once when the last accepted frame has become too old; the
  // channel then needs re-synchronisation. Cheap; call every control cycle.
  void poll(uint32_t now_ms) noexcept;
  // True while the last accepted frame is at most timeout_ms old at now_ms.
  bool usable(uint32_t now_ms) const noexcept;
  // Milliseconds since the last accepted frame (UINT32_MAX if none yet).
  uint32_t age_ms(uint32_t now_ms) const noexcept;

  const ChannelCounters& counters() const noexcept { return counters_; }
  uint16_t timeout_ms() const noexcept { return timeout_ms_; }

 private:
  uint16_t timeout_ms_ = 250;
  uint8_t max_delta_ = 2;
  bool synced_ = false;         // last_counter_ is a trusted reference
  bool has_reference_ = false;  // last_counter_ holds some previous good frame's counter
  bool has_data_ = false;       // an accepted frame exists and has not timed out
  uint8_t last_counter_ = 0;
  uint32_t last_accepted_ms_ = 0;
  ChannelCounters counters_{};
};

struct ReceiverConfig {
  uint16_t base_id = kDefaultBaseId;  // ids base_id + 0..6; above 0x7F9: default used, base_id_rejected()
  uint16_t timeout_ms[kMessageCount] = {
      kMessages[0].timeout_ms, kMessages[1].timeout_ms, kMessages[2].timeout_ms, kMessages[3].timeout_ms,
      kMessages[4].timeout_ms, kMessages[5].timeout_ms, kMessages[6].timeout_ms};
  uint8_t max_counter_delta = 2;  // largest accepted counter step (1 = no loss tolerated), clamped to 1..14
};

struct RxResult {
  bool ours = false;                              // the id is one of our messages
  MessageKind kind = MessageKind::terrain_zones;  // valid when ours
  FrameVerdict verdict = FrameVerdict::not_ours;
};

class TerrainReceiver {
 public:
  explicit TerrainReceiver(const ReceiverConfig& config = ReceiverConfig{}) noexcept;

  // One received frame. `data` holds `len` bytes (len may be anything; only 8 is valid).
  // extended / remote frames are never ours. O(1), no allocation.
  RxResult on_frame(uint32_t id, bool extended, const uint8_t* data, size_t len, uint32_t now_ms) noexcept;
  // Expires stale messages and counts timeouts; call every control cycle.
  void poll(uint32_t now_ms) noexcept;

  // The last accepted message if it is still fresh at now_ms, else nullptr. The pointer
  // stays valid until the next on_frame().
  const TerrainZones* zones(uint32_t now_ms) const noexcept;
  const TerrainChange* change(uint32_t now_ms) const noexcept;
  const PerceptionStatus* status(uint32_t now_ms) const noexcept;
  // Shape of one band (TerrainShapeNear/Mid/Far) and the hazard message, same rules.
  // Stale or never received: nullptr, which the selector reads as "shape unknown".
  const TerrainShape* shape(Band band, uint32_t now_ms) const noexcept;
  const TerrainHazard* hazard(uint32_t now_ms) const noexcept;
  // True once any shape message (TerrainShape* or TerrainHazard) has passed its length,
  // CRC and value checks since construction, counter aside: the sender speaks
  // footing-terrain-2. Stays true (a sender that stops sending shape has not become old).
  bool shape_seen() const noexcept { return shape_seen_; }

  const FreshnessMonitor& monitor(MessageKind k) const noexcept { return monitors_[static_cast<uint8_t>(k)]; }
  uint32_t not_ours() const noexcept { return not_ours_; }
  // Sum over all channels of every failure counter (for a single "faults" figure).
  uint32_t total_failures() const noexcept;
  uint16_t base_id() const noexcept { return base_id_; }
  bool base_id_rejected() const noexcept { return base_id_rejected_; }

 private:
  uint16_t base_id_;
  bool base_id_rejected_;
  FreshnessMonitor monitors_[kMessageCount];
  TerrainZones zones_{};
  TerrainChange change_{};
  PerceptionStatus status_{};
  TerrainShape shape_[kBandCount]{};
  TerrainHazard hazard_{};
  bool shape_seen_ = false;
  uint32_t not_ours_ = 0;
};

}  // namespace footing::loco
