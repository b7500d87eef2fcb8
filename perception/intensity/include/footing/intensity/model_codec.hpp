// Model files: a versioned little-endian binary format with a CRC-32 over the payload
// (reference: docs/file-formats.md, "Intensity model"). Pure: bytes in, bytes out; the
// tools do the file I/O. Not real-time (allocates).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "footing/core/detailed_error.hpp"
#include "footing/intensity/model.hpp"

namespace footing::intensity {

inline constexpr std::uint32_t kModelFormatVersion = 1;

[[nodiscard]] std::vector<std::uint8_t> encode_model(const IntensityModel& model);

// Refuses with a DetailedError whose message says what is wrong with the bytes ("crc
// mismatch: stored 0x..., computed 0x..."; the caller, who knows the file, puts its name in
// front) and whose code is: truncated (file shorter than its header says),
// parse_error (bad magic, trailing bytes, a bad name), version_mismatch (another format
// version), checksum_mismatch (CRC), invalid_argument (non-positive bin width, too many
// materials or bins, an unknown family, and whatever check_model() (model_check.hpp)
// refuses: an implausible grid or fitted bin, a model too thin to classify).
[[nodiscard]] Detailed<IntensityModel> decode_model(std::span<const std::uint8_t> bytes);

}  // namespace footing::intensity
