// CompositionRoot, part 1: build(), the loop (run, run_cycle), the health and CAN
// transition log lines, the stop summary and the overlay. Part 2
// (composition_devices.cpp) sets up the pipeline and the devices, part 3
// (composition_replay.cpp) the replay.
#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "composition_detail.hpp"
#include "footing/daemon/can_monitor.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/sim_can/simulated_can_bus.hpp"
#include "footing/hal/socketcan/socketcan_bus.hpp"
#include "footing/platform/image_io.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace footing::daemon {

using platform::LogLevel;
using namespace detail;

namespace {

const char* signal_name(int sig) noexcept {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "none";
  }
}

}  // namespace

CompositionRoot::CompositionRoot(const platform::DaemonConfig& config, const Clock& clock,
                                 platform::Logger& log)
    : config_(config),
      clock_(clock),
      log_(log),
      scans_(static_cast<std::size_t>(config.queues.scans),
             [](std::size_t) {
               LaserScan s;
               s.steps.reserve(kLaserSteps);
               return s;
             }),
      frames_(static_cast<std::size_t>(config.queues.frames),
              [&config](std::size_t) {
                CameraFrame f;
                f.image.resize(config.camera.width, config.camera.height);
                f.segments.width = config.camera.width;
                f.segments.height = config.camera.height;
                f.segments.label.assign(static_cast<std::size_t>(config.camera.width) *
                                            static_cast<std::size_t>(config.camera.height),
                                        0U);
                return f;
              }) {
  // The loop runs at the faster of the two CAN rates; the pipeline sends the heartbeat
  // every 1/heartbeat_hz on the cycle at or after it is due.
  period_ns_ = period_from_hz(std::max(config.can.heartbeat_hz, config.can.terrain_hz));
}

CompositionRoot::~CompositionRoot() = default;

