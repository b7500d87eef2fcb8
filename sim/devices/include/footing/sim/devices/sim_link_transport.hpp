// The wire between the real Hokuyo driver and the simulated sensor, on simulated time.
//
// Bytes the driver writes go to SimScipSensor::receive; bytes the sensor emits come back
// through read(). A read that finds nothing waits the way poll() would, except that it
// moves the simulated clock forward (in steps of at most step_ns) until the sensor has
// emitted bytes or the timeout has passed. So the real driver, its parser, its timeouts
// and its reconnect logic run unchanged, and a bench run is reproducible and faster than
// real time. (A pty or socket pair would carry the same bytes but needs real-time
// threads; hal/sim's SimScipServer does that for footing-scan and the driver tests.)
//
// Faults: the sensor's disconnect_mid_scan fault, or unplug(), make reads fail with
// Error::not_connected until the driver reopens the link; replug_delay_ns models the
// time a USB device takes to come back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/hal/hokuyo/transport.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"

namespace footing::sim {

struct SimLinkCounters {
  std::uint64_t disconnects = 0;  // link drops (injected or from the sensor's fault)
  std::uint64_t opens = 0;        // successful opens, the first included
  std::uint64_t refused_opens = 0;
  std::uint64_t bytes_to_host = 0;
  std::uint64_t bytes_to_sensor = 0;
};

class SimLinkTransport final : public hal::hokuyo::ByteTransport {
 public:
  // time_zero_ns: the clock reading that is the sensor's power-on (its elapsed 0).
  SimLinkTransport(hal::sim::SimScipSensor& sensor, SimClock& clock, Nanoseconds time_zero_ns,
                   Nanoseconds step_ns = kNsPerMs);

  Status open(Nanoseconds timeout_ns) override;
  void close() noexcept override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) override;
  Status write(std::span<const std::uint8_t> bytes, Nanoseconds timeout_ns) override;
  [[nodiscard]] bool is_open() const noexcept override { return open_; }
  [[nodiscard]] std::string describe() const override { return "sim:scip"; }

  // The cable is pulled now; opens fail until replug_delay_ns has passed.
  void unplug(Nanoseconds replug_delay_ns) noexcept;
  [[nodiscard]] const SimLinkCounters& counters() const noexcept { return counters_; }

 private:
  void pump() noexcept;  // sensor time to the clock, output into pending_
  void drop_link() noexcept;

  hal::sim::SimScipSensor& sensor_;
  SimClock& clock_;
  Nanoseconds time_zero_ns_;
  Nanoseconds step_ns_;
  std::vector<std::uint8_t> pending_;
  std::size_t pending_offset_ = 0;
  bool open_ = false;
  bool broken_ = false;  // the link dropped under an open transport
  Nanoseconds plugged_at_ns_ = 0;
  SimLinkCounters counters_{};
};

}  // namespace footing::sim
