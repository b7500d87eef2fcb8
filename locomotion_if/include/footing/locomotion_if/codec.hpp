// Pure codec for the terrain contract (contract.hpp, footing.dbc): values in, 8 bytes out
// and back. No state, no allocation, no exceptions; every function is O(1).
// Bit layout is Intel (little-endian) order, DBC start bits as in footing.dbc.
//
// The alive counter is not checked here (that is the FreshnessMonitor's job): decode_*
// checks length, CRC and value ranges, in that order, and writes `out` only when it
// returns DecodeStatus::ok (all-or-nothing).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "footing/locomotion_if/contract.hpp"

namespace footing::loco {

enum class DecodeStatus : uint8_t {
  ok,
  wrong_length,   // not exactly 8 bytes
  bad_crc,        // CRC-8 over data id + bytes 1..7 does not match byte 0
  invalid_value,  // CRC good but a signal holds a value the contract does not define
};
const char* to_string(DecodeStatus s) noexcept;

// The E2E CRC of a frame: CRC-8 SAE J1850 over data_id low byte, data_id high byte,
// frame[1..7]. `frame` must hold 8 bytes.
uint8_t e2e_crc(uint16_t data_id, const uint8_t* frame) noexcept;
// The 4-bit alive counter (bits 8..11) of a frame of at least 2 bytes.
constexpr uint8_t alive_counter(const uint8_t* frame) noexcept {
  return static_cast<uint8_t>(frame[1] & 0x0FU);
}

// Encoders: write all 8 bytes of `out` (counter taken mod 16, CRC filled in, reserved bits
// zero) and return true; or return false and leave `out` untouched when a value is outside
// the contract (unknown enum value, confidence > 100 %, distance > 4094 mm and not
// kNoChange_mm, sigma > 510 mm, latency is saturated rather than rejected, dropped totals
// are taken mod 4096). Confidences are rounded to the nearest 5 %, sigma to the nearest
// 2 mm (halves up).
bool encode(const TerrainZones& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept;
bool encode(const TerrainChange& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept;
bool encode(const PerceptionStatus& msg, uint8_t counter, uint8_t out[kFrameLen]) noexcept;

// Shape messages (footing-terrain-2). Unknown values (kStepUnknown_mm, kSlopeUnknown_deg,
// Negotiability::unknown, HazardKind::unknown) have their own wire values and never
// encode as 0. Saturating values (steps and heights above 630 mm, slopes above 62 degrees,
// hazard distances above 10220 mm, search ranges above 10230 mm) are sent at the limit;
// `saturated`, when given, receives how many signals were saturated (0 when none). Steps
// and heights round to the nearest 5 mm, distances to the nearest 10 mm (halves up).
// Refused (false, `out` untouched): an undefined enum value or band.
bool encode(const TerrainShape& msg, uint8_t counter, uint8_t out[kFrameLen],
            uint8_t* saturated = nullptr) noexcept;
bool encode(const TerrainHazard& msg, uint8_t counter, uint8_t out[kFrameLen],
            uint8_t* saturated = nullptr) noexcept;

DecodeStatus decode(const uint8_t* data, size_t len, TerrainZones& out) noexcept;
DecodeStatus decode(const uint8_t* data, size_t len, TerrainChange& out) noexcept;
DecodeStatus decode(const uint8_t* data, size_t len, PerceptionStatus& out) noexcept;
// The band names the message (its data id): a TerrainShapeMid frame decoded as near fails its CRC.
DecodeStatus decode(const uint8_t* data, size_t len, Band band, TerrainShape& out) noexcept;
DecodeStatus decode(const uint8_t* data, size_t len, TerrainHazard& out) noexcept;

// Bit access in Intel order, for the codec and its tests. len 1..32; start + len <= 64.
uint32_t get_bits_le(const uint8_t* data, unsigned start_bit, unsigned len) noexcept;
void put_bits_le(uint8_t* data, unsigned start_bit, unsigned len, uint32_t value) noexcept;

}  // namespace footing::loco
