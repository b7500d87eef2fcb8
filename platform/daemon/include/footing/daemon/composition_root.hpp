// footingd's composition root: the one place that builds everything from the
// configuration and runs the loop. Application code never asks "am I simulated?": the
// backends are chosen here, once.
//
// It wires the configured backends (Linux or simulated) for the laser, the tilt unit,
// the camera and CAN into the terrain pipeline (platform/onboard_core, the code the HIL
// bench judges), with record taps on the raw streams. With --replay, a ReplaySource
// (replay_source.hpp) stands in for the devices and their threads: it fills the same
// queues from the recording, and the loop is the same.
//
// Threads: one acquisition thread per device (laser, camera) publishing into an
// SpscPool (AcquisitionQueues) and waking the loop; the loop thread (run()) takes every
// queued scan in order and the newest frame, feeds the pipeline and publishes on CAN:
// TerrainZones and TerrainChange after every scan and at can.terrain_hz, PerceptionStatus (the
// heartbeat) at can.heartbeat_hz whatever the sensors do. Every frame on the bus is the
// pipeline's (its one producer of PerceptionStatus); the root only logs what the
// pipeline's health and heartbeat say.
//
// Lifecycle: build() allocates everything (pools sized from `queues.*`, images at the
// camera's size); run_cycle() then allocates nothing, throws nothing and never blocks;
// run() blocks only in the stop-signal wait, which has a timeout (the cycle period).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/acquisition_queues.hpp"
#include "footing/daemon/acquisition_thread.hpp"
#include "footing/daemon/index_tap.hpp"
#include "footing/daemon/latency_histogram.hpp"
#include "footing/daemon/live_publisher.hpp"
#include "footing/daemon/loop_observer.hpp"
#include "footing/daemon/replay_source.hpp"
#include "footing/daemon/stream_taps.hpp"
#include "footing/hal/camera.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/hal/laser_scanner.hpp"
#include "footing/hal/tilt_unit.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/health.hpp"
#include "footing/platform/log.hpp"
#include "footing/platform/realtime_signals.hpp"
#include "footing/platform/record.hpp"
#include "footing/platform/record_queue.hpp"
#include "footing/platform/sd_notify.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace footing::hal {
class SimCanWire;
namespace hokuyo {
class HokuyoScanner;
}
}  // namespace footing::hal

namespace footing::daemon {

class SimDevices;

// The configured devices. Null until their backends are wired (see docs/daemon.md).
struct Backends {
  std::unique_ptr<hal::LaserScanner> laser;
  std::unique_ptr<hal::TiltUnit> tilt;
  std::unique_ptr<hal::Camera> camera;
  std::unique_ptr<hal::CanBus> can;
};

struct LoopCounters {
  std::uint64_t cycles = 0;
  std::uint64_t cycle_overruns = 0;   // cycles that started a full period late
  std::uint64_t wait_errors = 0;      // the stop-signal wait failed
  std::uint64_t scans_consumed = 0;
  std::uint64_t frames_consumed = 0;
};

// Where the acquisition threads hand their raw reads for --record (null: not recording).
struct RecordChannels {
  platform::RecordChannel* laser = nullptr;   // scip_bytes, one channel per producer thread
  platform::RecordChannel* camera = nullptr;  // camera_frame
  platform::RecordChannel* events = nullptr;  // gpio_event, tilt_event (the loop thread)
};

// How much build() wires. Both run the same pipeline, health and CAN path.
enum class Devices : std::uint8_t {
  pipeline,  // CAN and the terrain pipeline (model, geometry), no devices: tests feed the
             // queues and on_index_edge(); a replay feeds them from the recording
  live,      // also the configured devices and their acquisition threads (footingd)
};

struct RunOptions {
  std::filesystem::path record_dir{};   // --record (else record.dir); empty: not recording
  std::filesystem::path replay_dir{};   // --replay; empty: live devices
  double replay_speed = 1.0;            // 0: as fast as possible
  std::string config_name{};            // for the recording's annotation
  Devices devices = Devices::pipeline;  // footingd: live (a replay never starts devices)
  std::filesystem::path overlay_png{};  // written at the end of run()
};

// Scan-to-CAN latency and the pipeline's figures, for the benchmark and the stop line.
struct PipelineFigures {
  std::uint64_t scans = 0;
  std::uint64_t frames = 0;
  std::uint64_t index_events = 0;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  std::uint64_t latency_samples = 0;
};

class CompositionRoot {
 public:
  // Builds from a validated configuration. `clock` is the host's clock (a
  // SimClock in tests); `log` must outlive the root. Error::io_error when the
  // recording or the replay directory cannot be opened.
  static Result<std::unique_ptr<CompositionRoot>> build(const platform::DaemonConfig& config,
                                                        const Clock& clock, platform::Logger& log,
                                                        RunOptions options);
  ~CompositionRoot();
  CompositionRoot(const CompositionRoot&) = delete;
  CompositionRoot& operator=(const CompositionRoot&) = delete;

