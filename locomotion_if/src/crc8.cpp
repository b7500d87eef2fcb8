#include "footing/locomotion_if/crc8.hpp"

namespace footing::loco {
namespace {

// Table built at compile time so the MCU keeps it in flash.
struct Crc8Table {
  uint8_t v[256];
};

constexpr Crc8Table make_table() {
  Crc8Table t{};
  for (int i = 0; i < 256; ++i) {
    auto c = static_cast<unsigned>(i);
    for (int b = 0; b < 8; ++b) {
      c = (c & 0x80U) != 0U ? (c << 1U) ^ 0x1DU : (c << 1U);
    }
    t.v[i] = static_cast<uint8_t>(c & 0xFFU);
  }
  return t;
}

constexpr Crc8Table kTable = make_table();

}  // namespace

uint8_t crc8_j1850_update(uint8_t crc, const uint8_t* data, size_t len) noexcept {
  for (size_t i = 0; i < len; ++i) crc = kTable.v[crc ^ data[i]];
  return crc;
}

uint8_t crc8_j1850(const uint8_t* data, size_t len) noexcept {
  return static_cast<uint8_t>(crc8_j1850_update(0xFF, data, len) ^ 0xFFU);
}

}  // namespace footing::loco
