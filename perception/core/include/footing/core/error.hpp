// Errors as values. Every fallible Footing call returns Result<T> (std::expected):
// the error enum says what went wrong, "no data yet" is never an error (use std::optional
// or an empty result), and every error a loop sees is counted by the caller.
#pragma once

#include <cstdint>
#include <expected>
#include <string_view>

namespace footing {

enum class Error : std::uint8_t {
  invalid_argument,   // a caller passed a value outside the documented range
  parse_error,        // malformed input (file, line or field named in the message)
  checksum_mismatch,  // a checksum or CRC did not match
  truncated,          // input ended before a complete record
  unsupported,        // a valid request this build or device cannot serve
  version_mismatch,   // a file or peer speaks another version
  capacity_exceeded,  // a fixed capacity chosen at start-up would be exceeded
  timeout,            // a bounded wait ran out
  io_error,           // the OS refused a read, write or ioctl
  not_connected,      // the device or peer is gone; reconnect is in progress
  device_error,       // the device reported a fault of its own
  stale,              // data older than its freshness limit
  out_of_range,       // outside a model's trained or calibrated range
};

constexpr std::string_view to_string(Error e) noexcept {
  switch (e) {
    case Error::invalid_argument: return "invalid_argument";
    case Error::parse_error: return "parse_error";
    case Error::checksum_mismatch: return "checksum_mismatch";
    case Error::truncated: return "truncated";
    case Error::unsupported: return "unsupported";
    case Error::version_mismatch: return "version_mismatch";
    case Error::capacity_exceeded: return "capacity_exceeded";
    case Error::timeout: return "timeout";
    case Error::io_error: return "io_error";
    case Error::not_connected: return "not_connected";
    case Error::device_error: return "device_error";
    case Error::stale: return "stale";
    case Error::out_of_range: return "out_of_range";
  }
  return "unknown_error";
}

template <typename T>
using Result = std::expected<T, Error>;

// Result<void> with a spelling that reads well at call sites: `return ok();`.
using Status = std::expected<void, Error>;
constexpr Status ok() noexcept { return {}; }

constexpr std::unexpected<Error> fail(Error e) noexcept { return std::unexpected<Error>(e); }

}  // namespace footing
