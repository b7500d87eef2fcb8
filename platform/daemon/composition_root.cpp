// CompositionRoot, part 1: build() and the loop (run, run_cycle). Part 2
// (composition_devices.cpp) sets up the pipeline and the devices; a replay is a
// ReplaySource (replay_source.cpp) in place of the devices. Part 3
// (composition_report.cpp) has the log lines, the overlay and the figures.
#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <charconv>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "composition_detail.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/can_monitor.hpp"
#include "footing/daemon/device_factory.hpp"
#include "footing/hal/hokuyo/hokuyo_scanner.hpp"
#include "footing/hal/sim_can/sim_can_bus.hpp"
#include "footing/platform/image_io.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace footing::daemon {

using platform::LogLevel;
using namespace detail;

CompositionRoot::CompositionRoot(const platform::DaemonConfig& config, const Clock& clock,
                                 platform::Logger& log)
    : config_(config), clock_(clock), log_(log), queues_(config, kUtm30lxStepCount) {
  // The loop runs at the faster of the two CAN rates; the pipeline sends the heartbeat
  // every 1/heartbeat_hz on the cycle at or after it is due.
  period_ns_ = period_from_hz(std::max(config.can.heartbeat_hz, config.can.terrain_hz));
}

CompositionRoot::~CompositionRoot() {
  if (live_) log_.set_tap(nullptr);  // before the live view goes
}

