#include "footing/locomotion_if/codec.hpp"

#include "footing/locomotion_if/crc8.hpp"

namespace footing::loco {
namespace {

// Start bits, one place, matching footing.dbc.
constexpr unsigned kCrcBit = 0, kCounterBit = 8, kCounterLen = 4;
// TerrainZones: zone i = band * 2 + side at byte 2 + i: class 3 bits, confidence 5 bits.
constexpr unsigned kZoneBit0 = 16, kZoneStride = 8, kClassLen = 3, kConfLen = 5;
// TerrainChange
constexpr unsigned kDistBit = 12, kDistLen = 12, kSigmaBit = 24, kSigmaLen = 8;
constexpr unsigned kCurClassBit = 32, kCurConfBit = 35, kNextClassBit = 40, kNextConfBit = 43;
// PerceptionStatus
constexpr unsigned kStateBit = 12, kStateLen = 3, kHealthBit = 16, kHealthLen = 2;
constexpr unsigned kLatencyBit = 24, kLatencyLen = 10, kScansBit = 34, kFramesBit = 46, kTotalLen = 12;

// TerrainShape*: negotiability left 12..14, right 15..17; then per side (left at 18,
// right at 38) step up 7 bits, step down 7 bits, slope 6 bits. 58..63 reserved.
constexpr unsigned kNegBit = 12, kNegLen = 3, kSideShapeBit0 = 18, kSideShapeStride = 20;
constexpr unsigned kStepLen = 7, kSlopeLen = 6;
constexpr uint32_t kStepRawUnknown = 127, kSlopeRawUnknown = 63;
// TerrainHazard: kind 12..14, distance 16..25, search range 26..35, height 36..42.
constexpr unsigned kHazKindBit = 12, kHazKindLen = 3, kHazDistBit = 16, kHazRangeBit = 26, kHazDistLen = 10;
constexpr unsigned kHazHeightBit = 36;
constexpr uint32_t kHazDistRawNone = 1023;

constexpr uint8_t kConfRawMax = kConfidenceMax_pct / kConfidenceStep_pct;  // 20

bool class_ok(TerrainClass c) noexcept {
  return static_cast<uint8_t>(c) < kTerrainClassCount;
}

bool conf_to_raw(uint8_t pct, uint32_t& raw) noexcept {
  if (pct > kConfidenceMax_pct) return false;
  raw = (pct + kConfidenceStep_pct / 2U) / kConfidenceStep_pct;
  return true;
}

bool class_from_raw(uint32_t raw, TerrainClass& c) noexcept {
  if (raw >= kTerrainClassCount) return false;
  c = static_cast<TerrainClass>(raw);
  return true;
}

bool conf_from_raw(uint32_t raw, uint8_t& pct) noexcept {
  if (raw > kConfRawMax) return false;
  pct = static_cast<uint8_t>(raw * kConfidenceStep_pct);
  return true;
}

void clear(uint8_t* out) noexcept {
  for (unsigned i = 0; i < kFrameLen; ++i) out[i] = 0;
}

void seal(MessageKind k, uint8_t counter, uint8_t* frame) noexcept {
  put_bits_le(frame, kCounterBit, kCounterLen, counter & 0x0FU);
  frame[0] = e2e_crc(info(k).data_id, frame);
}

void copy(const uint8_t* from, uint8_t* to) noexcept {
  for (unsigned i = 0; i < kFrameLen; ++i) to[i] = from[i];
}

DecodeStatus check(MessageKind k, const uint8_t* data, size_t len) noexcept {
  if (data == nullptr || len != kFrameLen) return DecodeStatus::wrong_length;
  if (data[kCrcBit / 8] != e2e_crc(info(k).data_id, data)) return DecodeStatus::bad_crc;
  return DecodeStatus::ok;
}

// Saturating quantisers: value in, raw out, `sat` counts a clipped value.
uint32_t step_to_raw(uint16_t mm, uint8_t& sat) noexcept {
  if (mm == kStepUnknown_mm) return kStepRawUnknown;
  if (mm > kMaxStep_mm) {
    ++sat;
    return kMaxStep_mm / kStepStep_mm;
  }
  return (mm + kStepStep_mm / 2U) / kStepStep_mm;  // at most (630 + 2) / 5 = 126
}

uint16_t step_from_raw(uint32_t raw) noexcept {
  return raw == kStepRawUnknown ? kStepUnknown_mm : static_cast<uint16_t>(raw * kStepStep_mm);
}

uint32_t slope_to_raw(uint8_t deg, uint8_t& sat) noexcept {
  if (deg == kSlopeUnknown_deg) return kSlopeRawUnknown;
  if (deg > kMaxSlope_deg) {
    ++sat;
    return kMaxSlope_deg;
  }
  return deg;
}

uint8_t slope_from_raw(uint32_t raw) noexcept {
  return raw == kSlopeRawUnknown ? kSlopeUnknown_deg : static_cast<uint8_t>(raw);
}

uint32_t distance_to_raw(uint16_t mm, uint16_t max_mm, uint8_t& sat) noexcept {
  if (mm > max_mm) {
    ++sat;
    mm = max_mm;
  }
  return (mm + kHazardDistanceStep_mm / 2U) / kHazardDistanceStep_mm;  // max_mm is a multiple of 10
}

bool band_ok(Band b) noexcept {
  return static_cast<uint8_t>(b) < kBandCount;
}

}  // namespace

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::wrong_length: return "wrong_length";
    case DecodeStatus::bad_crc: return "bad_crc";
    case DecodeStatus::invalid_value: return "invalid_value";
  }
  return "?";
}

