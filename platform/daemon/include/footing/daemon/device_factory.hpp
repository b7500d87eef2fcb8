// The device factory: every device footingd and the HIL bench's rig run, made in one
// place, one function per device family. Each family function chooses the backend
// (linux, sim) from the configuration, so the composition root and the bench never
// construct a driver, a bus or the on-board pipeline's configuration by hand.
//
//   family     function                 linux                 sim
//   pipeline   pipeline_config()        geometry from mount.*/camera_info, or from the scene
//   laser      make_laser()             serial or TCP         the simulated sensor's pty
//              make_hokuyo()            the Hokuyo driver over any transport (the bench's
//                                       in-process link on simulated time, a recording)
//   camera     make_camera()            V4L2                  the scene rendered
//   tilt, GPIO make_tilt()              gpiod index line +    the scene's nod on the host
//                                       sysfs PWM servo       clock (index line only)
//   CAN        make_can()               SocketCAN             a simulated wire and bus
//              make_sim_can()           the simulated wire and bus alone (the bench)
//
// The simulated family reaches the simulator (sim/) only through SimDevices
// (footing/daemon/sim_devices.hpp, make_sim_devices()): with FOOTING_WITH_SIM=OFF it is a
// stub that refuses `backend: sim`, and no function here links the simulator.
//
// A new device: its interface in hal/, its backends in hal/<backend>/, and one function
// here that picks the backend from its `config.<device>.backend` (docs/architecture.md).
// Everything here runs at start-up: it allocates, and reports errors with a message.
#pragma once

#include <memory>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/daemon/device_geometry.hpp"
#include "footing/daemon/index_tap.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/hal/gpio.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/hokuyo/transport.hpp"
#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/hal/tilt_unit.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/record_queue.hpp"

namespace footing::daemon {

class SimDevices;

// ---- pipeline

// What follows from where the sensors are: camera pose, laser mount, tilt profile, and
// a UTM-30LX's 1081 steps per line. Everything else keeps TerrainPipelineConfig's
// defaults (the bench's pipeline).
[[nodiscard]] onboard_core::TerrainPipelineConfig pipeline_config(const DeviceGeometry& geometry);
// footingd's: the above with perception.*, health.*, camera.enabled and can.* applied.
// segment_images: the pipeline segments frames itself (a replay, or no camera thread).
[[nodiscard]] onboard_core::TerrainPipelineConfig pipeline_config(const DeviceGeometry& geometry,
                                                              const platform::DaemonConfig& config,
                                                              bool segment_images);

// ---- laser

// The driver's window and command from laser.* (live, replay and the bench alike).
[[nodiscard]] hal::hokuyo::HokuyoConfig hokuyo_config(const platform::LaserConfig& laser) noexcept;
// The Hokuyo driver over any byte transport.
[[nodiscard]] std::unique_ptr<hal::hokuyo::HokuyoScanner> make_hokuyo(
    std::unique_ptr<hal::hokuyo::ByteTransport> transport, const Clock& clock,
    const platform::LaserConfig& laser);

struct LaserDevice {
  std::unique_ptr<hal::hokuyo::HokuyoScanner> scanner;
  std::string sim_link;  // laser.backend sim: the pty the simulated sensor is served on
};
// laser.backend linux: the serial device or host:port of laser.device; sim: the
// simulated sensor served on a pty at sim.laser_link (default: one per process). With
// `record` the bytes read are copied to it (scip_bytes).
Detailed<LaserDevice> make_laser(const platform::DaemonConfig& config, const Clock& clock, SimDevices* sim,
                                 platform::RecordChannel* record);

// ---- camera

// camera.backend linux: V4L2 with camera.* (size, rate, format preference, exposure,
// white balance); sim: the scene rendered by `sim` per sim.camera_source. Null for sim
// without the simulated devices.
std::unique_ptr<hal::Camera> make_camera(const platform::DaemonConfig& config, const Clock& clock,
                                         const SimDevices* sim);

// ---- tilt unit and its index switch (GPIO)

struct TiltDevices {
  std::unique_ptr<hal::GpioInput> index_line;
  std::unique_ptr<IndexTap> index_tap;  // over index_line: what the loop drains
  std::unique_ptr<hal::TiltUnit> tilt;  // linux only: the servo, reading through index_tap
};
// tilt.backend linux: the index switch on tilt.gpio_chip:index_line (opened here) and
// the sysfs PWM servo nodding as `profile`; sim: the scene's index switch on `clock`.
Detailed<TiltDevices> make_tilt(const platform::DaemonConfig& config, const Clock& clock, const SimDevices* sim,
                                const tilt::TiltWave& profile);

// ---- CAN

struct SimCanDevice {
  std::unique_ptr<hal::SimCanWire> wire;  // other nodes attach here; outlives bus
  std::unique_ptr<hal::SimCanBus> bus;
};
// A simulated wire on `clock` with this node's bus on it (rx_capacity frames queued).
[[nodiscard]] SimCanDevice make_sim_can(const Clock& clock, std::size_t rx_capacity);

struct CanDevice {
  std::unique_ptr<hal::SimCanWire> wire;        // can.backend sim only; outlives bus
  std::unique_ptr<hal::CanBus> bus;             // not yet opened
};
// can.backend linux: SocketCAN on can.interface; sim: a simulated wire on `bus_clock`.
[[nodiscard]] CanDevice make_can(const platform::CanConfig& can, const Clock& bus_clock);

}  // namespace footing::daemon