Result<std::unique_ptr<CompositionRoot>> CompositionRoot::build(const platform::DaemonConfig& config,
                                                                const Clock& clock, platform::Logger& log,
                                                                RunOptions options) {
  std::unique_ptr<CompositionRoot> root(new CompositionRoot(config, clock, log));

  // A recording that cannot be replayed is refused first, before seconds of set-up.
  if (!options.replay_dir.empty()) {
    auto r = platform::RecordReader::open(options.replay_dir);
    if (!r) {
      FOOTING_LOG(log, LogLevel::error, "replay.open", "cannot open the recording",
                  {"dir", options.replay_dir.c_str()}, {"error", to_string(r.error())});
      return fail(r.error());
    }
    if ((*r)->segment_count() == 0) {
      FOOTING_LOG(log, LogLevel::error, "replay.open",
                  "no segment file (footing-NNNNNNNNNNNN.frec) in the recording",
                  {"dir", options.replay_dir.c_str()});
      return fail(Error::invalid_argument);
    }
    if ((*r)->readable_segment_count() == 0) {
      for (const platform::SegmentReport& seg : (*r)->segments()) {
        FOOTING_LOG(log, LogLevel::error, "replay.segment", "segment file skipped whole",
                    {"file", seg.path.c_str()}, {"fault", platform::to_string(seg.fault)},
                    {"bytes", seg.file_bytes}, {"version", seg.version});
      }
      FOOTING_LOG(log, LogLevel::error, "replay.open", "no readable segment in the recording",
                  {"dir", options.replay_dir.c_str()}, {"segments", (*r)->segment_count()});
      return fail(Error::parse_error);
    }
    root->replay_ = std::move(*r);
    root->replay_dir_ = options.replay_dir;
  }

  // CAN: the heartbeat goes out from the first cycle, whatever the sensors do.
  if (config.can.backend == platform::Backend::sim) {
    // A replay's frames carry the recorded time, so the gait selector listening on the
    // bus decides on the same clock as it did live.
    const Clock& bus_clock =
        options.replay_dir.empty() ? clock : static_cast<const Clock&>(root->replay_clock_);
    root->sim_can_wire_ = std::make_unique<hal::SimulatedCanWire>(bus_clock);
    root->backends_.can = std::make_unique<hal::SimulatedCanBus>(*root->sim_can_wire_, 64);
  } else {
    hal::SocketCanConfig can_config;
    can_config.interface = config.can.interface;
    root->backends_.can = std::make_unique<hal::SocketCanBus>(std::move(can_config));
  }
  if (auto s = root->backends_.can->open(); !s) {
    FOOTING_LOG(log, LogLevel::error, "can.open", "cannot open the CAN bus",
                {"interface", config.can.interface}, {"backend", to_string(config.can.backend)},
                {"error", to_string(s.error())});
    return fail(s.error());
  }
  root->can_sink_ = std::make_unique<onboard_core::CanBusFrameSink>(*root->backends_.can);
  if (config.can.backend == platform::Backend::sim && config.sim.monitor) {
    root->monitor_ = std::make_unique<CanMonitor>(*root->sim_can_wire_, log);
  }
  root->overlay_png_ = options.overlay_png;
  std::string why;
  if (!options.replay_dir.empty()) options.devices = Devices::pipeline;  // a replay never starts devices
  if (auto s = root->build_pipeline(options, &why); !s) {
    FOOTING_LOG(log, LogLevel::error, "pipeline.build", "cannot build the terrain pipeline",
                {"why", why.c_str()}, {"error", to_string(s.error())});
    return fail(s.error());
  }

  const std::filesystem::path record_dir =
      !options.record_dir.empty() ? options.record_dir : config.record.dir;
  if (!record_dir.empty() && !options.replay_dir.empty()) return fail(Error::invalid_argument);
  if (!record_dir.empty()) {
    auto w = platform::RecordWriter::open({record_dir, config.record.max_bytes, config.record.segment_bytes});
    if (!w) {
      FOOTING_LOG(log, LogLevel::error, "record.open", "cannot open the recording directory",
                  {"dir", record_dir.c_str()}, {"error", to_string(w.error())});
      return fail(w.error());
    }
    const std::string note = "footingd " FOOTING_VERSION " config=" + options.config_name;
    (void)(*w)->write(platform::StreamId::annotation, clock.now_ns(),
                      std::as_bytes(std::span<const char>(note.data(), note.size())));
    root->recorder_ = std::make_unique<platform::Recorder>(std::move(*w));
    // Buffers: SCIP reads are fragments of at most a few KiB; a camera frame is at most
    // YUYV's 2 bytes per pixel plus its header; events are 16 bytes.
    const auto frame_bytes =
        static_cast<std::size_t>(config.camera.width) * static_cast<std::size_t>(config.camera.height) * 2U +
        sizeof(platform::CameraFramePayloadHeader);
    root->record_channels_.laser = &root->recorder_->add_channel(64, 16 * 1024);
    root->record_channels_.camera =
        &root->recorder_->add_channel(static_cast<std::size_t>(config.queues.frames) + 2U, frame_bytes);
    root->record_channels_.events = &root->recorder_->add_channel(256, 64);
    root->recorder_->start();
    root->camera_tap_ = std::make_unique<CameraRecordTap>(*root->record_channels_.camera);
    FOOTING_LOG(log, LogLevel::info, "record.start", "recording raw streams", {"dir", record_dir.c_str()},
                {"max_bytes", config.record.max_bytes}, {"segment_bytes", config.record.segment_bytes});
  }
  if (!options.replay_dir.empty()) {
    root->replay_speed_ = options.replay_speed;
    FOOTING_LOG(log, LogLevel::info, "replay.start", "replaying a recording",
                {"dir", options.replay_dir.c_str()}, {"segments", root->replay_->segment_count()},
                {"bad_segments", root->replay_->counters().bad_segments}, {"speed", options.replay_speed});
    {
      // The same driver decodes the recorded bytes, in listen mode (no handshake).
      auto transport = std::make_unique<ReplayTransport>();
      root->replay_transport_ = transport.get();
      root->replay_scanner_ = std::make_unique<hal::hokuyo::HokuyoScanner>(
          std::move(transport), root->replay_clock_, hokuyo_config(config.laser));
      // A UTM-30LX until the recording's PP reply says otherwise.
      if (auto s = root->replay_scanner_->listen(hal::hokuyo::utm30lx_parameters()); !s) {
        FOOTING_LOG(log, LogLevel::error, "replay.laser", "the laser window does not fit the sensor",
                    {"error", to_string(s.error())});
        return fail(s.error());
      }
      root->replay_scan_.steps.reserve(kLaserSteps);
      root->replay_frame_.resize(config.camera.width, config.camera.height);
      root->replay_mjpeg_ = std::make_unique<hal::MjpegDecoder>();
    }
  } else if (options.devices == Devices::live) {
    if (auto s = root->build_devices(&why); !s) {
      FOOTING_LOG(log, LogLevel::error, "devices.build", "cannot set up the devices", {"why", why.c_str()},
                  {"error", to_string(s.error())});
      return fail(s.error());
    }
    if (auto s = root->start_devices(&why); !s) {
      FOOTING_LOG(log, LogLevel::error, "devices.start", "cannot start the devices", {"why", why.c_str()},
                  {"error", to_string(s.error())});
      return fail(s.error());
    }
  }
  return root;
}

