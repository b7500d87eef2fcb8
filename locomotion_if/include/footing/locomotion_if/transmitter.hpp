// Sending side of the terrain contract (used by the on-board daemon): turns messages into
// protected frames, keeping one alive counter per message. Freestanding, no allocation,
// O(1) per frame; not thread-safe (one owner per bus).
#pragma once

#include <stdint.h>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"

namespace footing::loco {

struct TxFrame {
  uint16_t id = 0;  // 11-bit standard identifier
  uint8_t len = 0;  // always kFrameLen for a made frame
  uint8_t data[kFrameLen] = {};
};

class TerrainTransmitter {
 public:
  // base_id must leave room for kMessageCount ids within 11 bits; otherwise kDefaultBaseId is used
  // and base_id_rejected() is true.
  explicit TerrainTransmitter(uint16_t base_id = kDefaultBaseId) noexcept;

  // Fills `out` and advances that message's counter (mod 16): true. A message with a value
  // outside the contract: false, `out` untouched, counter not advanced, rejected() + 1.
  bool make(const TerrainZones& msg, TxFrame& out) noexcept;
  bool make(const TerrainChange& msg, TxFrame& out) noexcept;
  bool make(const PerceptionStatus& msg, TxFrame& out) noexcept;
  // Shape messages: the band picks TerrainShapeNear/Mid/Far. Saturated values are sent at
  // their limit and counted (saturated()).
  bool make(const TerrainShape& msg, TxFrame& out) noexcept;
  bool make(const TerrainHazard& msg, TxFrame& out) noexcept;

  uint16_t id(MessageKind k) const noexcept { return static_cast<uint16_t>(base_id_ + info(k).id_offset); }
  uint8_t next_counter(MessageKind k) const noexcept { return counters_[static_cast<uint8_t>(k)]; }
  uint32_t rejected() const noexcept { return rejected_; }
  uint32_t saturated() const noexcept { return saturated_; }  // signals sent at a saturation limit
  bool base_id_rejected() const noexcept { return base_id_rejected_; }

 private:
  template <typename Msg>
  bool make_frame(MessageKind k, const Msg& msg, TxFrame& out) noexcept;
  void finish(MessageKind k, const uint8_t* data, TxFrame& out) noexcept;

  uint16_t base_id_;
  bool base_id_rejected_ = false;
  uint8_t counters_[kMessageCount] = {};
  uint32_t rejected_ = 0;
  uint32_t saturated_ = 0;
};

}  // namespace footing::loco