uint32_t get_bits_le(const uint8_t* data, unsigned start_bit, unsigned len) noexcept {
  uint32_t v = 0;
  for (unsigned i = 0; i < len; ++i) {
    const unsigned bit = start_bit + i;
    if (((data[bit / 8U] >> (bit % 8U)) & 1U) != 0U) v |= (uint32_t{1} << i);
  }
  return v;
}

void put_bits_le(uint8_t* data, unsigned start_bit, unsigned len, uint32_t value) noexcept {
  for (unsigned i = 0; i < len; ++i) {
    const unsigned bit = start_bit + i;
    const auto mask = static_cast<uint8_t>(1U << (bit % 8U));
    if (((value >> i) & 1U) != 0U) {
      data[bit / 8U] = static_cast<uint8_t>(data[bit / 8U] | mask);
    } else {
      data[bit / 8U] = static_cast<uint8_t>(data[bit / 8U] & static_cast<uint8_t>(~mask));
    }
  }
}

uint8_t e2e_crc(uint16_t data_id, const uint8_t* frame) noexcept {
  const uint8_t id[2] = {static_cast<uint8_t>(data_id & 0xFFU), static_cast<uint8_t>(data_id >> 8U)};
  uint8_t crc = crc8_j1850_update(0xFF, id, 2);
  crc = crc8_j1850_update(crc, frame + 1, kFrameLen - 1U);
  return static_cast<uint8_t>(crc ^ 0xFFU);
}