Result<std::unique_ptr<CompositionRoot>> CompositionRoot::build(const platform::DaemonConfig& config,
                                                                const Clock& clock, platform::Logger& log,
                                                                RunOptions options) {
  std::unique_ptr<CompositionRoot> root(new CompositionRoot(config, clock, log));

  // A recording that cannot be replayed is refused first, before seconds of set-up.
  if (!options.replay_dir.empty()) {
    auto source = ReplaySource::open(options.replay_dir, options.replay_speed, log);
    if (!source) return fail(source.error());
    root->replay_ = std::move(*source);
  }

  // CAN: the heartbeat goes out from the first cycle, whatever the sensors do.
  {
    // A replay's frames carry the recorded time, so the gait selector listening on a
    // simulated bus decides on the same clock as it did live.
    const Clock& bus_clock = root->replay_ ? root->replay_->clock() : clock;
    CanDevice can = make_can(config.can, bus_clock);
    root->sim_can_wire_ = std::move(can.wire);
    root->backends_.can = std::move(can.bus);
  }
  if (auto s = root->backends_.can->open(); !s) {
    FOOTING_LOG(log, LogLevel::error, "can.open", "cannot open the CAN bus",
                {"interface", config.can.interface}, {"backend", to_string(config.can.backend)},
                {"error", to_string(s.error())});
    return fail(s.error());
  }
  root->can_sink_ = std::make_unique<ObservedCanSink>(*root->backends_.can, root->observer_);
  root->sink_ = root->can_sink_.get();
  if (config.can.backend == platform::Backend::sim && config.sim.monitor) {
    root->monitor_ = std::make_unique<CanMonitor>(*root->sim_can_wire_, log);
  }
  root->overlay_png_ = options.overlay_png;
  if (!options.replay_dir.empty()) options.devices = Devices::pipeline;  // a replay never starts devices
  if (auto s = root->build_pipeline(options); !s) {
    FOOTING_LOG(log, LogLevel::error, "pipeline.build", "cannot build the terrain pipeline",
                {"why", s.error().message.c_str()}, {"error", to_string(s.error().code)});
    return fail(s.error().code);
  }

  // The live view, when configured: before the devices, so their start-up lines reach it.
  if (config.live_view.enabled) {
    if (auto s = root->start_live_view(); !s) {
      FOOTING_LOG(log, LogLevel::error, "live_view.start", "cannot start the live view",
                  {"why", s.error().message.c_str()}, {"error", to_string(s.error().code)});
      return fail(s.error().code);
    }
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
  if (root->replay_) {
    if (auto s = root->start_replay(); !s) return fail(s.error().code);
  } else if (options.devices == Devices::live) {
    if (auto s = root->build_devices(); !s) {
      FOOTING_LOG(log, LogLevel::error, "devices.build", "cannot set up the devices",
                  {"why", s.error().message.c_str()}, {"error", to_string(s.error().code)});
      return fail(s.error().code);
    }
    if (auto s = root->start_devices(); !s) {
      FOOTING_LOG(log, LogLevel::error, "devices.start", "cannot start the devices",
                  {"why", s.error().message.c_str()}, {"error", to_string(s.error().code)});
      return fail(s.error().code);
    }
  }
  return root;
}

Detailed<void> CompositionRoot::start_live_view() {
  auto live =
      LivePublisher::start(config_.live_view, *pipeline_, config_.camera.width, config_.camera.height);
  if (!live) return std::unexpected(live.error());
  live_ = std::move(*live);
  live_can_tap_ = std::make_unique<LiveCanTap>(*can_sink_, *live_);
  sink_ = live_can_tap_.get();
  log_.set_tap(live_.get());
  FOOTING_LOG(log_, LogLevel::info, "live_view.start", "Foxglove WebSocket live view",
              {"address", config_.live_view.bind_address.c_str()}, {"port", live_->port()},
              {"channels", live_->server().channel_count()}, {"token", !config_.live_view.token.empty()},
              {"max_rate_hz", config_.live_view.max_rate_hz});
  return {};
}

// The replay stands in for the devices: it fills the acquisition queues and the index
// line the loop taps; the simulated world takes its time origin from the recording.
Detailed<void> CompositionRoot::start_replay() {
  auto on_annotation = [this](std::string_view text) {
    if (!sim_ || !text.starts_with(kSimWorldStartNote)) return;
    Nanoseconds t0 = 0;
    const std::string_view digits = text.substr(kSimWorldStartNote.size());
    if (std::from_chars(digits.data(), digits.data() + digits.size(), t0).ec == std::errc{}) {
      sim_->set_world_start_ns(t0);
    }
  };
  if (auto s = replay_->start(queues_, hokuyo_config(config_.laser), on_annotation); !s) {
    return fail(s.error(), "the laser window does not fit the sensor");
  }
  index_tap_ = std::make_unique<IndexTap>(replay_->index_line());
  return {};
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

void CompositionRoot::process_scan(const LaserScan& scan, Nanoseconds t) noexcept {
  ++counters_.scans_consumed;
  const onboard_core::LineResult line = pipeline_->on_scan(scan);
  if (observer_ != nullptr) observer_->on_scan(scan, line, t);
  if (live_) live_->on_scan(scan, line);
  pipeline_->on_can(backends_.can->counters(), backends_.can->state());
  pipeline_->poll(t, *sink_, /*zones_now=*/true);
  if (!replay_ && !scan.steps.empty()) {
    // From the scan's last step to its TerrainZones frame handed to the CAN backend.
    const Nanoseconds lat = clock_.now_ns() - scan.step_stamp_ns(scan.steps.size() - 1);
    latency_.add(lat);
    pipeline_->set_latency_ms(static_cast<std::uint16_t>(std::clamp<Nanoseconds>(lat / kNsPerMs, 0, 65535)));
  }
}

Nanoseconds CompositionRoot::pipeline_now_ns(Nanoseconds host_now_ns) const noexcept {
  return replay_ ? replay_->now_ns() : host_now_ns;
}

// What the sources queued, in the order the pipeline needs it: index edges (they place
// the scans in time), every scan in order, the newest frame.
void CompositionRoot::consume_inputs(Nanoseconds t) noexcept {
  if (live_) live_->set_time(t);
  if (index_tap_) {
    if (backends_.tilt) {
      (void)backends_.tilt->poll();  // reads the index line through the tap, drives the servo
    } else {
      (void)index_tap_->pump();
    }
    index_tap_->drain([this](const hal::GpioEvent& ev) { on_index_edge(ev); });
  }
  while (const LaserScan* scan = queues_.scans.consume()) process_scan(*scan, t);
  queues_.scans.release();
  if (const CameraFrame* frame = queues_.frames.consume_latest()) {
    ++counters_.frames_consumed;
    pipeline_->on_image(frame->image, frame->segmented ? &frame->segments : nullptr);
    last_image_ = &frame->image;
    if (observer_ != nullptr) observer_->on_image(frame->image, t);
    if (live_) live_->on_image(frame->image);  // copies what it keeps: the slot goes back next cycle
  }
}

void CompositionRoot::run_cycle(Nanoseconds now_ns) noexcept {
  ++counters_.cycles;
  if (replay_) {
    // A replay queues its due records here, on the loop's thread, one at a time: each is
    // consumed before the next, in recorded order, and the gait selector listening on the
    // bus sees the frames after each record.
    replay_->feed(
        now_ns, [this](Nanoseconds t) { consume_inputs(t); },
        [this](Nanoseconds t) {
          if (monitor_) monitor_->poll(t);
        });
  }
  const Nanoseconds t = pipeline_now_ns(now_ns);
  consume_inputs(t);  // live: what the acquisition threads queued since the last cycle
  report_losses();
  // The heartbeat is always built and sent, whatever the sensors do: the pipeline sends
  // PerceptionStatus at heartbeat_hz (and the zones at terrain_hz) when due.
  pipeline_->poll(t, *sink_);
  if (live_) live_->on_cycle(*pipeline_, counters_.cycles, counters_.cycle_overruns);
  log_transitions();
  if (monitor_ && !replay_) monitor_->poll(now_ns);  // a replay polls it after each record
}

// What was lost before the pipeline (the heartbeat reports the totals) and the bus's state.
void CompositionRoot::report_losses() noexcept {
  const std::uint64_t dropped_scans = queues_.scans.overruns() +
                                      (hokuyo_ != nullptr ? hokuyo_->counters().scans_dropped : 0) +
                                      (replay_ ? replay_->scans_dropped() : 0);
  const hal::CameraCounters cam = backends_.camera ? backends_.camera->counters() : hal::CameraCounters{};
  const std::uint64_t dropped_frames = queues_.frames.overruns() + queues_.frames.discarded() +
                                       cam.frames_dropped + cam.decode_errors +
                                       (replay_ ? replay_->counters().frames_refused : 0);
  pipeline_->set_dropped_totals(dropped_scans, dropped_frames);
  pipeline_->on_can(backends_.can->counters(), backends_.can->state());
}

// The loop: a cycle every period (woken early when a device queued data), until a stop
// signal or the end of a replay; then the summary lines and the exit status.
int CompositionRoot::run(platform::StopSignals& stop, platform::SdNotifier& notify) {
  log_ready(notify);
  const bool flat_out = replay_ && replay_->flat_out();  // --speed 0: no waiting
  int status = 0;
  Nanoseconds next = clock_.now_ns();  // when the next periodic cycle is due
  while (!replay_finished()) {
    auto stopping =
        stop.wait(flat_out ? 0 : std::max<Nanoseconds>(0, next - clock_.now_ns()), wake_ ? wake_->fd() : -1);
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
    next = next_cycle_ns(next, t);
  }
  (void)notify.stopping();
  stop_devices();
  if (replay_finished() && !replay_->report_outcome()) status = 1;  // empty or damaged
  log_stop(stop.stop_signal());
  return status;
}

// One period after `next`; a cycle that started a whole period late is counted and
// logged, and the schedule restarts from now (no burst of catch-up cycles).
Nanoseconds CompositionRoot::next_cycle_ns(Nanoseconds next, Nanoseconds now) noexcept {
  next += period_ns_;
  if (next <= now - period_ns_) {
    ++counters_.cycle_overruns;
    FOOTING_LOG(log_, LogLevel::warn, "daemon.overrun", "cycle started late",
                {"late_ms", (now - next) / kNsPerMs}, {"overruns", counters_.cycle_overruns});
    next = now + period_ns_;
  }
  return next;
}

}  // namespace footing::daemon
