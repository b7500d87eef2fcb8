#include <catch2/catch.hpp>

#include "footing/locomotion_if/crc8.hpp"

using footing::loco::crc8_j1850;
using footing::loco::crc8_j1850_update;

TEST_CASE("CRC-8 SAE J1850 check values") {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(crc8_j1850(check, sizeof check) == 0x4B);
  // AUTOSAR E2E library specification, CRC-8 SAE J1850 examples.
  const std::uint8_t zeros[] = {0x00, 0x00, 0x00, 0x00};
  CHECK(crc8_j1850(zeros, sizeof zeros) == 0x59);
  const std::uint8_t ff[] = {0xFF, 0xFF, 0xFF, 0xFF};
  CHECK(crc8_j1850(ff, sizeof ff) == 0x74);
  const std::uint8_t a[] = {0xF2, 0x01, 0x83};
  CHECK(crc8_j1850(a, sizeof a) == 0x37);
  const std::uint8_t b[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  CHECK(crc8_j1850(b, sizeof b) == 0xCB);
  CHECK(crc8_j1850(nullptr, 0) == 0x00);
}

TEST_CASE("CRC-8 update continues across chunks") {
  const std::uint8_t data[] = {0x0F, 0xAA, 0x00, 0x55};
  std::uint8_t crc = 0xFF;
  crc = crc8_j1850_update(crc, data, 1);
  crc = crc8_j1850_update(crc, data + 1, 3);
  CHECK(static_cast<std::uint8_t>(crc ^ 0xFF) == crc8_j1850(data, sizeof data));
  CHECK(crc8_j1850(data, sizeof data) == 0x79);
}
