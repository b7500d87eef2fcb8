// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF, no reflection),
// the CRC of AUTOSAR E2E profiles 1 and 11. Check value: 0x4B for ASCII "123456789".
// Freestanding: no allocation, O(n) with a 256-byte table in read-only memory.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace footing::loco {

// CRC over `len` bytes starting from the standard initial value.
uint8_t crc8_j1850(const uint8_t* data, size_t len) noexcept;

// Continues a CRC: pass the previous call's return value (before final XOR) as `crc`.
// crc8_j1850(d, n) == crc8_j1850_update(0xFF, d, n) ^ 0xFF.
uint8_t crc8_j1850_update(uint8_t crc, const uint8_t* data, size_t len) noexcept;

}  // namespace footing::loco
