// Everything footingd's start-up reads from files, loaded by one function that both
// start-up (CompositionRoot::build_pipeline) and `footingd --check-config` call, so the
// check refuses exactly what start-up would refuse: the scene (sim.scene: a built-in
// name or a file, parsed and validated) and its camera size against camera.*, the
// camera_info file (camera.calibration_file), the intensity model file
// (perception.model_file, decoded and validated) and the camera intrinsics. Opens no
// device, starts no thread; the systemd unit runs the check as its pre-start step.
//
// Not loaded here: the intensity model a simulated run without model_file trains from
// its scene at start-up (seconds of work, and it cannot fail on a scene that loaded).
#pragma once

#include <memory>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/daemon/device_geometry.hpp"
#include "footing/intensity/model.hpp"
#include "footing/platform/config.hpp"

namespace footing::daemon {

class SimDevices;

struct StartupInputs {
  StartupInputs();
  ~StartupInputs();
  StartupInputs(StartupInputs&&) noexcept;
  StartupInputs& operator=(StartupInputs&&) noexcept;

  std::unique_ptr<SimDevices> sim;  // when a sensor backend is sim: the scene's world
  DeviceGeometry geometry;        // from the scene (sim) or from mount.*/tilt.*/camera_info
  // Decoded perception.model_file; null when there is none (a simulated run trains one).
  std::unique_ptr<intensity::IntensityModel> model;
};

// now_ns: the host clock (world time 0 of a simulated scene). The error says what,
// naming the key and the file (and line or field where there is one).
Detailed<StartupInputs> load_startup_inputs(const platform::DaemonConfig& config, Nanoseconds now_ns);

}  // namespace footing::daemon
