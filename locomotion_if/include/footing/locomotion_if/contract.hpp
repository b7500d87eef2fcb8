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

enum class MessageKind : uint8_t { terrain_zones = 0, terrain_change = 1, perception_status = 2 };
inline constexpr uint8_t kMessageCount = 3;

// Default base identifier; a deployment may move the block (base + 0..2 must fit 11 bits).
inline constexpr uint16_t kDefaultBaseId = 0x120;
inline constexpr uint16_t kMaxStandardId = 0x7FF;
inline constexpr uint8_t kFrameLen = 8;

struct MessageInfo {
  const char* name;      // DBC message name
  uint8_t id_offset;     // CAN id = base id + id_offset
  uint16_t data_id;      // E2E data id, mixed into the CRC, never sent
  uint16_t cycle_ms;     // sender's period
  uint16_t timeout_ms;   // receiver's default freshness limit (2.5 cycles: one loss tolerated)
};

inline constexpr MessageInfo kMessages[kMessageCount] = {
    {"TerrainZones", 0, 0x1F01, 100, 250},
    {"TerrainChange", 1, 0x1F02, 100, 250},
    {"PerceptionStatus", 2, 0x1F03, 100, 250},
};

constexpr const MessageInfo& info(MessageKind k) noexcept { return kMessages[static_cast<uint8_t>(k)]; }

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
inline constexpr uint16_t kNoChange_mm = 4095;        // raw 4095: no change within range
inline constexpr uint16_t kMaxChangeDistance_mm = 4094;
inline constexpr uint16_t kMaxChangeSigma_mm = 510;   // 2 mm per bit, 8 bits
inline constexpr uint8_t kChangeSigmaStep_mm = 2;

struct TerrainChange {
  uint16_t distance_mm = kNoChange_mm;  // 0..4094 mm ahead of the front hips, or kNoChange_mm
  uint16_t distance_sigma_mm = 0;       // 1-sigma uncertainty of distance_mm, 0..510, even
  TerrainClass current_class = TerrainClass::unknown;  // before the change
  uint8_t current_confidence_pct = 0;
  TerrainClass next_class = TerrainClass::unknown;     // beyond the change
  uint8_t next_confidence_pct = 0;
};

// ---- PerceptionStatus (base + 2): the heartbeat, every 100 ms ---------------------------
inline constexpr uint16_t kMaxLatency_ms = 1023;     // saturates: 1023 means ">= 1023 ms"
inline constexpr uint16_t kDroppedTotalModulo = 4096;  // totals wrap mod 4096

struct PerceptionStatus {
  PerceptionState state = PerceptionState::starting;
  Health laser = Health::absent;
  Health tilt = Health::absent;
  Health camera = Health::absent;
  Health can = Health::absent;
  uint16_t processing_latency_ms = 0;       // sensor stamp to frame queued, 0..1023 (saturated)
  uint16_t dropped_laser_scans_total = 0;   // since start, mod 4096
  uint16_t dropped_camera_frames_total = 0; // since start, mod 4096
};

// Short lower-case names, the same strings as the DBC value tables.
const char* to_string(TerrainClass c) noexcept;
const char* to_string(PerceptionState s) noexcept;
const char* to_string(Health h) noexcept;

}  // namespace footing::loco
