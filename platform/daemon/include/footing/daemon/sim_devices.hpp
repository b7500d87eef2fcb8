// The device factory's simulated family: everything footingd's `sim` backends need from
// the simulator (sim/), behind one interface, so that the composition root never sees
// the world, the ray caster or the renderer, and a footingd built without the simulator
// (cmake -DFOOTING_WITH_SIM=OFF) links none of it.
//
//   laser.backend: sim   serve_laser(): the simulated Hokuyo on a pty, read by the real driver
//   camera.backend: sim  make_camera(): frames rendered from the scene, real YUYV/MJPEG decode
//   tilt.backend: sim    make_index_line(): the index switch of the scene's nod on the host clock
//   (any)                geometry(), train_model(), poses(): what the pipeline needs to know
//
// The device factory (device_factory.hpp) calls these from its family functions, and
// builds the Linux backends itself (they are always there). To add a simulated device:
// a method here, its implementation in sim_devices.cpp, its call in the family's
// function of device_factory.cpp.
#pragma once

#include <memory>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/daemon/device_geometry.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/gpio.hpp"
#include "footing/intensity/model.hpp"
#include "footing/platform/config.hpp"

namespace footing::daemon {

class SimDevices {
 public:
  virtual ~SimDevices() = default;

  [[nodiscard]] virtual const DeviceGeometry& geometry() const noexcept = 0;
  [[nodiscard]] virtual const std::string& scene_name() const noexcept = 0;
  // Trains an intensity model from readings of the scene's laser model.
  virtual Detailed<intensity::IntensityModel> train_model(int per_material) const = 0;
  // Serves the simulated sensor on a pty whose symlink is `link`; world time 0 = now_ns.
  virtual Status serve_laser(const std::string& link, Nanoseconds now_ns) = 0;
  virtual std::unique_ptr<hal::Camera> make_camera(const Clock& clock, const platform::CameraConfig& camera,
                                                   platform::SimCameraSource source) const = 0;
  virtual std::unique_ptr<hal::GpioInput> make_index_line(const Clock& clock) const = 0;
  // The robot's true pose as odometry would report it.
  [[nodiscard]] virtual const geometry::PoseSource& poses() const noexcept = 0;
  [[nodiscard]] virtual Nanoseconds world_start_ns() const noexcept = 0;
  // Replay: the recorded run's world origin, so poses match the recorded stamps.
  virtual void set_world_start_ns(Nanoseconds t0_ns) noexcept = 0;
};

// Whether this build has the simulator (FOOTING_WITH_SIM).
[[nodiscard]] bool sim_devices_built_in() noexcept;

// The simulated devices from config.sim (the scene) and config.camera (its size must be
// the scene's). `now_ns` (the host clock) is world time 0 until serve_laser(). Without the
// simulator: Error::unsupported, with a message saying the build has none.
Detailed<std::unique_ptr<SimDevices>> make_sim_devices(const platform::DaemonConfig& config,
                                                       Nanoseconds now_ns);

}  // namespace footing::daemon
