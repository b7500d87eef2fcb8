// An incremental SCIP 2.0 reply parser: bytes in, events out. No I/O, no clock, no
// allocation after construction; feed() may be called with any split of the stream
// (byte by byte included) and yields the same events.
//
// A SCIP reply is a block of LF-terminated lines ended by an empty line:
//   echo of the command        "ME0000108001100"
//   status + checksum          "99b"
//   [scan blocks] timestamp    "BI9YM"        (4 chars + checksum)
//   [scan blocks] data lines   <=64 chars + checksum; values may straddle lines
//   [other replies] lines      "DMIN:23;7"    (checksum with or without the ';')
//   empty line
// Every checksummed line is verified. A block with any bad line produces one fault
// event and nothing else; the parser then skips to the block's empty line and goes on.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "footing/core/laser_scan.hpp"

namespace footing::hal::hokuyo {

enum class ScipEvent : std::uint8_t {
  none,   // the bytes consumed completed nothing
  reply,  // a non-scan reply is complete: see reply()
  scan,   // a scan block (MD/ME/MS/GD/GE/GS with data) is complete: see scan()
  fault,  // a block was dropped: see fault()
};

enum class ScipFault : std::uint8_t {
  bad_checksum,  // a line's checksum character did not match
  truncated,     // a line or block shorter than its echo announced
  malformed,     // a character outside the encoding, a line too long, a bad echo
};

struct ScipReplyView {
  std::string_view echo;    // the command as echoed by the sensor
  std::string_view status;  // two characters ("00", "0E", ...)
  // Data lines without checksum; a trailing ';' is removed ("DMIN:23").
  std::span<const std::string_view> lines;
};

// Parameters of a scan command, from its echo.
struct ScipScanCommand {
  char cmd[2] = {0, 0};           // 'M','E' / 'M','D' / 'G','D' / ...
  std::uint16_t start_step = 0;
  std::uint16_t end_step = 0;
  std::uint16_t cluster = 1;      // steps merged into one value (00 in the echo means 1)
  std::uint8_t encoding_chars = 3;  // 2 for MS/GS, 3 otherwise
  bool with_intensity = false;    // ME/GE
  std::uint8_t remaining_scans = 0;  // MD/ME/MS: scans still to come (0 = endless)
  [[nodiscard]] std::uint16_t value_count() const noexcept {
    return static_cast<std::uint16_t>((end_step - start_step) / cluster + 1);
  }
};

struct ScipScanView {
  std::string_view echo;
  std::string_view status;
  ScipScanCommand command;
  std::uint32_t stamp_ms = 0;                // sensor time, 24 bits, wraps
  std::span<const std::uint32_t> range_mm;   // command.value_count() values; < DMIN = error code
  std::span<const std::uint32_t> intensity;  // same length for ME/GE, empty otherwise
};

struct ScipParserCounters {
  std::uint64_t replies = 0;
  std::uint64_t scans = 0;
  std::uint64_t bad_checksums = 0;
  std::uint64_t truncated = 0;
  std::uint64_t malformed = 0;
};

// Parses the echo of a scan command; false when `echo` is not one.
bool parse_scan_command(std::string_view echo, ScipScanCommand& out) noexcept;

class ScipParser {
 public:
  static constexpr std::size_t kMaxLineBytes = 160;  // longest II line is ~60
  static constexpr std::size_t kMaxReplyLines = 24;
  static constexpr std::size_t kReplyTextBytes = 2048;

  // Allocates buffers for scans of up to max_values values (a UTM-30LX scan: kUtm30lxStepCount).
  explicit ScipParser(std::size_t max_values = kUtm30lxStepCount);

  // Consumes bytes up to and including the end of the next event (or all of them).
  // Returns how many bytes were consumed; `event` says what, if anything, completed.
  // Views returned by reply()/scan() stay valid until the next feed() or reset().
  // O(bytes), never allocates, never throws.
  std::size_t feed(std::span<const std::uint8_t> bytes, ScipEvent& event) noexcept;

  // Forgets any partial block (after a reconnect). true when a block was in progress,
  // i.e. the caller lost it.
  bool reset() noexcept;
  [[nodiscard]] bool in_block() const noexcept { return state_ != State::echo || line_len_ != 0; }

  [[nodiscard]] ScipReplyView reply() const noexcept;
  [[nodiscard]] ScipScanView scan() const noexcept;
  [[nodiscard]] ScipFault fault() const noexcept { return fault_; }
  // The echo of the block the last fault belonged to (may be empty or garbage).
  [[nodiscard]] std::string_view fault_echo() const noexcept { return echo(); }
  [[nodiscard]] const ScipParserCounters& counters() const noexcept { return counters_; }

 private:
  enum class State : std::uint8_t { echo, status, lines, stamp, data, end, skip };

  // Handles one complete line (without its LF); may set event.
  void on_line(ScipEvent& event) noexcept;
  void on_empty_line(ScipEvent& event) noexcept;
  void fail(ScipFault f, ScipEvent& event) noexcept;
  bool take_data(std::string_view payload) noexcept;
  [[nodiscard]] std::string_view echo() const noexcept { return {echo_.data(), echo_len_}; }

  State state_ = State::echo;
  std::array<char, kMaxLineBytes> line_{};
  std::size_t line_len_ = 0;
  bool line_overflow_ = false;

  std::array<char, kMaxLineBytes> echo_{};
  std::size_t echo_len_ = 0;
  std::array<char, 2> status_{};

  // Non-scan replies: line texts packed into one buffer.
  std::array<char, kReplyTextBytes> text_{};
  std::size_t text_len_ = 0;
  std::array<std::string_view, kMaxReplyLines> lines_{};
  std::size_t line_count_ = 0;

  // Scan blocks.
  bool scan_capable_ = false;
  ScipScanCommand command_{};
  std::uint32_t stamp_ms_ = 0;
  std::vector<std::uint32_t> range_mm_;
  std::vector<std::uint32_t> intensity_;
  std::size_t chars_expected_ = 0;  // data characters the echo announces
  std::size_t chars_seen_ = 0;
  std::uint32_t carry_ = 0;         // the value being assembled across characters/lines
  std::uint8_t carry_chars_ = 0;
  std::size_t values_done_ = 0;

  ScipFault fault_ = ScipFault::malformed;
  ScipParserCounters counters_{};
};

}  // namespace footing::hal::hokuyo
