#include "footing/sim/devices/sim_world.hpp"

#include <cmath>
#include <optional>

#include "footing/sim/world/scene.hpp"

namespace footing::sim {

namespace {

// Reads the world's pose through a pointer to the world-time origin, which moves when
// the simulated sensor starts.
class WorldPoses final : public geometry::PoseSource {
 public:
  WorldPoses(const world::World& w, const Nanoseconds& t0) : world_(w), t0_(t0) {}
  [[nodiscard]] std::optional<Eigen::Isometry3f> world_from_robot(
      Nanoseconds stamp_ns) const noexcept override {
    return world_.robot_pose(stamp_ns - t0_).cast<float>();
  }

 private:
  const world::World& world_;
  const Nanoseconds& t0_;
};

}  // namespace

SimWorld::~SimWorld() {
  if (server_) server_->stop();
}

Detailed<std::unique_ptr<SimWorld>> SimWorld::create(const SimWorldConfig& config, Nanoseconds now_ns) {
  auto scene = world::load_scenario(config.scene);
  if (!scene) return std::unexpected(prefixed("sim.scene", std::move(scene.error())));
  scene->seed ^= config.seed * 0x9E3779B97F4A7C15ULL;
  const world::CameraMount& cam = scene->sensor.camera;
  if (config.camera_width_px != cam.width_px || config.camera_height_px != cam.height_px) {
    return fail(Error::invalid_argument,
                "camera.width/height " + std::to_string(config.camera_width_px) + "x" +
                    std::to_string(config.camera_height_px) + " differ from the scene's camera " +
                    std::to_string(cam.width_px) + "x" + std::to_string(cam.height_px));
  }
  std::unique_ptr<SimWorld> w(new SimWorld());
  w->t0_ns_ = now_ns;
  w->world_ = std::make_unique<world::World>(*scene);
  w->geometry_ = scene_geometry(*w->world_);
  w->poses_ = std::make_unique<WorldPoses>(*w->world_, w->t0_ns_);
  return w;
}

Detailed<intensity::IntensityModel> SimWorld::train_model(int per_material) const {
  return train_scene_model(world_->scene(), static_cast<std::uint64_t>(per_material), world_->scene().seed);
}

Status SimWorld::serve_laser(const std::string& link, Nanoseconds now_ns) {
  hal::sim::SimSensorModel model;
  model.sent_history = 4;  // footingd runs for hours: keep no history to speak of
  source_ = std::make_unique<WorldRangeSource>(*world_, 64);
  sensor_ = std::make_unique<hal::sim::SimScipSensor>(model, *source_);
  source_->attach(*sensor_, model.initial_stamp_ms);
  t0_ns_ = now_ns;  // the server's sensor clock starts now
  auto server = hal::sim::SimScipServer::serve_pty(*sensor_, link);
  if (!server) return fail(server.error());
  server_ = std::move(*server);
  link_ = link;
  return ok();
}

std::unique_ptr<hal::Camera> SimWorld::make_camera(const Clock& clock, const hal::SimCameraConfig& cc,
                                                   CameraSource source) const {
  return make_world_camera(*world_, t0_ns_, clock, cc, source);
}

std::unique_ptr<hal::SimCamera> make_world_camera(const world::World& world, const Nanoseconds& t0_ns,
                                                  const Clock& clock, const hal::SimCameraConfig& cc,
                                                  CameraSource source) {
  const world::World* w = &world;
  const Nanoseconds* t0 = &t0_ns;
  if (source == CameraSource::still) {
    // One rendering, reused: keeps the simulation's cost out of a benchmark.
    auto still = std::make_shared<ImageRgb8>();
    return std::make_unique<hal::SimCamera>(clock, cc, [w, t0, still](Nanoseconds stamp_ns, ImageRgb8& out) {
      if (still->width == 0) {
        still->resize(out.width, out.height);
        w->render(stamp_ns - *t0, *still);
      }
      std::copy(still->data.begin(), still->data.end(), out.data.begin());
    });
  }
  return std::make_unique<hal::SimCamera>(
      clock, cc, [w, t0](Nanoseconds stamp_ns, ImageRgb8& out) { w->render(stamp_ns - *t0, out); });
}

}  // namespace footing::sim