Status CompositionRoot::write_overlay(const std::filesystem::path& file, std::string* error) const {
  if (last_image_ == nullptr) {
    if (error != nullptr) *error = "no camera image reached the pipeline";
    return fail(Error::not_connected);
  }
  const ImageRgb8& src = *last_image_;
  std::vector<TerrainClass> labels(static_cast<std::size_t>(src.width) *
                                   static_cast<std::size_t>(src.height));
  pipeline_->streaming().render(labels);
  ImageRgb8 out = src;
  // Half-tinted so the picture stays readable: the colours of docs/bench.md's overlays.
  static constexpr std::array<std::array<int, 3>, kTerrainClassCount> kTint = {
      {{0, 0, 0}, {40, 220, 40}, {250, 210, 40}, {235, 235, 235}, {40, 90, 250}}};
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      const TerrainClass c = labels[static_cast<std::size_t>(y) * static_cast<std::size_t>(src.width) +
                                    static_cast<std::size_t>(x)];
      std::uint8_t* p = out.pixel(x, y);
      if (c == TerrainClass::unknown) {  // darkened: what has no label stands out
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(p[k] / 3);
        continue;
      }
      const auto& t = kTint[static_cast<std::size_t>(c)];
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<std::uint8_t>((p[k] + t[static_cast<std::size_t>(k)]) / 2);
    }
  }
  if (auto w = platform::write_png(file.string(), out); !w) {
    if (error != nullptr) *error = w.error().message;
    return fail(Error::io_error);
  }
  return ok();
}

PipelineFigures CompositionRoot::figures() const noexcept {
  PipelineFigures f;
  f.scans = pipeline_->counters().scans;
  f.frames = pipeline_->counters().images;
  f.index_events = index_events_;
  f.latency_samples = latency_.count();
  f.latency_p50_ms = latency_.quantile_ms(0.50);
  f.latency_p99_ms = latency_.quantile_ms(0.99);
  f.latency_max_ms = latency_.max_ms();
  return f;
}

void CompositionRoot::on_index_edge(const hal::GpioEvent& ev) noexcept {
  if (ev.edge != hal::Edge::rising) return;
  ++index_events_;
  pipeline_->on_index_event(ev.stamp_ns);
  if (record_channels_.events != nullptr) {
    platform::GpioEventPayload p;
    p.line_role = platform::GpioLineRole::tilt_index;
    p.rising = 1;
    p.kernel_stamp_ns = ev.stamp_ns;
    (void)record_channels_.events->submit(platform::StreamId::gpio_event, ev.stamp_ns,
                                          std::as_bytes(std::span<const platform::GpioEventPayload>(&p, 1)));
  }
}

void CompositionRoot::process_scan(const LaserScan& scan, Nanoseconds t, bool live) noexcept {
  ++counters_.scans_consumed;
  (void)pipeline_->on_scan(scan);
  pipeline_->on_can(backends_.can->counters(), backends_.can->state());
  pipeline_->poll(t, *can_sink_, /*zones_now=*/true);
  if (live && !scan.steps.empty()) {
    // From the scan's last step to its TerrainZones frame handed to the CAN backend.
    const Nanoseconds lat = clock_.now_ns() - scan.step_stamp_ns(scan.steps.size() - 1);
    latency_.add(lat);
    pipeline_->set_latency_ms(static_cast<std::uint16_t>(std::clamp<Nanoseconds>(lat / kNsPerMs, 0, 65535)));
  }
}

Nanoseconds CompositionRoot::pipeline_now_ns(Nanoseconds host_now_ns) const noexcept {
  return replay_ ? replay_now_ns_ : host_now_ns;
}

