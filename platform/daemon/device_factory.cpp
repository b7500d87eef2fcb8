// The device factory: one function per device family. See device_factory.hpp.
#include "footing/daemon/device_factory.hpp"

#include <unistd.h>

#include <numbers>
#include <utility>
#include <vector>

#include "composition_detail.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/sim_devices.hpp"
#include "footing/daemon/stream_taps.hpp"
#include "footing/hal/gpio/gpiod_lines.hpp"
#include "footing/hal/socketcan/socketcan_bus.hpp"
#include "footing/hal/tilt/sysfs_tilt_unit.hpp"
#include "footing/hal/v4l2/v4l2_camera.hpp"

namespace footing::daemon {

namespace {

using detail::period_from_hz;

constexpr std::size_t kSimCanRxFrames = 64;  // footingd's node on a simulated wire

intensity::Method method_of(platform::ClassifierMethod m) noexcept {
  switch (m) {
    case platform::ClassifierMethod::simple: return intensity::Method::simple;
    case platform::ClassifierMethod::probability: return intensity::Method::probability;
    case platform::ClassifierMethod::majority: return intensity::Method::majority;
    case platform::ClassifierMethod::probability_vote: return intensity::Method::probability_vote;
    case platform::ClassifierMethod::likelihood: return intensity::Method::likelihood;
  }
  return intensity::Method::likelihood;
}

hal::V4l2CameraConfig v4l2_config(const platform::CameraConfig& camera) {
  hal::V4l2CameraConfig vc;
  vc.device = camera.device;
  vc.width_px = camera.width;
  vc.height_px = camera.height;
  vc.frame_rate_hz = camera.fps;
  vc.formats = camera.pixel_format == platform::PixelFormat::mjpeg
                   ? std::vector<hal::PixelFormat>{hal::PixelFormat::mjpeg, hal::PixelFormat::yuyv}
                   : std::vector<hal::PixelFormat>{hal::PixelFormat::yuyv, hal::PixelFormat::mjpeg};
  if (camera.exposure_us > 0) {
    vc.auto_exposure = false;
    vc.exposure_100us = camera.exposure_us / 100;
  }
  if (camera.white_balance_k > 0) {
    vc.auto_white_balance = false;
    vc.white_balance_k = camera.white_balance_k;
  }
  return vc;
}

}  // namespace

onboard_core::TerrainPipelineConfig pipeline_config(const DeviceGeometry& geometry) {
  onboard_core::TerrainPipelineConfig pc;
  pc.camera_from_robot = geometry.camera_from_robot;
  pc.laser_mount = geometry.laser_mount;
  pc.tilt = geometry.tilt;
  pc.streaming.max_points_per_line = kUtm30lxStepCount;
  return pc;
}

onboard_core::TerrainPipelineConfig pipeline_config(const DeviceGeometry& geometry,
                                                    const platform::DaemonConfig& config,
                                                    bool segment_images) {
  onboard_core::TerrainPipelineConfig pc = pipeline_config(geometry);
  pc.streaming.felzenszwalb = {static_cast<float>(config.perception.felzenszwalb_sigma),
                               static_cast<float>(config.perception.felzenszwalb_k),
                               config.perception.felzenszwalb_min_size,
                               static_cast<float>(config.perception.segment_scale)};
  pc.streaming.segment_images = segment_images;
  pc.method = method_of(config.perception.classifier);
  pc.health = config.health;
  pc.camera_enabled =
      config.camera.enabled && config.perception.segmenter == platform::Segmenter::felzenszwalb;
  pc.can_base_id = static_cast<std::uint16_t>(config.can.base_id);
  pc.zones_period_ns = period_from_hz(config.can.terrain_hz);
  pc.status_period_ns = period_from_hz(config.can.heartbeat_hz);
  const platform::MapConfig& m = config.map;
  pc.map_enabled = m.enabled;
  pc.map.cell_m = static_cast<float>(m.cell_m);
  pc.map.cells = m.cells;
  pc.map_update_period_ns = static_cast<Nanoseconds>(m.update_period_ms) * kNsPerMs;
  auto& ab = pc.map.ability;
  ab.max_step_m = static_cast<float>(m.max_step_m);
  ab.max_slope_rad = static_cast<float>(m.max_slope_deg * std::numbers::pi / 180.0);
  ab.max_roughness_m = static_cast<float>(m.max_roughness_m);
  ab.max_gap_m = static_cast<float>(m.max_gap_m);
  ab.gap_depth_m = static_cast<float>(m.gap_depth_m);
  ab.gap_close_radius_m = static_cast<float>(m.gap_close_radius_m);
  ab.free_min_score = static_cast<float>(m.free_min_score);
  return pc;
}

hal::hokuyo::HokuyoConfig hokuyo_config(const platform::LaserConfig& laser) noexcept {
  hal::hokuyo::HokuyoConfig hc;
  hc.first_step = static_cast<std::uint16_t>(laser.first_step);
  hc.last_step = static_cast<std::uint16_t>(laser.last_step);
  hc.cluster = static_cast<std::uint16_t>(laser.cluster);
  hc.with_intensity = laser.command == platform::LaserCommand::me;
  return hc;
}

std::unique_ptr<hal::hokuyo::HokuyoScanner> make_hokuyo(std::unique_ptr<hal::hokuyo::ByteTransport> transport,
                                                        const Clock& clock,
                                                        const platform::LaserConfig& laser) {
  return std::make_unique<hal::hokuyo::HokuyoScanner>(std::move(transport), clock, hokuyo_config(laser));
}

Detailed<LaserDevice> make_laser(const platform::DaemonConfig& config, const Clock& clock, SimDevices* sim,
                                 platform::RecordChannel* record) {
  LaserDevice out;
  std::unique_ptr<hal::hokuyo::ByteTransport> transport;
  if (config.laser.backend == platform::Backend::sim) {
    std::string link = config.sim.laser_link;
    if (link.empty()) link = "/tmp/footingd-sim-hokuyo-" + std::to_string(::getpid());
    if (sim == nullptr) return fail(Error::unsupported, "laser.backend: sim needs the simulated devices");
    if (auto s = sim->serve_laser(link, clock.now_ns()); !s) {
      return fail(s.error(), "cannot serve the simulated Hokuyo on a pty at " + link);
    }
    transport = std::make_unique<hal::hokuyo::SerialTransport>(link);
    out.sim_link = std::move(link);
  } else if (config.laser.tcp) {
    transport = std::make_unique<hal::hokuyo::TcpTransport>(config.laser.host, config.laser.port);
  } else {
    transport = std::make_unique<hal::hokuyo::SerialTransport>(config.laser.device);
  }
  if (record != nullptr)
    transport = std::make_unique<RecordingTransport>(std::move(transport), *record, clock);
  out.scanner = make_hokuyo(std::move(transport), clock, config.laser);
  return out;
}

std::unique_ptr<hal::Camera> make_camera(const platform::DaemonConfig& config, const Clock& clock,
                                         const SimDevices* sim) {
  if (config.camera.backend == platform::Backend::sim) {
    if (sim == nullptr) return nullptr;
    return sim->make_camera(clock, config.camera, config.sim.camera_source);
  }
  return std::make_unique<hal::V4l2Camera>(v4l2_config(config.camera), clock);
}

Detailed<TiltDevices> make_tilt(const platform::DaemonConfig& config, const Clock& clock,
                                const SimDevices* sim, const tilt::TiltWave& profile) {
  TiltDevices out;
  if (config.tilt.backend == platform::Backend::sim) {
    if (sim != nullptr) out.index_line = sim->make_index_line(clock);
    if (!out.index_line) {
      return fail(Error::unsupported,
                  sim_devices_built_in()
                      ? "the simulated tilt unit needs the simulated world"
                      : "tilt.backend: sim needs the simulator, and this footingd was built "
                        "without it (FOOTING_WITH_SIM=OFF)");
    }
    out.index_tap = std::make_unique<IndexTap>(*out.index_line);
    return out;
  }
  auto line = std::make_unique<hal::gpio::GpiodInput>(hal::gpio::GpioLineConfig{
      config.tilt.gpio_chip, std::to_string(config.tilt.index_line), false, "footingd"});
  if (auto s = line->open(); !s) {
    return fail(s.error(), "cannot open the tilt index line " + config.tilt.gpio_chip + ":" +
                               std::to_string(config.tilt.index_line));
  }
  out.index_line = std::move(line);
  out.index_tap = std::make_unique<IndexTap>(*out.index_line);
  hal::tilt::TiltConfig tc;
  tc.profile = profile;  // the servo nods as the pipeline's model expects
  tc.pwm_chip = static_cast<unsigned>(config.tilt.pwm_chip);
  tc.pwm_channel = static_cast<unsigned>(config.tilt.pwm_channel);
  out.tilt = std::make_unique<hal::tilt::SysfsTiltUnit>(std::move(tc), *out.index_tap, clock);
  return out;
}

SimCanDevice make_sim_can(const Clock& clock, std::size_t rx_capacity) {
  SimCanDevice out;
  out.wire = std::make_unique<hal::SimCanWire>(clock);
  out.bus = std::make_unique<hal::SimCanBus>(*out.wire, rx_capacity);
  return out;
}

CanDevice make_can(const platform::CanConfig& can, const Clock& bus_clock) {
  CanDevice out;
  if (can.backend == platform::Backend::sim) {
    SimCanDevice sim = make_sim_can(bus_clock, kSimCanRxFrames);
    out.wire = std::move(sim.wire);
    out.bus = std::move(sim.bus);
    return out;
  }
  hal::SocketCanConfig can_config;
  can_config.interface = can.interface;
  out.bus = std::make_unique<hal::SocketCanBus>(std::move(can_config));
  return out;
}

}  // namespace footing::daemon
