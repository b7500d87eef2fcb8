// The terrain CAN contract between Footing (perception) and the gait selector on the
// locomotion controller. locomotion_if/footing.dbc is the source of truth; this header
// mirrors it (tests/locomotion_if/dbc_crosscheck.py keeps the two from drifting apart),
// and docs/can-contract.md explains it.
//
// Classic CAN, 8-byte frames, 11-bit identifiers = base id + offset. Every frame is
// protected in the manner of AUTOSAR E2E profile 11: byte 0 is a CRC-8 SAE J1850 over the
// message's 16-bit data id (low byte, then high byte) followed by bytes 1..7; bits 8..11
// are a 4-bit alive counter that the sender increments (mod 16) with every frame.
//
// Freestanding: plain data and constants only.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace footing::loco {

// Wire values, identical to footing::TerrainClass and to the DBC value table.
enum class TerrainClass : uint8_t { unknown = 0, grass = 1, sand = 2, concrete = 3, metal = 4 };
inline constexpr uint8_t kTerrainClassCount = 5;

// Perception state in the heartbeat (DBC value table PerceptionState).
enum class PerceptionState : uint8_t { starting = 0, ok = 1, degraded = 2, fault = 3 };

// Health of one sensor or link (DBC value table Health).
enum class Health : uint8_t { ok = 0, degraded = 1, fault = 2, absent = 3 };

// footing-terrain-1 sent the first three; footing-terrain-2 added the shape messages
// (new ids after them, so a terrain-1 receiver ignores them as not its own).
enum class MessageKind : uint8_t {
  terrain_zones = 0,
  terrain_change = 1,
  perception_status = 2,
  terrain_shape_near = 3,
  terrain_shape_mid = 4,
  terrain_shape_far = 5,
  terrain_hazard = 6,
};
inline constexpr uint8_t kMessageCount = 7;
inline constexpr uint8_t kTerrain1MessageCount = 3;  // the messages a terrain-1 sender sends

// Default base identifier; a deployment may move the block (base + 0..6 must fit 11 bits).
inline constexpr uint16_t kDefaultBaseId = 0x120;
inline constexpr uint16_t kMaxStandardId = 0x7FF;
inline constexpr uint8_t kFrameLen = 8;

struct MessageInfo {
  const char* name;     // DBC message name
  uint8_t id_offset;    // CAN id = base id + id_offset
  uint16_t data_id;     // E2E data id, mixed into the CRC, never sent
  uint16_t cycle_ms;    // sender's period
  uint16_t timeout_ms;  // receiver's default freshness limit (2.5 cycles: one loss tolerated)
};

inline constexpr MessageInfo kMessages[kMessageCount] = {
    {"TerrainZones", 0, 0x1F01, 100, 250},     {"TerrainChange", 1, 0x1F02, 100, 250},
    {"PerceptionStatus", 2, 0x1F03, 100, 250}, {"TerrainShapeNear", 3, 0x1F04, 100, 250},
    {"TerrainShapeMid", 4, 0x1F05, 100, 250},  {"TerrainShapeFar", 5, 0x1F06, 100, 250},
    {"TerrainHazard", 6, 0x1F07, 100, 250},
};

constexpr const MessageInfo& info(MessageKind k) noexcept {
  return kMessages[static_cast<uint8_t>(k)];
}

// ---- TerrainZones (base + 0) ----------------------------------------------------------
// A strip centred on the body axis, split left/right of the axis and into three distance
// bands along the walking direction, measured from the line through the front hips.
enum class Band : uint8_t { near = 0, mid = 1, far = 2 };
enum class Side : uint8_t { left = 0, right = 1 };
inline constexpr uint8_t kBandCount = 3;
inline constexpr uint8_t kSideCount = 2;
// Band b covers [kBandEdges_mm[b], kBandEdges_mm[b + 1]) ahead of the front hips.
inline constexpr uint16_t kBandEdges_mm[kBandCount + 1] = {0, 300, 600, 1000};

// Confidence resolution on the wire: 5 % per bit, 0..100 %.
inline constexpr uint8_t kConfidenceStep_pct = 5;
inline constexpr uint8_t kConfidenceMax_pct = 100;

struct ZoneLabel {
  TerrainClass terrain_class = TerrainClass::unknown;
  uint8_t confidence_pct = 0;  // 0..100; the encoder rounds to the nearest 5 %
};

struct TerrainZones {
  ZoneLabel zone[kBandCount][kSideCount];  // [Band][Side]
  constexpr const ZoneLabel& at(Band b, Side s) const noexcept {
    return zone[static_cast<uint8_t>(b)][static_cast<uint8_t>(s)];
  }
  constexpr ZoneLabel& at(Band b, Side s) noexcept {
    return zone[static_cast<uint8_t>(b)][static_cast<uint8_t>(s)];
  }
};

// ---- TerrainChange (base + 1) ---------------------------------------------------------
// The next change of terrain class along the walking direction.
inline constexpr uint16_t kNoChange_mm = 4095;  // raw 4095: no change within range
inline constexpr uint16_t kMaxChangeDistance_mm = 4094;
inline constexpr uint16_t kMaxChangeSigma_mm = 510;  // 2 mm per bit, 8 bits
inline constexpr uint8_t kChangeSigmaStep_mm = 2;

