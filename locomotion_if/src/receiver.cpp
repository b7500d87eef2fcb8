#include "footing/locomotion_if/receiver.hpp"

namespace footing::loco {

const char* to_string(FrameVerdict v) noexcept {
  switch (v) {
    case FrameVerdict::accepted: return "accepted";
    case FrameVerdict::accepted_lost: return "accepted_after_loss";
    case FrameVerdict::syncing: return "syncing";
    case FrameVerdict::repeated: return "repeated";
    case FrameVerdict::out_of_sequence: return "out_of_sequence";
    case FrameVerdict::wrong_length: return "wrong_length";
    case FrameVerdict::bad_crc: return "bad_crc";
    case FrameVerdict::invalid_value: return "invalid_value";
    case FrameVerdict::not_ours: return "not_ours";
  }
  return "?";
}

// ---- FreshnessMonitor ----

void FreshnessMonitor::poll(uint32_t now_ms) noexcept {
  if (has_data_ && now_ms - last_accepted_ms_ > timeout_ms_) {
    has_data_ = false;
    synced_ = false;  // the sender may have wrapped its counter any number of times
    has_reference_ = false;
    ++counters_.timeouts;
  }
}

bool FreshnessMonitor::usable(uint32_t now_ms) const noexcept {
  return has_data_ && now_ms - last_accepted_ms_ <= timeout_ms_;
}

uint32_t FreshnessMonitor::age_ms(uint32_t now_ms) const noexcept {
  if (!has_data_ && counters_.accepted == 0) return UINT32_MAX;
  return now_ms - last_accepted_ms_;
}

void FreshnessMonitor::on_bad_frame(DecodeStatus why) noexcept {
  switch (why) {
    case DecodeStatus::wrong_length: ++counters_.wrong_length; break;
    case DecodeStatus::bad_crc: ++counters_.bad_crc; break;
    case DecodeStatus::invalid_value: ++counters_.invalid_value; break;
    case DecodeStatus::ok: break;
  }
}

FrameVerdict FreshnessMonitor::on_good_frame(uint8_t counter, uint32_t now_ms) noexcept {
  poll(now_ms);
  counter = static_cast<uint8_t>(counter & 0x0FU);
  const auto delta = static_cast<uint8_t>((counter - last_counter_) & 0x0FU);
  if (has_reference_ && delta == 0U) {
    ++counters_.repeated;  // a repeat of the reference is never a step, synced or not
    return FrameVerdict::repeated;
  }
  const bool steps = has_reference_ && delta <= max_delta_;
  if (!synced_ && !steps) {
    // Without a trusted reference a frame can only start (or restart) the sequence.
    last_counter_ = counter;
    has_reference_ = true;
    ++counters_.syncing;
    return FrameVerdict::syncing;
  }
  if (!steps) {
    ++counters_.out_of_sequence;
    synced_ = false;
    last_counter_ = counter;  // re-synchronise from this frame
    return FrameVerdict::out_of_sequence;
  }
  synced_ = true;
  last_counter_ = counter;
  has_data_ = true;
  last_accepted_ms_ = now_ms;
  ++counters_.accepted;
  if (delta > 1U) {
    counters_.lost += static_cast<uint32_t>(delta - 1U);
    return FrameVerdict::accepted_lost;
  }
  return FrameVerdict::accepted;
}

// ---- TerrainReceiver ----

TerrainReceiver::TerrainReceiver(const ReceiverConfig& config) noexcept
    : base_id_(config.base_id > kMaxStandardId - (kMessageCount - 1) ? kDefaultBaseId : config.base_id),
      base_id_rejected_(config.base_id > kMaxStandardId - (kMessageCount - 1)) {
  for (uint8_t k = 0; k < kMessageCount; ++k) {
    monitors_[k] = FreshnessMonitor(config.timeout_ms[k], config.max_counter_delta);
  }
}

namespace {

FrameVerdict verdict_of(FreshnessMonitor& mon, DecodeStatus st, uint32_t now_ms) noexcept {
  mon.on_bad_frame(st);
  mon.poll(now_ms);
  switch (st) {
    case DecodeStatus::wrong_length: return FrameVerdict::wrong_length;
    case DecodeStatus::bad_crc: return FrameVerdict::bad_crc;
    default: return FrameVerdict::invalid_value;
  }
}

FrameVerdict receive_shape(FreshnessMonitor& mon, Band band, TerrainShape& stored, bool& seen,
                           const uint8_t* data, size_t len, uint32_t now_ms) noexcept {
  TerrainShape m;
  const DecodeStatus st = decode(data, len, band, m);
  if (st != DecodeStatus::ok) return verdict_of(mon, st, now_ms);
  seen = true;
  const FrameVerdict v = mon.on_good_frame(alive_counter(data), now_ms);
  if (is_accepted(v)) stored = m;
  return v;
}

template <typename Msg>
FrameVerdict receive_into(FreshnessMonitor& mon, Msg& stored, const uint8_t* data, size_t len,
                          uint32_t now_ms, bool* seen = nullptr) noexcept {
  Msg m;
  const DecodeStatus st = decode(data, len, m);
  if (st != DecodeStatus::ok) return verdict_of(mon, st, now_ms);
  if (seen != nullptr) *seen = true;
  const FrameVerdict v = mon.on_good_frame(alive_counter(data), now_ms);
  if (is_accepted(v)) stored = m;
  return v;
}

}  // namespace

RxResult TerrainReceiver::on_frame(uint32_t id, bool extended, const uint8_t* data, size_t len,
                                   uint32_t now_ms) noexcept {
  RxResult r;
  if (extended || id < base_id_ || id >= static_cast<uint32_t>(base_id_) + kMessageCount) {
    ++not_ours_;
    return r;
  }
  r.ours = true;
  r.kind = static_cast<MessageKind>(id - base_id_);
  FreshnessMonitor& mon = monitors_[id - base_id_];
  switch (r.kind) {
    case MessageKind::terrain_zones: r.verdict = receive_into(mon, zones_, data, len, now_ms); break;
    case MessageKind::terrain_change: r.verdict = receive_into(mon, change_, data, len, now_ms); break;
    case MessageKind::perception_status: r.verdict = receive_into(mon, status_, data, len, now_ms); break;
    case MessageKind::terrain_shape_near:
    case MessageKind::terrain_shape_mid:
    case MessageKind::terrain_shape_far: {
      const auto b = static_cast<Band>(static_cast<uint8_t>(r.kind) -
                                       static_cast<uint8_t>(MessageKind::terrain_shape_near));
      r.verdict = receive_shape(mon, b, shape_[static_cast<uint8_t>(b)], shape_seen_, data, len, now_ms);
      break;
    }
    case MessageKind::terrain_hazard:
      r.verdict = receive_into(mon, hazard_, data, len, now_ms, &shape_seen_);
      break;
  }
  return r;
}

void TerrainReceiver::poll(uint32_t now_ms) noexcept {
  for (FreshnessMonitor& m : monitors_) m.poll(now_ms);
}

const TerrainZones* TerrainReceiver::zones(uint32_t now_ms) const noexcept {
  return monitor(MessageKind::terrain_zones).usable(now_ms) ? &zones_ : nullptr;
}
const TerrainChange* TerrainReceiver::change(uint32_t now_ms) const noexcept {
  return monitor(MessageKind::terrain_change).usable(now_ms) ? &change_ : nullptr;
}
const PerceptionStatus* TerrainReceiver::status(uint32_t now_ms) const noexcept {
  return monitor(MessageKind::perception_status).usable(now_ms) ? &status_ : nullptr;
}
const TerrainShape* TerrainReceiver::shape(Band band, uint32_t now_ms) const noexcept {
  if (static_cast<uint8_t>(band) >= kBandCount) return nullptr;
  return monitor(shape_kind(band)).usable(now_ms) ? &shape_[static_cast<uint8_t>(band)] : nullptr;
}
const TerrainHazard* TerrainReceiver::hazard(uint32_t now_ms) const noexcept {
  return monitor(MessageKind::terrain_hazard).usable(now_ms) ? &hazard_ : nullptr;
}

uint32_t TerrainReceiver::total_failures() const noexcept {
  uint32_t n = 0;
  for (const FreshnessMonitor& m : monitors_) {
    const ChannelCounters& c = m.counters();
    n += c.lost + c.repeated + c.out_of_sequence + c.wrong_length + c.bad_crc + c.invalid_value + c.timeouts;
  }
  return n;
}

}  // namespace footing::loco
