// CompositionRoot, part 2: the pipeline (model, geometry) and the devices, made by the
// device factory from config.*.backend (device_factory.hpp), and their acquisition
// threads. See composition_root.hpp.
#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <span>
#include <string>

#include "composition_detail.hpp"
#include "footing/daemon/device_factory.hpp"
#include "footing/daemon/device_geometry.hpp"
#include "footing/daemon/startup_inputs.hpp"
#include "footing/intensity/classifier.hpp"

namespace footing::daemon {

using platform::LogLevel;
using namespace detail;

Detailed<void> CompositionRoot::build_pipeline(const RunOptions& options) {
  // What comes from files is loaded by the code --check-config runs (startup_inputs.hpp).
  auto inputs = load_startup_inputs(config_, clock_.now_ns());
  if (!inputs) return std::unexpected(std::move(inputs.error()));
  const DeviceGeometry geometry = inputs->geometry;
  sim_ = std::move(inputs->sim);
  if (sim_) {
    FOOTING_LOG(log_, LogLevel::info, "sim.world", "simulated devices: geometry from the scene",
                {"scene", sim_->scene_name().c_str()}, {"seed", config_.sim.seed});
  }
  if (inputs->model) {
    model_ = std::move(inputs->model);
  } else {
    const Nanoseconds t = clock_.now_ns();
    auto m = sim_->train_model(config_.sim.training_per_material);
    if (!m) return std::unexpected(std::move(m.error()));
    model_ = std::make_unique<intensity::IntensityModel>(std::move(*m));
    FOOTING_LOG(log_, LogLevel::info, "model.train", "no model_file: trained from the simulated scene",
                {"per_material", config_.sim.training_per_material},
                {"ms", static_cast<double>(clock_.now_ns() - t) / 1e6});
  }
  classifier_ = std::make_unique<intensity::Classifier>(*model_);
  auto cam = geometry::CameraModel::create(geometry.intrinsics);  // checked by load_startup_inputs
  if (!cam) return fail(cam.error(), "camera intrinsics are invalid");
  camera_model_ = std::make_unique<geometry::CameraModel>(*cam);

  // Live, the camera thread segments; a replay segments in the loop.
  const bool segment_images = !options.replay_dir.empty() || options.devices != Devices::live;
  const onboard_core::TerrainPipelineConfig pc = pipeline_config(geometry, config_, segment_images);
  const geometry::PoseSource* odometry = nullptr;
  if (sim_) odometry = &sim_->poses();
  pipeline_ = std::make_unique<onboard_core::TerrainPipeline>(pc, *camera_model_, *classifier_, odometry);
  return {};
}

Detailed<void> CompositionRoot::build_devices() {
  auto w = platform::WakeEvent::create();
  if (!w) return fail(w.error(), "eventfd failed");
  wake_ = std::move(*w);
  // The factory picks each device's backend (device_factory.hpp).
  auto laser = make_laser(config_, clock_, sim_.get(), record_channels_.laser);
  if (!laser) return std::unexpected(std::move(laser.error()));
  if (!laser->sim_link.empty()) {
    FOOTING_LOG(log_, LogLevel::info, "sim.laser", "simulated Hokuyo on a pty",
                {"device", laser->sim_link.c_str()});
    if (record_channels_.events != nullptr) {
      // A replay needs the world's time origin to give the same poses (odometry).
      const std::string note = std::string(kSimWorldStartNote) + std::to_string(sim_->world_start_ns());
      (void)record_channels_.events->submit(platform::StreamId::annotation, clock_.now_ns(),
                                            std::as_bytes(std::span<const char>(note.data(), note.size())));
    }
  }
  hokuyo_ = laser->scanner.get();
  backends_.laser = std::move(laser->scanner);

  // laser_only segmentation needs no camera at all.
  if (config_.camera.enabled && pipeline_->config().camera_enabled) {
    backends_.camera = make_camera(config_, clock_, sim_.get());
    if (backends_.camera && camera_tap_) backends_.camera->set_raw_observer(camera_tap_.get());
  }

  // The servo nods as the pipeline's model expects.
  auto tilt = make_tilt(config_, clock_, sim_.get(), pipeline_->config().tilt);
  if (!tilt) return std::unexpected(std::move(tilt.error()));
  index_line_ = std::move(tilt->index_line);
  index_tap_ = std::move(tilt->index_tap);
  backends_.tilt = std::move(tilt->tilt);
  return {};
}

Detailed<void> CompositionRoot::start_devices() {
  if (backends_.tilt) {
    if (auto s = backends_.tilt->start(); !s)
      return fail(s.error(), "the tilt servo did not start (PWM sysfs)");
  }
  // The laser: its driver starts on its own thread, so a sensor that is not there yet
  // (USB enumeration) does not hold up the heartbeat; it retries with backoff.
  hal::LaserScanner* laser = backends_.laser.get();
  bool* started = &laser_started_;
  laser_thread_.start(
      "footing-laser",
      [this, laser, started](Nanoseconds timeout_ns) -> Result<bool> {
        if (!*started) {
          if (auto s = laser->start(); !s) return fail(s.error());
          *started = true;
        }
        LaserScan& slot = queues_.scans.producer_slot();
        auto r = laser->read_scan(slot, timeout_ns);
        if (!r || !*r) return r;
        return queues_.scans.publish();
      },
      *wake_, config_.realtime.laser, config_.realtime.enabled);
  if (backends_.camera) {
    hal::Camera* camera = backends_.camera.get();
    bool* cam_started = &camera_started_;
    // The camera exists only for camera-guided segmentation (build_devices), and the live
    // pipeline takes its frames segmented: the camera thread segments them.
    camera_segmenter_ =
        std::make_unique<segmentation::FelzenszwalbSegmenter>(config_.camera.width, config_.camera.height);
    segmentation::FelzenszwalbSegmenter* segmenter = camera_segmenter_.get();
    const segmentation::FelzenszwalbParams params = pipeline_->config().streaming.felzenszwalb;
    const Nanoseconds segment_period_ns = period_from_hz(config_.perception.segment_fps);
    camera_thread_.start(
        "footing-camera",
        [this, camera, cam_started, segmenter, params, segment_period_ns,
         next_segment_ns = Nanoseconds{0}](Nanoseconds timeout_ns) mutable -> Result<bool> {
          if (!*cam_started) {
            if (auto s = camera->start(); !s) return fail(s.error());
            *cam_started = true;
          }
          CameraFrame& slot = queues_.frames.producer_slot();
          // Every frame is read (the device's queue never overruns) but only
          // perception.segment_fps of them are segmented and handed on: Felzenszwalb
          // costs tens of ms a frame, and here it stays off the scan path. The camera
          // decodes only those (the others are still recorded: the raw observer sees
          // every frame; counted in the camera's frames_not_decoded).
          auto r = camera->read_frame(slot.image, timeout_ns, next_segment_ns);
          if (!r || !*r) return r;
          if (slot.image.stamp_ns < next_segment_ns) {  // a camera that decoded it anyway
            frames_skipped_.fetch_add(1, std::memory_order_relaxed);
            return false;
          }
          next_segment_ns = std::max(next_segment_ns + segment_period_ns, slot.image.stamp_ns);
          slot.segmented = segmenter->segment(slot.image, params, slot.segments).has_value();
          if (!slot.segmented) return false;  // cannot happen for a valid frame; not handed on
          frames_segmented_.fetch_add(1, std::memory_order_relaxed);
          return queues_.frames.publish();
        },
        *wake_, config_.realtime.camera, config_.realtime.enabled);
  }
  return {};
}

void CompositionRoot::stop_devices() noexcept {
  laser_thread_.stop();
  camera_thread_.stop();
  if (backends_.laser && laser_started_) backends_.laser->stop();
  if (backends_.camera && camera_started_) backends_.camera->stop();
  if (backends_.tilt) backends_.tilt->stop();
  laser_started_ = camera_started_ = false;
}

}  // namespace footing::daemon
