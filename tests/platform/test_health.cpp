// Health: laser lost -> labels unknown; camera lost -> laser-only, degraded; automatic
// recovery; transitions counted once; CAN faults accumulated.
#include <catch2/catch.hpp>

#include "footing/platform/health.hpp"

using namespace footing;
using namespace footing::platform;

namespace {
constexpr Nanoseconds ms(Nanoseconds v) { return v * kNsPerMs; }
}  // namespace

TEST_CASE("before any sample the laser is missing and labels are unknown", "[health]") {
  HealthMonitor h(HealthConfig{500, 500}, true);
  const HealthStatus s = h.evaluate(ms(100));
  CHECK(s.mode == PerceptionMode::no_laser);
  CHECK(s.labels_unknown);
  CHECK(s.degraded);
  CHECK(s.laser_age_ns == -1);
  CHECK(s.laser_losses == 0);  // not having started is not a loss
}

TEST_CASE("losing and regaining the laser and the camera", "[health]") {
  HealthMonitor h(HealthConfig{500, 300}, true);
  h.on_laser_scan(ms(1000));
  h.on_camera_frame(ms(1000));
  HealthStatus s = h.evaluate(ms(1100));
  CHECK(s.mode == PerceptionMode::normal);
  CHECK_FALSE(s.degraded);
  CHECK_FALSE(s.labels_unknown);
  CHECK(s.mode_changed);

  h.on_laser_scan(ms(1250));
  s = h.evaluate(ms(1250));
  CHECK(s.mode == PerceptionMode::normal);
  CHECK_FALSE(s.mode_changed);

  s = h.evaluate(ms(1301));  // camera 301 ms old
  CHECK(s.mode == PerceptionMode::laser_only);
  CHECK(s.degraded);
  CHECK_FALSE(s.labels_unknown);
  CHECK(s.camera_changed);
  CHECK(s.camera_losses == 1);

  s = h.evaluate(ms(1400));  // still laser-only: no new transition
  CHECK_FALSE(s.camera_changed);
  CHECK_FALSE(s.mode_changed);
  CHECK(s.camera_losses == 1);

  s = h.evaluate(ms(1751));  // laser 501 ms old
  CHECK(s.mode == PerceptionMode::no_laser);
  CHECK(s.labels_unknown);
  CHECK(s.laser_losses == 1);
  CHECK(s.mode_changed);

  h.on_laser_scan(ms(1900));
  h.on_camera_frame(ms(1900));
  s = h.evaluate(ms(1900));
  CHECK(s.mode == PerceptionMode::normal);
  CHECK(s.laser_recoveries == 1);
  CHECK(s.camera_recoveries == 1);
  CHECK_FALSE(s.degraded);
}

TEST_CASE("a disabled camera means laser-only without the degraded flag", "[health]") {
  HealthMonitor h(HealthConfig{500, 500}, false);
  h.on_laser_scan(ms(10));
  const HealthStatus s = h.evaluate(ms(20));
  CHECK(s.mode == PerceptionMode::laser_only);
  CHECK_FALSE(s.degraded);
}

TEST_CASE("CAN faults are summed for the heartbeat", "[health]") {
  HealthMonitor h(HealthConfig{500, 500}, true);
  hal::CanCounters c;
  c.tx_dropped = 2;
  c.error_frames = 3;
  c.bus_off = 1;
  h.on_can(c, hal::CanBusState::bus_off);
  HealthStatus s = h.evaluate(0);
  CHECK(s.can_errors == 6);
  CHECK(s.can_bus_off);
  h.on_can(c, hal::CanBusState::error_active);
  s = h.evaluate(1);
  CHECK_FALSE(s.can_bus_off);
}