void CompositionRoot::run_cycle(Nanoseconds now_ns) noexcept {
  ++counters_.cycles;
  if (replay_) deliver_replay(now_ns);
  const Nanoseconds t = pipeline_now_ns(now_ns);

  if (index_tap_) {
    if (backends_.tilt) {
      (void)backends_.tilt->poll();  // reads the index line through the tap, drives the servo
    } else {
      (void)index_tap_->pump();
    }
    index_tap_->drain([this](const hal::GpioEvent& ev) { on_index_edge(ev); });
  }
  // Every scan, in order: each line is evidence for the segments it hits.
  while (const LaserScan* scan = scans_.consume()) process_scan(*scan, t, /*live=*/true);
  scans_.release();
  if (const CameraFrame* frame = frames_.consume_latest()) {
    ++counters_.frames_consumed;
    pipeline_->on_image(frame->image, frame->segmented ? &frame->segments : nullptr);
    last_image_ = &frame->image;
  }
  const std::uint64_t dropped_scans = scans_.overruns() +
                                      (hokuyo_ != nullptr ? hokuyo_->counters().scans_dropped : 0) +
                                      (replay_scanner_ ? replay_scanner_->counters().scans_dropped : 0);
  const hal::CameraCounters cam = backends_.camera ? backends_.camera->counters() : hal::CameraCounters{};
  const std::uint64_t dropped_frames = frames_.overruns() + frames_.discarded() + cam.frames_dropped +
                                       cam.decode_errors + replay_frame_errors_;
  pipeline_->set_dropped_totals(dropped_scans, dropped_frames);
  pipeline_->on_can(backends_.can->counters(), backends_.can->state());
  // The heartbeat is always built and sent, whatever the sensors do: the pipeline sends
  // PerceptionStatus at heartbeat_hz (and the zones at terrain_hz) when due.
  pipeline_->poll(t, *can_sink_);
  log_transitions();

  if (monitor_ && !replay_) monitor_->poll(now_ns);  // a replay polls it after each record
}

void CompositionRoot::log_transitions() noexcept {
  // Health is the pipeline's (the heartbeat's source): laser and camera losses and
  // recoveries, and the perception mode, each logged once when it changes.
  const platform::HealthStatus& h = pipeline_->health();
  const bool first = !health_reported_;
  if (!first && h.laser_ok != reported_health_.laser_ok) {
    if (h.laser_ok) {
      FOOTING_LOG(log_, LogLevel::info, "health.laser", "laser recovered", {"losses", h.laser_losses});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "health.laser", "laser lost: labels are unknown",
                  {"timeout_ms", config_.health.laser_timeout_ms}, {"losses", h.laser_losses});
    }
  }
  if (!first && h.camera_ok != reported_health_.camera_ok) {
    if (h.camera_ok) {
      FOOTING_LOG(log_, LogLevel::info, "health.camera", "camera recovered", {"losses", h.camera_losses});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "health.camera", "camera lost: laser-only segmentation, degraded",
                  {"timeout_ms", config_.health.camera_timeout_ms}, {"losses", h.camera_losses});
    }
  }
  if (first || h.mode != reported_health_.mode) {
    FOOTING_LOG(log_, LogLevel::info, "health.mode", "perception mode", {"mode", to_string(h.mode)},
                {"degraded", h.degraded});
  }
  // CAN as the heartbeat reports it: refused frames and bus errors (degraded), bus-off
  // (fault); frames refused in between are counted, never dropped silently.
  const loco::Health can = pipeline_->last_status().can;
  if (!first && can != reported_can_) {
    const auto& pc = pipeline_->counters();
    const hal::CanCounters bus = backends_.can->counters();
    if (can == loco::Health::ok) {
      FOOTING_LOG(log_, LogLevel::info, "can.health", "CAN healthy again",
                  {"frames_failed", pc.frames_failed}, {"tx_dropped", bus.tx_dropped},
                  {"bus_off", bus.bus_off});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "can.health", "CAN trouble: frames refused or bus errors",
                  {"health", loco::to_string(can)}, {"frames_failed", pc.frames_failed},
                  {"tx_dropped", bus.tx_dropped}, {"error_frames", bus.error_frames},
                  {"bus_off", bus.bus_off});
    }
  }
  reported_health_ = h;
  reported_can_ = can;
  health_reported_ = true;
}

