// The shared frame of Footing's binary files (framed_file.hpp).
#include "footing/core/framed_file.hpp"

#include <algorithm>

#include "footing/core/le_bytes.hpp"

namespace footing {

std::string hex32(std::uint32_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 7; i >= 0; --i) s.push_back(kDigits[(v >> (4 * i)) & 0xFU]);
  return s;
}

std::vector<std::uint8_t> frame_file(const FileFrame& frame, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(kFileFrameHeaderBytes + payload.size());
  le_bytes::Writer h(out);
  for (const std::uint8_t c : frame.magic) h.u8(c);
  h.u32(frame.version);
  h.u32(static_cast<std::uint32_t>(payload.size()));
  h.u32(le_bytes::crc32(payload));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

Detailed<std::span<const std::uint8_t>> unframe_file(const FileFrame& frame, std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kFileFrameHeaderBytes) {
    return fail(Error::truncated, "file is " + std::to_string(bytes.size()) + " bytes, shorter than the 16-byte header");
  }
  if (!std::equal(frame.magic.begin(), frame.magic.end(), bytes.begin())) {
    return fail(Error::parse_error, "not " + std::string(frame.what) + " (magic is not " +
                                        std::string(frame.magic.begin(), frame.magic.end()) + ")");
  }
  le_bytes::Reader h(bytes.subspan(4, kFileFrameHeaderBytes - 4));
  const std::uint32_t version = h.u32();
  const std::uint32_t payload_bytes = h.u32();
  const std::uint32_t stored_crc = h.u32();
  if (version != frame.version) {
    return fail(Error::version_mismatch, "format version " + std::to_string(version) + ", this build reads version " +
                                             std::to_string(frame.version));
  }
  const std::size_t have = bytes.size() - kFileFrameHeaderBytes;
  if (have < payload_bytes) {
    return fail(Error::truncated, "header promises " + std::to_string(payload_bytes) + " payload bytes, file has " +
                                      std::to_string(have));
  }
  if (have > payload_bytes) {
    return fail(Error::parse_error, std::to_string(have - payload_bytes) + " trailing bytes after the payload");
  }
  const auto payload = bytes.subspan(kFileFrameHeaderBytes);
  const std::uint32_t crc = le_bytes::crc32(payload);
  if (crc != stored_crc) {
    return fail(Error::checksum_mismatch, "crc mismatch: stored " + hex32(stored_crc) + ", computed " + hex32(crc));
  }
  return payload;
}

}  // namespace footing
