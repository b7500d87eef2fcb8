// CompositionRoot, part 2: the pipeline (model, geometry) and the devices, chosen from
// config.*.backend, and their acquisition threads. See composition_root.hpp.
#include "footing/daemon/composition_root.hpp"

#include <unistd.h>

#include <algorithm>
#include <string>
#include <vector>

#include "composition_detail.hpp"
#include "footing/daemon/device_geometry.hpp"
#include "footing/daemon/startup_inputs.hpp"
#include "footing/hal/gpio/gpiod_lines.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/tilt/sysfs_tilt_unit.hpp"
#include "footing/hal/v4l2/v4l2_camera.hpp"
#include "footing/intensity/classifier.hpp"

namespace footing::daemon {

using platform::LogLevel;
using namespace detail;

namespace {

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

}  // namespace

Status CompositionRoot::build_pipeline(const RunOptions& options, std::string* error) {
  // What comes from files is loaded by the code --check-config runs (startup_inputs.hpp).
  auto inputs = load_startup_inputs(config_, clock_.now_ns(), error);
  if (!inputs) return fail(inputs.error());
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
    auto m = sim_->train_model(config_.sim.training_per_material, error);
    if (!m) return fail(m.error());
    model_ = std::make_unique<intensity::IntensityModel>(std::move(*m));
    FOOTING_LOG(log_, LogLevel::info, "model.train", "no model_file: trained from the simulated scene",
                {"per_material", config_.sim.training_per_material},
                {"ms", static_cast<double>(clock_.now_ns() - t) / 1e6});
  }
  classifier_ = std::make_unique<intensity::Classifier>(*model_);
  auto cam = geometry::CameraModel::create(geometry.intrinsics);  // checked by load_startup_inputs
  if (!cam) return fail(cam.error());
  camera_model_ = std::make_unique<geometry::CameraModel>(*cam);

  onboard_core::TerrainPipelineConfig pc;
  pc.camera_from_robot = geometry.camera_from_robot;
  pc.laser_mount = geometry.laser_mount;
  pc.tilt = geometry.tilt;
  pc.streaming.max_points_per_line = kLaserSteps;
  pc.streaming.felzenszwalb = {static_cast<float>(config_.perception.felzenszwalb_sigma),
                               static_cast<float>(config_.perception.felzenszwalb_k),
                               config_.perception.felzenszwalb_min_size};
  // Live, the camera thread segments; a replay segments in the loop.
  pc.streaming.segment_images = !options.replay_dir.empty() || options.devices != Devices::live;
  pc.method = method_of(config_.perception.classifier);
  pc.health = config_.health;
  pc.camera_enabled =
      config_.camera.enabled && config_.perception.segmenter == platform::Segmenter::felzenszwalb;
  pc.can_base_id = static_cast<std::uint16_t>(config_.can.base_id);
  pc.zones_period_ns = period_from_hz(config_.can.terrain_hz);
  pc.status_period_ns = period_from_hz(config_.can.heartbeat_hz);
  const geometry::PoseSource* odometry = nullptr;
  if (sim_) odometry = &sim_->poses();
  pipeline_ = std::make_unique<onboard_core::TerrainPipeline>(pc, *camera_model_, *classifier_, odometry);
  return ok();
}

