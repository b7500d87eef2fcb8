// The frame every binary file of Footing's own shares (intensity model FTIM, obstacle
// model FTOB, object forest FTRF): a 16-byte header of 4 magic bytes, the format version,
// the payload's size and its CRC-32 (little-endian, le_bytes.hpp), then the payload. One
// implementation, so every file refuses a short, foreign, newer, cut, padded or corrupted
// file with the same checks and the same messages (docs/file-formats.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/detailed_error.hpp"

namespace footing {

struct FileFrame {
  std::array<std::uint8_t, 4> magic{};
  std::uint32_t version = 0;  // the one this build writes and reads
  std::string_view what;      // for messages: "an intensity model"
};

inline constexpr std::size_t kFileFrameHeaderBytes = 16;

// The header, then the payload.
[[nodiscard]] std::vector<std::uint8_t> frame_file(const FileFrame& frame, std::span<const std::uint8_t> payload);

// The payload of a framed file (a view into bytes), or why it is refused: truncated (shorter
// than the header, or than the payload the header promises), parse_error (another magic:
// "not an intensity model (magic is not FTIM)"; bytes after the payload), version_mismatch,
// checksum_mismatch ("crc mismatch: stored 0x..., computed 0x...").
[[nodiscard]] Detailed<std::span<const std::uint8_t>> unframe_file(const FileFrame& frame,
                                                                   std::span<const std::uint8_t> bytes);

// "0x" and 8 lower-case hex digits.
[[nodiscard]] std::string hex32(std::uint32_t v);

}  // namespace footing
