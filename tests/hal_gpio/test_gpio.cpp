// GPIO consumers against scripted line events (Debian's kernels have no gpio-sim, so the
// libgpiod backend itself can only be checked for its failure paths here).
#include <catch2/catch.hpp>

#include "footing/hal/gpio/edge_monitor.hpp"
#include "footing/hal/gpio/gpiod_lines.hpp"
#include "footing/hal/sim/scripted_gpio.hpp"

using namespace footing;
using namespace footing::hal;
using namespace footing::hal::gpio;

TEST_CASE("scripted line releases edges as the clock reaches them") {
  SimClock clock(100);
  sim::ScriptedGpioInput line(clock);
  REQUIRE(line.push({Edge::rising, 150}));
  REQUIRE(line.push({Edge::falling, 300}));
  GpioEvent ev{};
  CHECK(*line.wait_event(ev, kNsPerS) == false);  // not due: no edge, no error
  clock.set_ns(200);
  REQUIRE(*line.wait_event(ev, 0));
  CHECK(ev.edge == Edge::rising);
  CHECK(ev.stamp_ns == 150);
  CHECK(*line.level() == true);
  CHECK(*line.wait_event(ev, 0) == false);
  line.fail_next();
  CHECK(line.wait_event(ev, 0).error() == Error::io_error);
}

TEST_CASE("e-stop latches on its edge, releases on the other, fails safe") {
  SimClock clock(0);
  sim::ScriptedGpioInput line(clock);
  EStopMonitor estop(line, Edge::falling);  // active-low button
  estop.poll();
  CHECK_FALSE(estop.engaged());
  line.push({Edge::falling, 10});
  line.push({Edge::rising, 20});
  line.push({Edge::falling, 30});
  clock.set_ns(15);
  estop.poll();
  CHECK(estop.engaged());
  clock.set_ns(25);
  estop.poll();
  CHECK_FALSE(estop.engaged());
  clock.set_ns(35);
  estop.poll();
  CHECK(estop.engaged());
  CHECK(estop.engagements() == 2);
  line.push({Edge::rising, 40});
  clock.set_ns(45);
  line.fail_next();
  estop.poll();
  CHECK(estop.engaged());  // unreadable line: engaged
  CHECK(estop.read_errors() == 1);
}

TEST_CASE("scanner sync pulses stamp scans") {
  SimClock clock(0);
  sim::ScriptedGpioInput line(clock);
  SyncPulseMatcher sync;
  // One pulse per 25 ms scan, each scan arrives over USB 3..9 ms after its pulse.
  for (int k = 0; k < 40; ++k) {
    line.push({Edge::rising, k * 25 * kNsPerMs});
    line.push({Edge::falling, k * 25 * kNsPerMs + kNsPerMs});
  }
  clock.set_ns(40 * 25 * kNsPerMs);
  sync.poll(line);
  sync.poll(line);
  sync.poll(line);
  CHECK(sync.pulses() == 40);
  const Nanoseconds arrival = 38 * 25 * kNsPerMs + 7 * kNsPerMs;
  REQUIRE(sync.match(arrival, 20 * kNsPerMs).has_value());
  CHECK(*sync.match(arrival, 20 * kNsPerMs) == 38 * 25 * kNsPerMs);
  CHECK_FALSE(sync.match(arrival, 5 * kNsPerMs).has_value());      // too late for any pulse
  CHECK_FALSE(sync.match(2 * 25 * kNsPerMs, kNsPerMs).has_value());  // older than the ring
}

TEST_CASE("libgpiod lines report a missing chip or line as an error value") {
  GpiodInput in({"footing-no-such-gpiochip", "TILT_INDEX", false, "footing-test"});
  const auto s = in.open();
  REQUIRE_FALSE(s.has_value());
  CHECK((s.error() == Error::not_connected || s.error() == Error::io_error));
  GpioEvent ev{};
  CHECK(in.wait_event(ev, 0).error() == Error::not_connected);
  CHECK(in.level().error() == Error::not_connected);
  GpiodOutput led({"footing-no-such-gpiochip", "17", false, "footing-test"});
  CHECK_FALSE(led.open().has_value());
  CHECK(led.set(true).error() == Error::not_connected);
}