Status CompositionRoot::build_devices(std::string* error) {
  auto w = platform::WakeEvent::create();
  if (!w) {
    if (error != nullptr) *error = "eventfd failed";
    return fail(w.error());
  }
  wake_ = std::move(*w);
  std::string laser_device = config_.laser.device;
  if (config_.laser.backend == platform::Backend::sim) {
    std::string link = config_.sim.laser_link;
    if (link.empty()) link = "/tmp/footingd-sim-hokuyo-" + std::to_string(::getpid());
    if (auto s = sim_->serve_laser(link, clock_.now_ns()); !s) {
      if (error != nullptr) *error = "cannot serve the simulated Hokuyo on a pty at " + link;
      return s;
    }
    laser_device = link;
    FOOTING_LOG(log_, LogLevel::info, "sim.laser", "simulated Hokuyo on a pty", {"device", link.c_str()});
    if (record_channels_.events != nullptr) {
      // A replay needs the world's time origin to give the same poses (odometry).
      const std::string note = std::string(kSimWorldStartNote) + std::to_string(sim_->world_start_ns());
      (void)record_channels_.events->submit(platform::StreamId::annotation, clock_.now_ns(),
                                            std::as_bytes(std::span<const char>(note.data(), note.size())));
    }
  }
  std::unique_ptr<hal::hokuyo::ByteTransport> transport;
  if (config_.laser.backend == platform::Backend::linux_device && config_.laser.tcp) {
    transport = std::make_unique<hal::hokuyo::TcpTransport>(config_.laser.host, config_.laser.port);
  } else {
    transport = std::make_unique<hal::hokuyo::SerialTransport>(laser_device);
  }
  if (record_channels_.laser != nullptr) {
    transport = std::make_unique<RecordingTransport>(std::move(transport), *record_channels_.laser, clock_);
  }
  auto scanner = std::make_unique<hal::hokuyo::HokuyoScanner>(std::move(transport), clock_,
                                                              hokuyo_config(config_.laser));
  hokuyo_ = scanner.get();
  backends_.laser = std::move(scanner);

  // laser_only segmentation needs no camera at all.
  if (config_.camera.enabled && pipeline_->config().camera_enabled) {
    if (config_.camera.backend == platform::Backend::sim) {
      backends_.camera = sim_->make_camera(clock_, config_.camera, config_.sim.camera_source);
    } else {
      hal::V4l2CameraConfig vc;
      vc.device = config_.camera.device;
      vc.width_px = config_.camera.width;
      vc.height_px = config_.camera.height;
      vc.frame_rate_hz = config_.camera.fps;
      vc.formats = config_.camera.pixel_format == platform::PixelFormat::mjpeg
                       ? std::vector<hal::PixelFormat>{hal::PixelFormat::mjpeg, hal::PixelFormat::yuyv}
                       : std::vector<hal::PixelFormat>{hal::PixelFormat::yuyv, hal::PixelFormat::mjpeg};
      if (config_.camera.exposure_us > 0) {
        vc.auto_exposure = false;
        vc.exposure_100us = config_.camera.exposure_us / 100;
      }
      if (config_.camera.white_balance_k > 0) {
        vc.auto_white_balance = false;
        vc.white_balance_k = config_.camera.white_balance_k;
      }
      backends_.camera = std::make_unique<hal::V4l2Camera>(std::move(vc), clock_);
    }
    if (backends_.camera && camera_tap_) backends_.camera->set_raw_observer(camera_tap_.get());
  }

  if (config_.tilt.backend == platform::Backend::sim) {
    if (sim_) index_line_ = sim_->make_index_line(clock_);
    if (!index_line_) {
      if (error != nullptr) {
        *error = sim_devices_built_in() ? "the simulated tilt unit needs the simulated world"
                                        : "tilt.backend: sim needs the simulator, and this footingd was built "
                                          "without it (FOOTING_WITH_SIM=OFF)";
      }
      return fail(Error::unsupported);
    }
    index_tap_ = std::make_unique<IndexTap>(*index_line_);
  } else {
    auto line = std::make_unique<hal::gpio::GpiodInput>(hal::gpio::GpioLineConfig{
        config_.tilt.gpio_chip, std::to_string(config_.tilt.index_line), false, "footingd"});
    if (auto s = line->open(); !s) {
      if (error != nullptr)
        *error = "cannot open the tilt index line " + config_.tilt.gpio_chip + ":" +
                 std::to_string(config_.tilt.index_line);
      return s;
    }
    index_line_ = std::move(line);
    index_tap_ = std::make_unique<IndexTap>(*index_line_);
    hal::tilt::TiltConfig tc;
    tc.profile = pipeline_->config().tilt;  // the servo nods as the pipeline's model expects
    tc.pwm_chip = static_cast<unsigned>(config_.tilt.pwm_chip);
    tc.pwm_channel = static_cast<unsigned>(config_.tilt.pwm_channel);
    backends_.tilt = std::make_unique<hal::tilt::SysfsTiltUnit>(std::move(tc), *index_tap_, clock_);
  }
  return ok();
}

Status CompositionRoot::start_devices(std::string* error) {
  if (backends_.tilt) {
    if (auto s = backends_.tilt->start(); !s) {
      if (error != nullptr) *error = "the tilt servo did not start (PWM sysfs)";
      return s;
    }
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
        LaserScan& slot = scans_.producer_slot();
        auto r = laser->read_scan(slot, timeout_ns);
        if (!r || !*r) return r;
        return scans_.publish();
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
          CameraFrame& slot = frames_.producer_slot();
          auto r = camera->read_frame(slot.image, timeout_ns);
          if (!r || !*r) return r;
          // Every frame is read (the device's queue never overruns) but only
          // perception.segment_fps of them are segmented and handed on: Felzenszwalb
          // costs tens of ms a frame, and here it stays off the scan path.
          if (slot.image.stamp_ns < next_segment_ns) {
            frames_skipped_.fetch_add(1, std::memory_order_relaxed);
            return false;
          }
          next_segment_ns = std::max(next_segment_ns + segment_period_ns, slot.image.stamp_ns);
          slot.segmented = segmenter->segment(slot.image, params, slot.segments).has_value();
          if (!slot.segmented) return false;  // cannot happen for a valid frame; not handed on
          frames_segmented_.fetch_add(1, std::memory_order_relaxed);
          return frames_.publish();
        },
        *wake_, config_.realtime.camera, config_.realtime.enabled);
  }
  (void)error;
  return ok();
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