// ---- TerrainZones ----
bool encode(const TerrainZones& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept {
  uint8_t f[kFrameLen];
  clear(f);
  for (unsigned b = 0; b < kBandCount; ++b) {
    for (unsigned s = 0; s < kSideCount; ++s) {
      const ZoneLabel& z = msg.zone[b][s];
      uint32_t conf = 0;
      if (!class_ok(z.terrain_class) || !conf_to_raw(z.confidence_pct, conf)) return false;
      const unsigned bit = kZoneBit0 + kZoneStride * (b * kSideCount + s);
      put_bits_le(f, bit, kClassLen, static_cast<uint8_t>(z.terrain_class));
      put_bits_le(f, bit + kClassLen, kConfLen, conf);
    }
  }
  seal(MessageKind::terrain_zones, counter, f);
  copy(f, out);
  return true;
}

DecodeStatus decode(const uint8_t* data, size_t len, TerrainZones& out) noexcept {
  const DecodeStatus st = check(MessageKind::terrain_zones, data, len);
  if (st != DecodeStatus::ok) return st;
  TerrainZones m;
  for (unsigned b = 0; b < kBandCount; ++b) {
    for (unsigned s = 0; s < kSideCount; ++s) {
      const unsigned bit = kZoneBit0 + kZoneStride * (b * kSideCount + s);
      ZoneLabel& z = m.zone[b][s];
      if (!class_from_raw(get_bits_le(data, bit, kClassLen), z.terrain_class) ||
          !conf_from_raw(get_bits_le(data, bit + kClassLen, kConfLen), z.confidence_pct)) {
        return DecodeStatus::invalid_value;
      }
    }
  }
  out = m;
  return DecodeStatus::ok;
}

// ---- TerrainChange ----
bool encode(const TerrainChange& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept {
  uint32_t cur_conf = 0, next_conf = 0;
  if (msg.distance_mm > kMaxChangeDistance_mm && msg.distance_mm != kNoChange_mm) return false;
  if (msg.distance_sigma_mm > kMaxChangeSigma_mm) return false;
  if (!class_ok(msg.current_class) || !class_ok(msg.next_class)) return false;
  if (!conf_to_raw(msg.current_confidence_pct, cur_conf) ||
      !conf_to_raw(msg.next_confidence_pct, next_conf)) {
    return false;
  }
  uint8_t f[kFrameLen];
  clear(f);
  put_bits_le(f, kDistBit, kDistLen, msg.distance_mm);
  put_bits_le(f, kSigmaBit, kSigmaLen, (msg.distance_sigma_mm + 1U) / kChangeSigmaStep_mm);
  put_bits_le(f, kCurClassBit, kClassLen, static_cast<uint8_t>(msg.current_class));
  put_bits_le(f, kCurConfBit, kConfLen, cur_conf);
  put_bits_le(f, kNextClassBit, kClassLen, static_cast<uint8_t>(msg.next_class));
  put_bits_le(f, kNextConfBit, kConfLen, next_conf);
  seal(MessageKind::terrain_change, counter, f);
  copy(f, out);
  return true;
}

DecodeStatus decode(const uint8_t* data, size_t len, TerrainChange& out) noexcept {
  const DecodeStatus st = check(MessageKind::terrain_change, data, len);
  if (st != DecodeStatus::ok) return st;
  TerrainChange m;
  m.distance_mm = static_cast<uint16_t>(get_bits_le(data, kDistBit, kDistLen));
  m.distance_sigma_mm = static_cast<uint16_t>(get_bits_le(data, kSigmaBit, kSigmaLen) * kChangeSigmaStep_mm);
  if (!class_from_raw(get_bits_le(data, kCurClassBit, kClassLen), m.current_class) ||
      !conf_from_raw(get_bits_le(data, kCurConfBit, kConfLen), m.current_confidence_pct) ||
      !class_from_raw(get_bits_le(data, kNextClassBit, kClassLen), m.next_class) ||
      !conf_from_raw(get_bits_le(data, kNextConfBit, kConfLen), m.next_confidence_pct)) {
    return DecodeStatus::invalid_value;
  }
  out = m;
  return DecodeStatus::ok;
}

// ---- PerceptionStatus ----
bool encode(const PerceptionStatus& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept {
  if (static_cast<uint8_t>(msg.state) > static_cast<uint8_t>(PerceptionState::fault)) return false;
  const Health h[4] = {msg.laser, msg.tilt, msg.camera, msg.can};
  for (const Health x : h) {
    if (static_cast<uint8_t>(x) > static_cast<uint8_t>(Health::absent)) return false;
  }
  uint8_t f[kFrameLen];
  clear(f);
  put_bits_le(f, kStateBit, kStateLen, static_cast<uint8_t>(msg.state));
  for (unsigned i = 0; i < 4; ++i)
    put_bits_le(f, kHealthBit + kHealthLen * i, kHealthLen, static_cast<uint8_t>(h[i]));
  const uint16_t lat =
      msg.processing_latency_ms > kMaxLatency_ms ? kMaxLatency_ms : msg.processing_latency_ms;
  put_bits_le(f, kLatencyBit, kLatencyLen, lat);
  put_bits_le(f, kScansBit, kTotalLen, msg.dropped_laser_scans_total % kDroppedTotalModulo);
  put_bits_le(f, kFramesBit, kTotalLen, msg.dropped_camera_frames_total % kDroppedTotalModulo);
  seal(MessageKind::perception_status, counter, f);
  copy(f, out);
  return true;
}

DecodeStatus decode(const uint8_t* data, size_t len, PerceptionStatus& out) noexcept {
  const DecodeStatus st = check(MessageKind::perception_status, data, len);
  if (st != DecodeStatus::ok) return st;
  const uint32_t state = get_bits_le(data, kStateBit, kStateLen);
  if (state > static_cast<uint8_t>(PerceptionState::fault)) return DecodeStatus::invalid_value;
  PerceptionStatus m;
  m.state = static_cast<PerceptionState>(state);
  Health* h[4] = {&m.laser, &m.tilt, &m.camera, &m.can};
  for (unsigned i = 0; i < 4; ++i)
    *h[i] = static_cast<Health>(get_bits_le(data, kHealthBit + kHealthLen * i, kHealthLen));
  m.processing_latency_ms = static_cast<uint16_t>(get_bits_le(data, kLatencyBit, kLatencyLen));
  m.dropped_laser_scans_total = static_cast<uint16_t>(get_bits_le(data, kScansBit, kTotalLen));
  m.dropped_camera_frames_total = static_cast<uint16_t>(get_bits_le(data, kFramesBit, kTotalLen));
  out = m;
  return DecodeStatus::ok;
}

// ---- TerrainShapeNear / Mid / Far ----
bool encode(const TerrainShape& msg, uint8_t counter, uint8_t out[kFrameLen], uint8_t* saturated) noexcept {
  if (!band_ok(msg.band)) return false;
  for (const ZoneShape& z : msg.zone) {
    if (static_cast<uint8_t>(z.negotiability) >= kNegotiabilityCount) return false;
  }
  uint8_t sat = 0;
  uint8_t f[kFrameLen];
  clear(f);
  for (unsigned s = 0; s < kSideCount; ++s) {
    const ZoneShape& z = msg.zone[s];
    const unsigned bit = kSideShapeBit0 + kSideShapeStride * s;
    put_bits_le(f, kNegBit + kNegLen * s, kNegLen, static_cast<uint8_t>(z.negotiability));
    put_bits_le(f, bit, kStepLen, step_to_raw(z.step_up_mm, sat));
    put_bits_le(f, bit + kStepLen, kStepLen, step_to_raw(z.step_down_mm, sat));
    put_bits_le(f, bit + 2U * kStepLen, kSlopeLen, slope_to_raw(z.slope_deg, sat));
  }
  seal(shape_kind(msg.band), counter, f);
  copy(f, out);
  if (saturated != nullptr) *saturated = sat;
  return true;
}

DecodeStatus decode(const uint8_t* data, size_t len, Band band, TerrainShape& out) noexcept {
  if (!band_ok(band)) return DecodeStatus::invalid_value;
  const DecodeStatus st = check(shape_kind(band), data, len);
  if (st != DecodeStatus::ok) return st;
  TerrainShape m;
  m.band = band;
  for (unsigned s = 0; s < kSideCount; ++s) {
    ZoneShape& z = m.zone[s];
    const uint32_t neg = get_bits_le(data, kNegBit + kNegLen * s, kNegLen);
    if (neg >= kNegotiabilityCount) return DecodeStatus::invalid_value;
    z.negotiability = static_cast<Negotiability>(neg);
    const unsigned bit = kSideShapeBit0 + kSideShapeStride * s;
    z.step_up_mm = step_from_raw(get_bits_le(data, bit, kStepLen));
    z.step_down_mm = step_from_raw(get_bits_le(data, bit + kStepLen, kStepLen));
    z.slope_deg = slope_from_raw(get_bits_le(data, bit + 2U * kStepLen, kSlopeLen));
  }
  out = m;
  return DecodeStatus::ok;
}

// ---- TerrainHazard ----
bool encode(const TerrainHazard& msg, uint8_t counter, uint8_t out[kFrameLen], uint8_t* saturated) noexcept {
  if (static_cast<uint8_t>(msg.kind) >= kHazardKindCount) return false;
  uint8_t sat = 0;
  uint8_t f[kFrameLen];
  clear(f);
  put_bits_le(f, kHazKindBit, kHazKindLen, static_cast<uint8_t>(msg.kind));
  put_bits_le(f, kHazDistBit, kHazDistLen,
              msg.distance_mm == kHazardNoDistance_mm
                  ? kHazDistRawNone
                  : distance_to_raw(msg.distance_mm, kMaxHazardDistance_mm, sat));
  put_bits_le(f, kHazRangeBit, kHazDistLen, distance_to_raw(msg.search_range_mm, kMaxSearchRange_mm, sat));
  put_bits_le(f, kHazHeightBit, kStepLen, step_to_raw(msg.height_mm, sat));
  seal(MessageKind::terrain_hazard, counter, f);
  copy(f, out);
  if (saturated != nullptr) *saturated = sat;
  return true;
}

DecodeStatus decode(const uint8_t* data, size_t len, TerrainHazard& out) noexcept {
  const DecodeStatus st = check(MessageKind::terrain_hazard, data, len);
  if (st != DecodeStatus::ok) return st;
  const uint32_t kind = get_bits_le(data, kHazKindBit, kHazKindLen);
  if (kind >= kHazardKindCount) return DecodeStatus::invalid_value;
  TerrainHazard m;
  m.kind = static_cast<HazardKind>(kind);
  m.distance_mm = static_cast<uint16_t>(get_bits_le(data, kHazDistBit, kHazDistLen) * kHazardDistanceStep_mm);
  m.search_range_mm =
      static_cast<uint16_t>(get_bits_le(data, kHazRangeBit, kHazDistLen) * kHazardDistanceStep_mm);
  m.height_mm = step_from_raw(get_bits_le(data, kHazHeightBit, kStepLen));
  out = m;
  return DecodeStatus::ok;
}

// ---- names ----
const char* to_string(TerrainClass c) noexcept {
  switch (c) {
    case TerrainClass::unknown: return "unknown";
    case TerrainClass::grass: return "grass";
    case TerrainClass::sand: return "sand";
    case TerrainClass::concrete: return "concrete";
    case TerrainClass::metal: return "metal";
  }
  return "invalid";
}

const char* to_string(Negotiability n) noexcept {
  switch (n) {
    case Negotiability::unknown: return "unknown";
    case Negotiability::free: return "free";
    case Negotiability::rough: return "rough";
    case Negotiability::obstacle: return "obstacle";
    case Negotiability::gap: return "gap";
  }
  return "invalid";
}

const char* to_string(HazardKind k) noexcept {
  switch (k) {
    case HazardKind::unknown: return "unknown";
    case HazardKind::none: return "none";
    case HazardKind::obstacle: return "obstacle";
    case HazardKind::gap: return "gap";
  }
  return "invalid";
}

const char* to_string(PerceptionState s) noexcept {
  switch (s) {
    case PerceptionState::starting: return "starting";
    case PerceptionState::ok: return "ok";
    case PerceptionState::degraded: return "degraded";
    case PerceptionState::fault: return "fault";
  }
  return "invalid";
}

const char* to_string(Health h) noexcept {
  switch (h) {
    case Health::ok: return "ok";
    case Health::degraded: return "degraded";
    case Health::fault: return "fault";
    case Health::absent: return "absent";
  }
  return "invalid";
}

}  // namespace footing::loco