struct TerrainChange {
  uint16_t distance_mm = kNoChange_mm;                 // 0..4094 mm ahead of the front hips, or kNoChange_mm
  uint16_t distance_sigma_mm = 0;                      // 1-sigma uncertainty of distance_mm, 0..510, even
  TerrainClass current_class = TerrainClass::unknown;  // before the change
  uint8_t current_confidence_pct = 0;
  TerrainClass next_class = TerrainClass::unknown;  // beyond the change
  uint8_t next_confidence_pct = 0;
};

// ---- PerceptionStatus (base + 2): the heartbeat, every 100 ms ---------------------------
inline constexpr uint16_t kMaxLatency_ms = 1023;       // saturates: 1023 means ">= 1023 ms"
inline constexpr uint16_t kDroppedTotalModulo = 4096;  // totals wrap mod 4096

struct PerceptionStatus {
  PerceptionState state = PerceptionState::starting;
  Health laser = Health::absent;
  Health tilt = Health::absent;
  Health camera = Health::absent;
  Health can = Health::absent;
  uint16_t processing_latency_ms = 0;        // sensor stamp to frame queued, 0..1023 (saturated)
  uint16_t dropped_laser_scans_total = 0;    // since start, mod 4096
  uint16_t dropped_camera_frames_total = 0;  // since start, mod 4096
};

// ---- TerrainShapeNear/Mid/Far (base + 3..5): shape of the two zones of one band ------
// Negotiability of a zone for this robot (DBC value table Negotiability; the same values
// as the terrain map's negotiability layer). unknown is "no evidence", never free.
enum class Negotiability : uint8_t { unknown = 0, free = 1, rough = 2, obstacle = 3, gap = 4 };
inline constexpr uint8_t kNegotiabilityCount = 5;

// Step heights: 5 mm per bit, 7 bits: 0..630 mm, raw 127 = unknown. Larger steps
// saturate at 630 mm (far above anything a small legged robot climbs).
inline constexpr uint16_t kStepUnknown_mm = 0xFFFF;  // struct value for "not known"
inline constexpr uint16_t kMaxStep_mm = 630;
inline constexpr uint8_t kStepStep_mm = 5;
// Slope: 1 degree per bit, 6 bits: 0..62 degrees, raw 63 = unknown; steeper saturates.
inline constexpr uint8_t kSlopeUnknown_deg = 0xFF;  // struct value for "not known"
inline constexpr uint8_t kMaxSlope_deg = 62;

struct ZoneShape {
  Negotiability negotiability = Negotiability::unknown;
  uint16_t step_up_mm = kStepUnknown_mm;    // largest rise within the zone, or kStepUnknown_mm
  uint16_t step_down_mm = kStepUnknown_mm;  // largest drop within the zone (a magnitude), or unknown
  uint8_t slope_deg = kSlopeUnknown_deg;    // ground inclination, 0..62, or kSlopeUnknown_deg
};

// One band (near, mid or far: the bands of TerrainZones), its left and right zone.
// The band selects the message: near -> TerrainShapeNear, and so on.
struct TerrainShape {
  Band band = Band::near;
  ZoneShape zone[kSideCount];  // [Side]
  constexpr const ZoneShape& at(Side s) const noexcept { return zone[static_cast<uint8_t>(s)]; }
  constexpr ZoneShape& at(Side s) noexcept { return zone[static_cast<uint8_t>(s)]; }
};

constexpr MessageKind shape_kind(Band b) noexcept {
  return static_cast<MessageKind>(static_cast<uint8_t>(MessageKind::terrain_shape_near) +
                                  static_cast<uint8_t>(b));
}

// ---- TerrainHazard (base + 6): the nearest obstacle or gap ahead ----------------------
enum class HazardKind : uint8_t { unknown = 0, none = 1, obstacle = 2, gap = 3 };
inline constexpr uint8_t kHazardKindCount = 4;
// Distances: 10 mm per bit, 10 bits. hazard distance 0..10220 mm, raw 1023 = not
// applicable (kind unknown or none); search range 0..10230 mm (raw 1023 = 10.23 m or more).
inline constexpr uint16_t kHazardNoDistance_mm = 10230;
inline constexpr uint16_t kMaxHazardDistance_mm = 10220;
inline constexpr uint16_t kMaxSearchRange_mm = 10230;
inline constexpr uint8_t kHazardDistanceStep_mm = 10;

struct TerrainHazard {
  HazardKind kind = HazardKind::unknown;        // unknown: not evaluated; none: none within search_range_mm
  uint16_t distance_mm = kHazardNoDistance_mm;  // ahead of the front hips (obstacle / gap only)
  uint16_t search_range_mm = 0;                 // how far ahead the map was known and searched
  uint16_t height_mm = kStepUnknown_mm;         // obstacle height / gap depth, 0..630, or unknown
};

// Short lower-case names, the same strings as the DBC value tables.
const char* to_string(TerrainClass c) noexcept;
const char* to_string(Negotiability n) noexcept;
const char* to_string(HazardKind k) noexcept;
const char* to_string(PerceptionState s) noexcept;
const char* to_string(Health h) noexcept;

}  // namespace footing::loco
