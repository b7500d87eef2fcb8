// The simulated devices of footingd (any backend set to `sim`), built from a scene
// (sim/world): the simulated Hokuyo speaking SCIP on a pseudo-terminal (the real
// driver opens it like a USB device), a camera rendering the scene through the real
// YUYV/MJPEG decode code, and the scene's geometry and tilt profile for the tilt unit's
// index switch on the host clock. World time 0 is when the simulated sensor starts.
// footingd reaches it only through its device factory (platform/daemon/sim_devices.cpp),
// which maps the configuration onto SimWorldConfig; builds without the simulator
// (FOOTING_WITH_SIM=OFF) have neither.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/geometry/tilted_laser.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/hal/sim/sim_scip_server.hpp"
#include "footing/hal/sim_camera/sim_camera.hpp"
#include "footing/intensity/model.hpp"
#include "footing/sim/devices/scene_setup.hpp"
#include "footing/sim/devices/world_range_source.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::sim {

// What the world is built from. Error messages name footingd's keys (sim.scene,
// camera.width/height), the only configuration this is built from.
struct SimWorldConfig {
  std::string scene;        // a built-in scenario name or a scene file
  std::uint64_t seed = 1;   // mixed into the scene's own seed
  int camera_width_px = 0;  // must equal the scene's camera
  int camera_height_px = 0;
};

// render: each frame rendered at its stamp; still: one rendering, reused.
enum class CameraSource : std::uint8_t { render, still };

// A camera that renders `world` at each frame's stamp, world time 0 at `t0_ns` (read at
// every frame, by reference: SimWorld moves it when the laser starts). Shared by SimWorld
// and the bench's rig; both must outlive the camera.
[[nodiscard]] std::unique_ptr<hal::SimCamera> make_world_camera(const world::World& world,
                                                                const Nanoseconds& t0_ns, const Clock& clock,
                                                                const hal::SimCameraConfig& cc,
                                                                CameraSource source);

class SimWorld {
 public:
  // Loads config.scene. `now_ns` (the host clock) is world time 0 until serve_laser().
  // The error names the key: "sim.scene: ...", "camera.width/height ...".
  static Detailed<std::unique_ptr<SimWorld>> create(const SimWorldConfig& config, Nanoseconds now_ns);
  ~SimWorld();

  [[nodiscard]] const SceneGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const world::Scene& scene() const noexcept { return world_->scene(); }
  // Trains an intensity model from readings of the scene's laser model.
  Detailed<intensity::IntensityModel> train_model(int per_material) const;
  // Serves the simulated sensor on a pty whose symlink is `link`; world time 0 = now_ns.
  Status serve_laser(const std::string& link, Nanoseconds now_ns);
  [[nodiscard]] const std::string& laser_device() const noexcept { return link_; }
  std::unique_ptr<hal::Camera> make_camera(const Clock& clock, const hal::SimCameraConfig& camera,
                                           CameraSource source) const;
  // The robot's true pose as odometry would report it.
  [[nodiscard]] const geometry::PoseSource& poses() const noexcept { return *poses_; }
  [[nodiscard]] Nanoseconds world_start_ns() const noexcept { return t0_ns_; }
  // Replay: the recorded run's world origin, so poses match the recorded stamps.
  void set_world_start_ns(Nanoseconds t0_ns) noexcept { t0_ns_ = t0_ns; }

 private:
  SimWorld() = default;
  std::unique_ptr<world::World> world_;
  std::unique_ptr<WorldRangeSource> source_;
  std::unique_ptr<hal::sim::SimScipSensor> sensor_;
  std::unique_ptr<hal::sim::SimScipServer> server_;
  std::unique_ptr<geometry::PoseSource> poses_;
  SceneGeometry geometry_;
  Nanoseconds t0_ns_ = 0;
  std::string link_;
};

}  // namespace footing::sim
