#include "footing/locomotion_if/transmitter.hpp"

namespace footing::loco {

TerrainTransmitter::TerrainTransmitter(uint16_t base_id) noexcept : base_id_(base_id) {
  if (base_id > kMaxStandardId - (kMessageCount - 1)) {
    base_id_ = kDefaultBaseId;
    base_id_rejected_ = true;
  }
}

template <typename Msg>
bool TerrainTransmitter::make_frame(MessageKind k, const Msg& msg, TxFrame& out) noexcept {
  uint8_t& counter = counters_[static_cast<uint8_t>(k)];
  uint8_t data[kFrameLen];
  if (!encode(msg, counter, data)) {
    ++rejected_;
    return false;
  }
  finish(k, data, out);
  return true;
}

void TerrainTransmitter::finish(MessageKind k, const uint8_t* data, TxFrame& out) noexcept {
  uint8_t& counter = counters_[static_cast<uint8_t>(k)];
  out.id = id(k);
  out.len = kFrameLen;
  for (unsigned i = 0; i < kFrameLen; ++i) out.data[i] = data[i];
  counter = static_cast<uint8_t>((counter + 1U) & 0x0FU);
}

bool TerrainTransmitter::make(const TerrainShape& msg, TxFrame& out) noexcept {
  if (static_cast<uint8_t>(msg.band) >= kBandCount) {
    ++rejected_;
    return false;
  }
  const MessageKind k = shape_kind(msg.band);
  uint8_t data[kFrameLen];
  uint8_t sat = 0;
  if (!encode(msg, counters_[static_cast<uint8_t>(k)], data, &sat)) {
    ++rejected_;
    return false;
  }
  saturated_ += sat;
  finish(k, data, out);
  return true;
}

bool TerrainTransmitter::make(const TerrainHazard& msg, TxFrame& out) noexcept {
  uint8_t data[kFrameLen];
  uint8_t sat = 0;
  if (!encode(msg, counters_[static_cast<uint8_t>(MessageKind::terrain_hazard)], data, &sat)) {
    ++rejected_;
    return false;
  }
  saturated_ += sat;
  finish(MessageKind::terrain_hazard, data, out);
  return true;
}

bool TerrainTransmitter::make(const TerrainZones& msg, TxFrame& out) noexcept {
  return make_frame(MessageKind::terrain_zones, msg, out);
}
bool TerrainTransmitter::make(const TerrainChange& msg, TxFrame& out) noexcept {
  return make_frame(MessageKind::terrain_change, msg, out);
}
bool TerrainTransmitter::make(const PerceptionStatus& msg, TxFrame& out) noexcept {
  return make_frame(MessageKind::perception_status, msg, out);
}

}  // namespace footing::loco
