// candump's log format, one frame per line, as written by `candump -l` and read by
// `canplayer` and `log2asc` (can-utils):
//
//   (1436509052.249713) vcan0 123#DEADBEEF      classic frame, 11-bit id (3 hex digits)
//   (1436509052.249713) can0 1F334455#0011       extended frame, 29-bit id (8 hex digits)
//   (1436509052.249713) can0 123##1001122        CAN FD: '##', one hex flags digit, data
//   (1436509052.249713) can0 20000080#0000000000000000   error frame (CAN_ERR_FLAG id)
//   (1436509052.249713) can0 123#R               remote request (parsed, no data)
//
// The stamp is seconds.microseconds; Footing writes the host's monotonic time there
// (documented in docs/file-formats.md). Pure text functions: no I/O.
#pragma once

#include <string>
#include <string_view>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/hal/can_bus.hpp"

namespace footing::platform {

struct CandumpRecord {
  Nanoseconds stamp_ns = 0;  // from the "(s.us)" field, microsecond resolution
  std::string iface;
  hal::CanFrame frame;       // frame.stamp_ns == stamp_ns
  bool remote = false;       // "#R" remote transmission request
};

// Formats one line without a trailing newline (a negative stamp is written as 0). Allocates (a tool-side
// function).
std::string format_candump_line(const hal::CanFrame& frame, std::string_view iface, Nanoseconds stamp_ns);

// Parses one line (a trailing '\n' or '\r\n' is allowed). The stamp is
// "(SECONDS.MICROS)": decimal digits, a dot, exactly 6 decimal digits, no sign, no
// blanks. Error::out_of_range for seconds above kMaxStampSeconds (4e9 s, ~126 years;
// footing/core/time_math.hpp). Error::parse_error for anything else malformed: bad
// stamp, id too long, odd number of data digits, > 8 bytes of classic data, > 64 of FD
// data, or an FD length that is not a valid FD length.
Result<CandumpRecord> parse_candump_line(std::string_view line);

}  // namespace footing::platform
