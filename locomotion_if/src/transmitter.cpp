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
  out.id = id(k);
  out.len = kFrameLen;
  for (unsigned i = 0; i < kFrameLen; ++i) out.data[i] = data[i];
  counter = static_cast<uint8_t>((counter + 1U) & 0x0FU);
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
