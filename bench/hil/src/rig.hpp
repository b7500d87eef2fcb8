// The HIL bench's rig: one scene's world behind the simulated HAL on simulated time, the
// real drivers on top of it, and the on-board pipeline, as footingd would run them.
// Every device footingd also has comes from footingd's device factory
// (footing/daemon/device_factory.hpp): the pipeline's configuration from the scene's
// geometry, the Hokuyo driver from a laser.* window, footingd's node on a simulated CAN
// wire. What only a bench has is made here: the in-process sensor link that moves the
// simulated clock, the camera rendering the world at simulated time, and the gait
// controller's node on the wire.
//
//   world --ray cast--> SimScipSensor --SimLinkTransport--> HokuyoScanner (real driver)
//   world --render--> SimCamera (real YUYV/MJPEG decode)
//   TerrainPipeline --CanBusFrameSink--> can.bus ~~ wire ~~> rx (the gait controller)
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/clock.hpp"
#include "footing/daemon/device_factory.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"
#include "footing/hal/sim_camera/sim_camera.hpp"
#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/intensity/classifier.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/sim/devices/sim_link_transport.hpp"
#include "footing/sim/devices/world_range_source.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::bench::hil {

// The robot's true pose from the world, as odometry would give it.
class WorldPoses final : public geometry::PoseSource {
 public:
  WorldPoses(const world::World& w, Nanoseconds t0) : world_(w), t0_(t0) {}
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(
      Nanoseconds stamp_ns) const noexcept override {
    return world_.robot_pose(stamp_ns - t0_).cast<float>();
  }

 private:
  const world::World& world_;
  Nanoseconds t0_;
};

// Members in construction order (each refers only to those above it); not movable.
struct Rig {
  // The scene (its seed already mixed with the run's) and `classifier` must outlive the
  // rig. Errors: the scene's camera intrinsics are invalid.
  static Detailed<std::unique_ptr<Rig>> create(const world::Scene& scene, const BenchOptions& options,
                                               const intensity::Classifier& classifier);
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  // Starts the laser driver (its handshake runs on simulated time) and the camera.
  Detailed<void> start();

  std::unique_ptr<world::World> world;
  SimClock clock{1'000 * kNsPerS};
  Nanoseconds t0_ns = 0;  // world time 0: the sensor's power-on
  std::unique_ptr<sim::WorldRangeSource> source;
  hal::sim::SimSensorModel sensor_model;
  std::unique_ptr<hal::sim::SimScipSensor> sensor;
  sim::SimLinkTransport* link = nullptr;  // owned by scanner
  std::unique_ptr<hal::hokuyo::HokuyoScanner> scanner;
  std::unique_ptr<hal::SimCamera> camera;
  daemon::SimCanDevice can;                            // footingd's node and the wire
  std::unique_ptr<hal::SimCanBus> rx;                  // the gait controller's node
  std::unique_ptr<onboard_core::CanBusFrameSink> tx_sink;  // the pipeline's frames onto can.bus
  std::unique_ptr<geometry::CameraModel> camera_model;
  std::unique_ptr<WorldPoses> poses;
  onboard_core::TerrainPipelineConfig pipeline_config;
  std::unique_ptr<onboard_core::TerrainPipeline> onboard;

 private:
  Rig() = default;
};

}  // namespace footing::bench::hil
