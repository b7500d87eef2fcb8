// See rig.hpp.
#include "rig.hpp"

#include <utility>

#include "footing/sim/devices/scene_setup.hpp"
#include "footing/sim/devices/sim_world.hpp"
#include "scoring.hpp"

namespace footing::bench::hil {

namespace {

constexpr int kCentreStep = 540;                 // the UTM-30LX's straight ahead
constexpr std::size_t kTruthHistoryScans = 512;  // scans of ground truth kept for scoring
constexpr std::size_t kOnboardCanRxFrames = 16;  // footingd's node receives nothing it uses
constexpr std::size_t kGaitCanRxFrames = 1024;   // the gait controller reads every cycle

// The scene's geometry as the device factory takes it.
daemon::DeviceGeometry device_geometry(const sim::SceneGeometry& g) {
  return {g.intrinsics, g.camera_from_robot, g.laser_mount, g.tilt};
}

}  // namespace

Detailed<std::unique_ptr<Rig>> Rig::create(const world::Scene& scene, const BenchOptions& o,
                                           const intensity::Classifier& classifier) {
  std::unique_ptr<Rig> rig(new Rig());
  Rig& r = *rig;
  r.world = std::make_unique<world::World>(scene);
  r.t0_ns = r.clock.now_ns();

  // The laser: the world ray-cast behind the simulated sensor, the real driver over an
  // in-process link on simulated time, its window the camera's view (laser.*).
  r.source = std::make_unique<sim::WorldRangeSource>(*r.world, kTruthHistoryScans);
  r.sensor = std::make_unique<hal::sim::SimScipSensor>(r.sensor_model, *r.source);
  r.source->attach(*r.sensor, r.sensor_model.initial_stamp_ms);
  auto link = std::make_unique<sim::SimLinkTransport>(*r.sensor, r.clock, r.t0_ns);
  r.link = link.get();
  platform::LaserConfig laser;
  laser.first_step = kCentreStep - o.half_window_steps;
  laser.last_step = kCentreStep + o.half_window_steps;
  r.scanner = daemon::make_hokuyo(std::move(link), r.clock, laser);

  // The camera: the world rendered at each frame's simulated time.
  const world::CameraMount& cm = scene.sensor.camera;
  r.camera = sim::make_world_camera(
      *r.world, r.t0_ns, r.clock,
      hal::SimCameraConfig{
          .width = cm.width_px, .height = cm.height_px, .fps = o.camera_fps, .format = o.camera_format},
      sim::CameraSource::render);

  // CAN: footingd's node and the gait controller's on one simulated wire.
  r.can = daemon::make_sim_can(r.clock, kOnboardCanRxFrames);
  r.rx = std::make_unique<hal::SimCanBus>(*r.can.wire, kGaitCanRxFrames);
  (void)r.can.bus->open();
  (void)r.rx->open();
  r.tx_sink = std::make_unique<onboard_core::CanBusFrameSink>(*r.can.bus);

  // The on-board pipeline, configured from the scene's geometry as footingd's is.
  const daemon::DeviceGeometry geometry = device_geometry(sim::scene_geometry(*r.world));
  auto cam_model = geometry::CameraModel::create(geometry.intrinsics);
  if (!cam_model) return fail(cam_model.error(), "camera intrinsics invalid");
  r.camera_model = std::make_unique<geometry::CameraModel>(*cam_model);
  r.poses = std::make_unique<WorldPoses>(*r.world, r.t0_ns);
  r.pipeline_config = daemon::pipeline_config(geometry);
  r.pipeline_config.streaming.felzenszwalb.scale = o.segment_scale;
  if (o.classifiers.size() == 1 && o.classifiers[0] != BenchClassifier::simple) {
    r.pipeline_config.method = method_of(o.classifiers[0]);
  }
  r.onboard = std::make_unique<onboard_core::TerrainPipeline>(r.pipeline_config, *r.camera_model, classifier,
                                                              r.poses.get());
  return rig;
}

Detailed<void> Rig::start() {
  if (auto st = scanner->start(); !st) {
    return fail(st.error(), std::string("laser driver did not start: ") + std::string(to_string(st.error())));
  }
  (void)camera->start();
  return {};
}

}  // namespace footing::bench::hil