  // Runs cycles every period_ns() until SIGINT/SIGTERM (or the end of a replay), with
  // READY=1 first and STOPPING=1 last. Returns the process exit status.
  int run(platform::StopSignals& stop, platform::SdNotifier& notify);

  // One cycle at host time now_ns: lets a replay deliver its due records, consumes every
  // queued scan and the newest frame, lets the pipeline send what is due (the heartbeat at
  // heartbeat_hz) and logs the health and CAN transitions it reports.
  // No allocation, no exceptions, no blocking.
  void run_cycle(Nanoseconds now_ns) noexcept;

  [[nodiscard]] Nanoseconds period_ns() const noexcept { return period_ns_; }
  // Tells `observer` (null: nobody) of every scan, image and CAN frame from now on
  // (loop_observer.hpp). It must outlive the root or be reset first.
  void set_observer(LoopObserver* observer) noexcept { observer_ = observer; }
  // Producer side of the acquisition queues (the acquisition threads', or a test's).
  platform::SpscPool<LaserScan>& scans() noexcept { return queues_.scans; }
  platform::SpscPool<CameraFrame>& frames() noexcept { return queues_.frames; }
  // A rising edge of the tilt index switch (the loop's tap, the replay, or a test's).
  void on_index_edge(const hal::GpioEvent& ev) noexcept;
  // The pipeline's health as of its last evaluation (the heartbeat's source).
  [[nodiscard]] const platform::HealthStatus& health() const noexcept { return pipeline_->health(); }
  [[nodiscard]] const LoopCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool replaying() const noexcept { return replay_ != nullptr; }
  [[nodiscard]] bool replay_finished() const noexcept { return replay_ && replay_->finished(); }
  // The replay (its counters and refusals), or null when the devices are live.
  [[nodiscard]] const ReplaySource* replay() const noexcept { return replay_.get(); }
  // The time the pipeline sees: the host clock live, the recorded stamps in replay.
  [[nodiscard]] Nanoseconds pipeline_now_ns(Nanoseconds host_now_ns) const noexcept;
  // The CAN backend (always present) and, with `can.backend: sim`, the simulated wire it
  // is on (tests attach a listening node to it; null for linux).
  [[nodiscard]] hal::CanBus& can_bus() noexcept { return *backends_.can; }
  [[nodiscard]] hal::SimCanWire* sim_can_wire() noexcept { return sim_can_wire_.get(); }
  [[nodiscard]] const RecordChannels& record_channels() const noexcept { return record_channels_; }
  [[nodiscard]] platform::Recorder* recorder() noexcept { return recorder_.get(); }
  // The terrain pipeline (never null after build()).
  [[nodiscard]] const onboard_core::TerrainPipeline* pipeline() const noexcept { return pipeline_.get(); }
  [[nodiscard]] PipelineFigures figures() const noexcept;
  // The live view (config live_view.enabled), else null.
  [[nodiscard]] const LivePublisher* live_view() const noexcept { return live_.get(); }
  // Stops the acquisition threads (run() does at its end; idempotent).
  void stop_devices() noexcept;
  // The newest image given to the pipeline (null before the first).
  [[nodiscard]] const ImageRgb8* last_image() const noexcept { return last_image_; }
  // The last image with the terrain labels tinted over it (tint_terrain_labels, the one
  // terrain palette); nullopt before the first image. Allocates.
  [[nodiscard]] std::optional<ImageRgb8> overlay_image() const;
  // The same as a PNG for a reader: a title line above it and a legend strip of the
  // palette below it (frame_terrain_picture). Error when there is no image yet
  // (not_connected) or the file cannot be written (io_error), saying which.
  Detailed<void> write_overlay(const std::filesystem::path& file) const;

