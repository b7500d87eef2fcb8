// A 2D laser scanner (Hokuyo UTM-30LX in Footing). Backends: Linux (USB serial or TCP)
// and simulated (a simulated sensor speaking SCIP 2.0 to the same parser).
// Lifecycle: start() (opens, probes, allocates; may block up to its timeout) ->
// read_scan() in the loop (never allocates) -> stop().
#pragma once

#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"
#include "footing/core/laser_scan.hpp"

namespace footing::hal {

struct LaserScannerCounters {
  std::uint64_t scans_ok = 0;          // complete scans handed out
  std::uint64_t scans_dropped = 0;     // scans lost to any fault below
  std::uint64_t bad_checksums = 0;     // lines whose SCIP checksum did not match
  std::uint64_t truncated_lines = 0;   // lines cut short or malformed
  std::uint64_t status_errors = 0;     // non-success status codes from the sensor
  std::uint64_t reconnects = 0;        // successful reconnects after a loss
  std::uint64_t timeouts = 0;          // waits that ended without a scan while streaming
  std::uint64_t frozen_stamps = 0;     // scans whose sensor stamp did not advance
};

class LaserScanner {
 public:
  virtual ~LaserScanner() = default;
  // Connects and starts streaming. Error when the device cannot be reached or refuses
  // the configuration; the caller may retry.
  virtual Status start() = 0;
  // Waits at most timeout_ns. true: `out` holds a new, fully verified scan. false: no
  // scan yet (not an error). Error::not_connected while the backend is reconnecting
  // (it reconnects by itself).
  virtual Result<bool> read_scan(LaserScan& out, Nanoseconds timeout_ns) = 0;
  virtual void stop() = 0;
  [[nodiscard]] virtual LaserScannerCounters counters() const = 0;
};

}  // namespace footing::hal
