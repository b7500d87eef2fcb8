// A minimal MCAP reader for the byte-layout tests: walks records (opcode, u64 length,
// content) and reads little-endian fields. Independent of the writer's code on purpose.
#pragma once

#include <boost/crc.hpp>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace footing::foxglove::test {

struct RawRecord {
  std::uint8_t op = 0;
  std::size_t offset = 0;  // of the opcode
  std::span<const std::byte> content;
};

inline std::uint64_t le(std::span<const std::byte> b, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= std::to_integer<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
inline std::string str(std::span<const std::byte> b, std::size_t at) {  // u32 length + bytes
  const auto n = static_cast<std::size_t>(le(b, at, 4));
  return {reinterpret_cast<const char*>(b.data() + at + 4), n};
}
inline std::uint32_t crc32(std::span<const std::byte> b) {
  boost::crc_32_type c;
  c.process_bytes(b.data(), b.size());
  return c.checksum();
}

// Records from `from` until `to` (or the end); stops at a record that does not fit.
inline std::vector<RawRecord> records(std::span<const std::byte> b, std::size_t from, std::size_t to) {
  std::vector<RawRecord> out;
  std::size_t p = from;
  while (p + 9 <= to) {
    const auto len = static_cast<std::size_t>(le(b, p + 1, 8));
    if (p + 9 + len > to) break;
    out.push_back({std::to_integer<std::uint8_t>(b[p]), p, b.subspan(p + 9, len)});
    p += 9 + len;
  }
  return out;
}

}  // namespace footing::foxglove::test
