// The device factory (footing/daemon/device_factory.hpp): each family function picks the
// backend from the configuration and carries the configuration into the device. Runs
// without the simulator too (FOOTING_WITH_SIM=OFF): no simulated devices are passed.
#include <catch2/catch.hpp>

#include <string>

#include "footing/daemon/device_factory.hpp"
#include "footing/daemon/sim_devices.hpp"

using footing::Error;
using footing::kNsPerMs;
using footing::SimClock;
namespace fd = footing::daemon;
namespace platform = footing::platform;
namespace onboard_core = footing::onboard_core;

namespace {

fd::DeviceGeometry test_geometry() {
  fd::DeviceGeometry g;
  g.camera_from_robot = Eigen::Isometry3f(Eigen::Translation3f(0.1F, 0.2F, 0.3F));
  g.laser_mount.max_range_m = 12.5F;
  g.tilt.period_ns = 3'000 * kNsPerMs;
  return g;
}

}  // namespace

TEST_CASE("pipeline_config carries the geometry and, for footingd, the configuration") {
  const fd::DeviceGeometry g = test_geometry();
  const onboard_core::TerrainPipelineConfig defaults;
  const auto bench = fd::pipeline_config(g);
  CHECK(bench.camera_from_robot.translation().isApprox(Eigen::Vector3f(0.1F, 0.2F, 0.3F)));
  CHECK(bench.laser_mount.max_range_m == 12.5F);
  CHECK(bench.tilt.period_ns == 3'000 * kNsPerMs);
  CHECK(bench.streaming.max_points_per_line == 1081);
  // Everything else keeps the pipeline's defaults (what the bench judges).
  CHECK(bench.zones_period_ns == defaults.zones_period_ns);
  CHECK(bench.method == defaults.method);

  platform::DaemonConfig config;
  config.perception.felzenszwalb_k = 123.0;
  config.perception.segment_scale = 0.5;
  config.perception.classifier = platform::ClassifierMethod::majority;
  config.perception.segmenter = platform::Segmenter::laser_only;
  config.health.laser_timeout_ms = 777;
  config.can.base_id = 0x200;
  config.can.terrain_hz = 20.0;
  config.can.heartbeat_hz = 8.0;
  const auto live = fd::pipeline_config(g, config, /*segment_images=*/false);
  CHECK(live.tilt.period_ns == 3'000 * kNsPerMs);
  CHECK(live.streaming.felzenszwalb.k == Approx(123.0F));
  CHECK(live.streaming.felzenszwalb.scale == 0.5F);
  CHECK_FALSE(live.streaming.segment_images);
  CHECK(live.method == footing::intensity::Method::majority);
  CHECK_FALSE(live.camera_enabled);  // laser_only segmentation needs no camera
  CHECK(live.health.laser_timeout_ms == 777);
  CHECK(live.can_base_id == 0x200);
  CHECK(live.zones_period_ns == 50 * kNsPerMs);
  CHECK(live.status_period_ns == 125 * kNsPerMs);
  CHECK(fd::pipeline_config(g, config, true).streaming.segment_images);
}

TEST_CASE("hokuyo_config takes the window, the cluster and the command from laser.*") {
  platform::LaserConfig laser;
  laser.first_step = 412;
  laser.last_step = 668;
  laser.cluster = 3;
  laser.command = platform::LaserCommand::md;
  const auto hc = fd::hokuyo_config(laser);
  CHECK(hc.first_step == 412);
  CHECK(hc.last_step == 668);
  CHECK(hc.cluster == 3);
  CHECK_FALSE(hc.with_intensity);
  laser.command = platform::LaserCommand::me;
  CHECK(fd::hokuyo_config(laser).with_intensity);
}

TEST_CASE("make_can: a simulated wire other nodes can listen on, or SocketCAN") {
  SimClock clock(1'000 * kNsPerMs);
  platform::CanConfig can;
  can.backend = platform::Backend::sim;
  auto sim = fd::make_can(can, clock);
  REQUIRE(sim.wire != nullptr);
  REQUIRE(sim.bus != nullptr);
  footing::hal::SimCanBus listener(*sim.wire, 4);
  REQUIRE(sim.bus->open());
  REQUIRE(listener.open());
  footing::hal::CanFrame frame;
  frame.id = 0x123;
  frame.len = 1;
  frame.data[0] = 0x5A;
  REQUIRE(sim.bus->send(frame));
  footing::hal::CanFrame got;
  auto r = listener.receive(got, 0);
  REQUIRE(r);
  REQUIRE(*r);
  CHECK(got.id == 0x123);
  CHECK(got.data[0] == 0x5A);

  can.backend = platform::Backend::linux_device;
  auto linux_bus = fd::make_can(can, clock);
  CHECK(linux_bus.wire == nullptr);
  CHECK(linux_bus.bus != nullptr);  // not opened: no interface is touched here
}

TEST_CASE("the simulated family without simulated devices is refused with a message") {
  SimClock clock;
  platform::DaemonConfig config;
  config.laser.backend = platform::Backend::sim;
  config.camera.backend = platform::Backend::sim;
  config.tilt.backend = platform::Backend::sim;
  auto laser = fd::make_laser(config, clock, nullptr, nullptr);
  REQUIRE_FALSE(laser);
  CHECK(laser.error().code == Error::unsupported);
  CHECK(laser.error().message.find("laser.backend: sim") != std::string::npos);

  CHECK(fd::make_camera(config, clock, nullptr) == nullptr);

  auto tilt = fd::make_tilt(config, clock, nullptr, {});
  REQUIRE_FALSE(tilt);
  CHECK(tilt.error().code == Error::unsupported);
  if (fd::sim_devices_built_in()) {
    CHECK(tilt.error().message == "the simulated tilt unit needs the simulated world");
  } else {
    CHECK(tilt.error().message.find("FOOTING_WITH_SIM=OFF") != std::string::npos);
  }
}

TEST_CASE("make_laser: the Linux laser is the Hokuyo driver on laser.device, opened later") {
  SimClock clock;
  platform::DaemonConfig config;
  config.laser.backend = platform::Backend::linux_device;
  config.laser.device = "/nonexistent/hokuyo";
  auto laser = fd::make_laser(config, clock, nullptr, nullptr);
  REQUIRE(laser);
  CHECK(laser->scanner != nullptr);
  CHECK(laser->sim_link.empty());
}