 private:
  CompositionRoot(const platform::DaemonConfig& config, const Clock& clock, platform::Logger& log);
  void consume_inputs(Nanoseconds t) noexcept;
  void process_scan(const LaserScan& scan, Nanoseconds t) noexcept;
  void report_losses() noexcept;
  Nanoseconds next_cycle_ns(Nanoseconds next, Nanoseconds now) noexcept;
  void log_ready(platform::SdNotifier& notify) noexcept;
  void log_transitions() noexcept;
  void log_stop(int signal);
  // Start-up steps; the error's message says what failed (logged as "why").
  Detailed<void> start_replay();
  Detailed<void> build_pipeline(const RunOptions& options);
  Detailed<void> build_devices();
  Detailed<void> start_devices();
  Detailed<void> start_live_view();
  void log_live_view_summary();

  platform::DaemonConfig config_;
  const Clock& clock_;
  platform::Logger& log_;
  std::unique_ptr<ReplaySource> replay_;  // --replay, else null; before the wire: its clock outlives it
  std::unique_ptr<hal::SimCanWire> sim_can_wire_;  // before backends_: outlives the bus
  Backends backends_;
  std::unique_ptr<ObservedCanSink> can_sink_;  // over backends_.can (footing-export observes it)
  LoopObserver* observer_ = nullptr;           // set_observer(); null: none
  std::unique_ptr<LivePublisher> live_;        // the live view, or null
  std::unique_ptr<LiveCanTap> live_can_tap_;   // can_sink_ tapped for the live view
  onboard_core::FrameSink* sink_ = nullptr;    // where the pipeline sends: can_sink_ or live_can_tap_
  AcquisitionQueues queues_;                   // filled by the acquisition threads, or by replay_
  LoopCounters counters_;
  Nanoseconds period_ns_ = 0;
  // What log_transitions() last reported (transitions are logged once, not per cycle).
  bool health_reported_ = false;
  platform::HealthStatus reported_health_{};
  loco::Health reported_can_ = loco::Health::ok;
  std::unique_ptr<platform::Recorder> recorder_;
  RecordChannels record_channels_;

  // The pipeline and what it needs.
  std::unique_ptr<SimDevices> sim_;  // the simulated devices (any backend sim), else null
  std::unique_ptr<class CanMonitor> monitor_;
  std::filesystem::path overlay_png_;
  const ImageRgb8* last_image_ = nullptr;  // the newest image given to the pipeline
  std::unique_ptr<intensity::IntensityModel> model_;
  std::unique_ptr<intensity::Classifier> classifier_;
  std::unique_ptr<geometry::CameraModel> camera_model_;
  std::unique_ptr<onboard_core::TerrainPipeline> pipeline_;
  LatencyHistogram latency_;
  std::uint64_t index_events_ = 0;
  // Live devices.
  std::unique_ptr<hal::GpioInput> index_line_;
  std::unique_ptr<IndexTap> index_tap_;
  std::unique_ptr<platform::WakeEvent> wake_;
  std::unique_ptr<CameraRecordTap> camera_tap_;
  AcquisitionThread laser_thread_;
  AcquisitionThread camera_thread_;
  std::unique_ptr<segmentation::FelzenszwalbSegmenter> camera_segmenter_;  // the camera thread's
  std::atomic<std::uint64_t> frames_segmented_{0};
  std::atomic<std::uint64_t> frames_skipped_{0};  // read, but past perception.segment_fps
  hal::hokuyo::HokuyoScanner* hokuyo_ = nullptr;  // backends_.laser, for its counters
  bool laser_started_ = false;                    // written by the laser thread, read after it joined
  bool camera_started_ = false;                   // same, camera thread
};

}  // namespace footing::daemon