int CompositionRoot::run(platform::StopSignals& stop, platform::SdNotifier& notify) {
  if (!notify.ready()) {
    FOOTING_LOG(log_, LogLevel::warn, "daemon.notify", "sd_notify READY=1 failed",
                {"errors", notify.errors()});
  }
  FOOTING_LOG(log_, LogLevel::info, "daemon.ready", "footingd running", {"version", FOOTING_VERSION},
              {"period_ms", static_cast<double>(period_ns_) / static_cast<double>(kNsPerMs)},
              {"watchdog_ms", notify.watchdog_timeout_ns() / kNsPerMs}, {"replay", replay_ != nullptr},
              {"record", recorder_ != nullptr});
  int status = 0;
  Nanoseconds next = clock_.now_ns();
  for (;;) {
    const Nanoseconds now = clock_.now_ns();
    const bool flat_out = replay_ && !(replay_speed_ > 0.0);
    auto stopping = stop.wait(flat_out ? 0 : std::max<Nanoseconds>(0, next - now), wake_ ? wake_->fd() : -1);
    if (!stopping) {
      ++counters_.wait_errors;
      FOOTING_LOG(log_, LogLevel::error, "daemon.wait", "the stop-signal wait failed; stopping",
                  {"error", to_string(stopping.error())});
      status = 1;
      break;
    }
    if (*stopping) break;
    const Nanoseconds t = clock_.now_ns();
    if (!flat_out && t < next) {
      // Woken early by new data: process it now (the scan's latency counts), keep the
      // periodic schedule for the rest.
      if (wake_) run_cycle(t);
      continue;
    }
    run_cycle(t);
    (void)notify.kick_watchdog(t);
    next += period_ns_;
    if (next <= t - period_ns_) {
      ++counters_.cycle_overruns;
      FOOTING_LOG(log_, LogLevel::warn, "daemon.overrun", "cycle started late",
                  {"late_ms", (t - next) / kNsPerMs}, {"overruns", counters_.cycle_overruns});
      next = t + period_ns_;
    }
    if (replay_finished_) break;
  }
  (void)notify.stopping();
  stop_devices();
  if (replay_finished_ && replay_->counters().records == 0) {
    FOOTING_LOG(log_, LogLevel::error, "replay.empty", "no good record in the recording",
                {"dir", replay_dir_.c_str()});
    status = 1;
  } else if (replay_finished_ && replay_damaged()) {
    // The pipeline saw what was good; the exit status says the recording was not whole.
    FOOTING_LOG(log_, LogLevel::error, "replay.damaged",
                "parts of the recording were refused (replay.segment, replay.refused above)",
                {"dir", replay_dir_.c_str()});
    status = 1;
  }
  {
    const PipelineFigures f = figures();
    const auto& pc = pipeline_->counters();
    FOOTING_LOG(log_, LogLevel::info, "pipeline.summary", "terrain pipeline", {"scans", pc.scans},
                {"scans_without_tilt", pc.scans_without_tilt}, {"images", pc.images}, {"points", pc.points},
                {"labelled", pc.points_labelled},
                {"images_segmented_by_camera_thread", frames_segmented_.load()},
                {"camera_frames_not_segmented", frames_skipped_.load()}, {"frames_sent", pc.frames_sent},
                {"frames_failed", pc.frames_failed}, {"latency_p50_ms", f.latency_p50_ms},
                {"latency_p99_ms", f.latency_p99_ms}, {"latency_max_ms", f.latency_max_ms});
  }
  if (monitor_) {
    monitor_->poll(pipeline_now_ns(clock_.now_ns()));
    FOOTING_LOG(log_, LogLevel::info, "can.digest", "frames seen by the gait selector",
                {"frames", monitor_->frames()}, {"fnv1a", monitor_->digest()},
                {"gait_switches", monitor_->gait_switches()});
  }
  if (!overlay_png_.empty()) {
    std::string why;
    if (auto s = write_overlay(overlay_png_, &why); s) {
      FOOTING_LOG(log_, LogLevel::info, "overlay.written", "terrain labels over the last image",
                  {"file", overlay_png_.c_str()});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "overlay.failed", "no overlay written",
                  {"file", overlay_png_.c_str()}, {"why", why.c_str()});
    }
  }
  FOOTING_LOG(log_, LogLevel::info, "daemon.stopping", "footingd stopping",
              {"signal", signal_name(stop.stop_signal())}, {"cycles", counters_.cycles},
              {"heartbeats", pipeline_->counters().status_built}, {"overruns", counters_.cycle_overruns},
              {"replay_records", counters_.replay_records});
  if (recorder_) {
    recorder_->stop();
    FOOTING_LOG(log_, LogLevel::info, "record.stop", "recording closed", {"records", recorder_->written()},
                {"write_errors", recorder_->write_errors()},
                {"segments_deleted", recorder_->writer().counters().segments_deleted},
                {"dropped_laser", record_channels_.laser->dropped()},
                {"dropped_camera", record_channels_.camera->dropped() + camera_tap_->oversized()},
                {"dropped_events", record_channels_.events->dropped()});
  }
  return status;
}

}  // namespace footing::daemon
