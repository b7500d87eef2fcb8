// SCIP 2.0 character codec: line checksums, the 2/3/4-character value encoding, and the
// meaning of status codes and range error codes. Pure functions, no allocation.
//
// Deliberately free of <expected> and the rest of footing::core: the fuzz target
// compiles these sources with clang++ (whose libstdc++ <expected> is unavailable), so the
// parser layer stands on the standard library alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace footing::hal::hokuyo {

// Every SCIP character that carries data lies in 0x30..0x6F (6 bits + 0x30).
inline constexpr char kScipCharMin = 0x30;
inline constexpr char kScipCharMax = 0x6F;

// The checksum character of a SCIP line: the sum of the payload bytes, low 6 bits, + 0x30.
constexpr char scip_checksum(std::string_view payload) noexcept {
  unsigned sum = 0;
  for (const char c : payload) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3FU) + 0x30U);
}

// Decodes a value of 1..4 SCIP characters (each 6 bits, most significant first).
// nullopt when a character is outside 0x30..0x6F. O(n), no allocation.
constexpr std::optional<std::uint32_t> scip_decode(std::string_view chars) noexcept {
  if (chars.empty() || chars.size() > 4) return std::nullopt;
  std::uint32_t v = 0;
  for (const char c : chars) {
    if (c < kScipCharMin || c > kScipCharMax) return std::nullopt;
    v = (v << 6U) | static_cast<std::uint32_t>(c - kScipCharMin);
  }
  return v;
}

// Parses a fixed-width decimal field ("0044"); nullopt on any non-digit.
constexpr std::optional<std::uint32_t> parse_decimal(std::string_view digits) noexcept {
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  std::uint32_t v = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10U + static_cast<std::uint32_t>(c - '0');
  }
  return v;
}

// What a two-character status means. The driver maps each class to a footing::Error.
enum class ScipStatusClass : std::uint8_t {
  ok,                // "00"
  data_follows,      // "99": a scan block of MD/ME/MS
  already,           // "02" to BM (laser already on) / TM0/TM2: harmless, treated as ok
  parameter_error,   // 01..09 (and other values) for a command with parameters
  denied,            // "10": not allowed in the sensor's current state
  undefined_command, // "0D", "0E": the sensor does not know the command
  abnormal,          // "0L" or hardware trouble 50..97: recover with QT/RS/RB
  resumed,           // "98": streaming resumed after the sensor confirmed normal operation
  other,             // anything else (0A..0K internal/buffer/parameter errors, ...)
};

// Classifies a status for command `cmd` (two letters, e.g. "BM"). Pure.
ScipStatusClass classify_status(std::string_view cmd, std::string_view status) noexcept;

// A short, stable name for a status code ("undefined_command", "denied_in_this_state",
// "abnormal_state", "hardware_trouble", ...), for logs and tool output.
std::string_view status_name(std::string_view status) noexcept;

// SCIP 2.0 reports a range below DMIN as an error code instead of a distance. The names
// follow the SCIP 2.0 documentation of the UTM-30LX; other values keep their number.
std::string_view range_error_name(std::uint32_t code) noexcept;

}  // namespace footing::hal::hokuyo
