// The device factory's simulated family over the simulator (sim/devices' SimWorld):
// maps footingd's configuration onto it. Built only with FOOTING_WITH_SIM; the one file
// of platform that reaches sim/ (library footing::daemon_sim).
#include "footing/daemon/sim_devices.hpp"

#include "footing/daemon/index_tap.hpp"
#include "footing/sim/devices/sim_world.hpp"

namespace footing::daemon {

namespace {

hal::PixelFormat pixel_format(platform::PixelFormat f) {
  return f == platform::PixelFormat::mjpeg ? hal::PixelFormat::mjpeg : hal::PixelFormat::yuyv;
}

class WorldDevices final : public SimDevices {
 public:
  explicit WorldDevices(std::unique_ptr<sim::SimWorld> world) : world_(std::move(world)) {
    const auto& g = world_->geometry();
    geometry_ = {g.intrinsics, g.camera_from_robot, g.laser_mount, g.tilt};
  }

  [[nodiscard]] const DeviceGeometry& geometry() const noexcept override { return geometry_; }
  [[nodiscard]] const std::string& scene_name() const noexcept override { return world_->scene().name; }
  Detailed<intensity::IntensityModel> train_model(int per_material) const override {
    return world_->train_model(per_material);
  }
  Status serve_laser(const std::string& link, Nanoseconds now_ns) override {
    return world_->serve_laser(link, now_ns);
  }
  std::unique_ptr<hal::Camera> make_camera(const Clock& clock, const platform::CameraConfig& camera,
                                           platform::SimCameraSource source) const override {
    const hal::SimCameraConfig cc{.width = camera.width,
                                  .height = camera.height,
                                  .fps = static_cast<double>(camera.fps),
                                  .format = pixel_format(camera.pixel_format)};
    return world_->make_camera(
        clock, cc,
        source == platform::SimCameraSource::still ? sim::CameraSource::still : sim::CameraSource::render);
  }
  std::unique_ptr<hal::GpioInput> make_index_line(const Clock& clock) const override {
    // The world's nod starts at its minimum at world time 0; the switch fires at phase 0.05.
    const Nanoseconds period = geometry_.tilt.period_ns;
    return std::make_unique<ClockedIndexLine>(
        clock,
        world_->world_start_ns() +
            static_cast<Nanoseconds>(geometry_.tilt.index_phase * static_cast<double>(period)),
        period);
  }
  [[nodiscard]] const geometry::PoseSource& poses() const noexcept override { return world_->poses(); }
  [[nodiscard]] Nanoseconds world_start_ns() const noexcept override { return world_->world_start_ns(); }
  void set_world_start_ns(Nanoseconds t0_ns) noexcept override { world_->set_world_start_ns(t0_ns); }

 private:
  std::unique_ptr<sim::SimWorld> world_;
  DeviceGeometry geometry_;
};

}  // namespace

bool sim_devices_built_in() noexcept {
  return true;
}

Detailed<std::unique_ptr<SimDevices>> make_sim_devices(const platform::DaemonConfig& config,
                                                       Nanoseconds now_ns) {
  const sim::SimWorldConfig wc{.scene = config.sim.scene,
                               .seed = config.sim.seed,
                               .camera_width_px = config.camera.width,
                               .camera_height_px = config.camera.height};
  auto w = sim::SimWorld::create(wc, now_ns);
  if (!w) return std::unexpected(std::move(w.error()));
  return std::make_unique<WorldDevices>(std::move(*w));
}

}  // namespace footing::daemon
