#include "footing/daemon/composition_root.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <string>

#include "footing/hal/simulated_can_bus.hpp"
#include "footing/hal/socketcan_bus.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace footing::daemon {

using platform::LogLevel;

namespace {

constexpr std::size_t kLaserSteps = 1081;             // UTM-30LX steps 0..1080
constexpr std::size_t kMaxReplayRecordsPerCycle = 4096;  // keeps a fast replay's cycle bounded

Nanoseconds period_from_hz(double hz) noexcept {
  return static_cast<Nanoseconds>(std::llround(static_cast<double>(kNsPerS) / hz));
}

const char* signal_name(int sig) noexcept {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "none";
  }
}

}  // namespace

CompositionRoot::CompositionRoot(const platform::DaemonConfig& config, const Clock& clock, platform::Logger& log)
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
                ImageRgb8 img;
                img.resize(config.camera.width, config.camera.height);
                return img;
              }),
      health_(config.health, config.camera.enabled),
      transmitter_(static_cast<std::uint16_t>(config.can.base_id)) {
  // The loop runs at the faster of the two CAN rates; the heartbeat goes every
  // 1/heartbeat_hz on the cycle at or after it is due.
  period_ns_ = period_from_hz(std::max(config.can.heartbeat_hz, config.can.terrain_hz));
  heartbeat_period_ns_ = period_from_hz(config.can.heartbeat_hz);
}

CompositionRoot::~CompositionRoot() = default;

Result<std::unique_ptr<CompositionRoot>> CompositionRoot::build(const platform::DaemonConfig& config,
                                                                const Clock& clock, platform::Logger& log,
                                                                RunOptions options) {
  std::unique_ptr<CompositionRoot> root(new CompositionRoot(config, clock, log));

  // CAN: the heartbeat goes out from the first cycle, whatever the sensors do.
  if (config.can.backend == platform::Backend::sim) {
    root->sim_can_wire_ = std::make_unique<hal::SimulatedCanWire>(clock);
    root->backends_.can = std::make_unique<hal::SimulatedCanBus>(*root->sim_can_wire_, 64);
  } else {
    hal::SocketCanConfig can_config;
    can_config.interface = config.can.interface;
    root->backends_.can = std::make_unique<hal::SocketCanBus>(std::move(can_config));
  }
  if (auto s = root->backends_.can->open(); !s) {
    FOOTING_LOG(log, LogLevel::error, "can.open", "cannot open the CAN bus", {"interface", config.can.interface},
                {"backend", to_string(config.can.backend)}, {"error", to_string(s.error())});
    return fail(s.error());
  }
  // Laser, tilt and camera backends: chosen here from config.*.backend in the same way
  // once the pipeline is wired (docs/daemon.md). Until then their slots stay empty and
  // health reports no laser.

  const std::filesystem::path record_dir = !options.record_dir.empty() ? options.record_dir : config.record.dir;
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
    const auto frame_bytes = static_cast<std::size_t>(config.camera.width) *
                                 static_cast<std::size_t>(config.camera.height) * 2U +
                             sizeof(platform::CameraFramePayloadHeader);
    root->record_channels_.laser = &root->recorder_->add_channel(64, 16 * 1024);
    root->record_channels_.camera =
        &root->recorder_->add_channel(static_cast<std::size_t>(config.queues.frames) + 2U, frame_bytes);
    root->record_channels_.events = &root->recorder_->add_channel(256, 64);
    root->recorder_->start();
    FOOTING_LOG(log, LogLevel::info, "record.start", "recording raw streams", {"dir", record_dir.c_str()},
                {"max_bytes", config.record.max_bytes}, {"segment_bytes", config.record.segment_bytes});
  }
  if (!options.replay_dir.empty()) {
    auto r = platform::RecordReader::open(options.replay_dir);
    if (!r) {
      FOOTING_LOG(log, LogLevel::error, "replay.open", "cannot open the recording",
                  {"dir", options.replay_dir.c_str()}, {"error", to_string(r.error())});
      return fail(r.error());
    }
    root->replay_ = std::move(*r);
    root->replay_speed_ = options.replay_speed;
    FOOTING_LOG(log, LogLevel::info, "replay.start", "replaying a recording", {"dir", options.replay_dir.c_str()},
                {"segments", root->replay_->segment_count()}, {"speed", options.replay_speed});
  }
  return root;
}

Nanoseconds CompositionRoot::pipeline_now_ns(Nanoseconds host_now_ns) const noexcept {
  return replay_ ? replay_now_ns_ : host_now_ns;
}

void CompositionRoot::deliver_replay(Nanoseconds now_ns) noexcept {
  for (std::size_t n = 0; n < kMaxReplayRecordsPerCycle && !replay_finished_; ++n) {
    if (!replay_pending_) {
      auto more = replay_->next(replay_record_);
      if (!more || !*more) {
        replay_finished_ = true;
        const auto c = replay_->counters();
        FOOTING_LOG(log_, LogLevel::info, "replay.end", "end of the recording", {"records", c.records},
                    {"corrupt", c.corrupt}, {"truncated", c.truncated}, {"resyncs", c.resyncs},
                    {"read_error", !more.has_value()});
        return;
      }
      replay_pending_ = true;
      if (!replay_started_) {
        replay_started_ = true;
        replay_first_stamp_ns_ = replay_record_.stamp_ns;
        replay_start_ns_ = now_ns;
      }
    }
    const Nanoseconds due =
        platform::replay_due_ns(replay_first_stamp_ns_, replay_start_ns_, replay_record_.stamp_ns, replay_speed_);
    if (due > now_ns) return;
    replay_pending_ = false;
    // Pipeline time follows the recorded stamps, so results do not depend on the speed.
    replay_now_ns_ = std::max(replay_now_ns_, replay_record_.stamp_ns);
    ++counters_.replay_records;
    const auto id = static_cast<std::size_t>(replay_record_.stream);
    ++counters_.replay_by_stream[id < counters_.replay_by_stream.size() ? id : 0];
    // Once wired: scip_bytes -> the Hokuyo parser, camera_frame -> the frame decoder,
    // gpio/tilt events -> the tilt model, exactly as the live backends feed them.
  }
}

void CompositionRoot::run_cycle(Nanoseconds now_ns) noexcept {
  ++counters_.cycles;
  if (replay_) deliver_replay(now_ns);
  const Nanoseconds t = pipeline_now_ns(now_ns);

  if (const LaserScan* scan = scans_.consume_latest()) {
    ++counters_.scans_consumed;
    laser_seen_ = true;
    health_.on_laser_scan(scan->host_stamp_ns);
    // Pipeline slot: project with the tilt angle, segment, classify (perception/).
  }
  if (const ImageRgb8* frame = frames_.consume_latest()) {
    ++counters_.frames_consumed;
    camera_seen_ = true;
    health_.on_camera_frame(frame->stamp_ns);
  }
  health_.on_can(backends_.can->counters(), backends_.can->state());

  health_status_ = health_.evaluate(t);
  const platform::HealthStatus& h = health_status_;
  if (h.laser_changed) {
    if (h.laser_ok) {
      FOOTING_LOG(log_, LogLevel::info, "health.laser", "laser recovered", {"losses", h.laser_losses});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "health.laser", "laser lost: labels are unknown",
                  {"timeout_ms", config_.health.laser_timeout_ms}, {"losses", h.laser_losses});
    }
  }
  if (h.camera_changed) {
    if (h.camera_ok) {
      FOOTING_LOG(log_, LogLevel::info, "health.camera", "camera recovered", {"losses", h.camera_losses});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "health.camera", "camera lost: laser-only segmentation, degraded",
                  {"timeout_ms", config_.health.camera_timeout_ms}, {"losses", h.camera_losses});
    }
  }
  if (h.mode_changed) {
    FOOTING_LOG(log_, LogLevel::info, "health.mode", "perception mode", {"mode", to_string(h.mode)},
                {"degraded", h.degraded});
  }

  // The heartbeat is always built and sent, whatever the sensors do.
  if (counters_.heartbeats == 0 || t >= next_heartbeat_ns_) {
    heartbeat_.sequence += 1;
    heartbeat_.mode = h.mode;
    heartbeat_.degraded = h.degraded;
    heartbeat_.labels_unknown = h.labels_unknown;
    heartbeat_.can_bus_off = h.can_bus_off;
    heartbeat_.can_errors = h.can_errors;
    heartbeat_.stamp_ns = t;
    ++counters_.heartbeats;
    next_heartbeat_ns_ = (counters_.heartbeats == 1 ? t : next_heartbeat_ns_) + heartbeat_period_ns_;
    if (next_heartbeat_ns_ <= t) next_heartbeat_ns_ = t + heartbeat_period_ns_;
    send_heartbeat();
  }
}

loco::PerceptionStatus CompositionRoot::perception_status() const noexcept {
  const platform::HealthStatus& h = health_status_;
  loco::PerceptionStatus m;
  if (!laser_seen_) {
    m.state = loco::PerceptionState::starting;
  } else if (!h.laser_ok) {
    m.state = loco::PerceptionState::fault;  // labels unknown
  } else if (h.degraded) {
    m.state = loco::PerceptionState::degraded;
  } else {
    m.state = loco::PerceptionState::ok;
  }
  m.laser = h.laser_ok ? loco::Health::ok : (laser_seen_ ? loco::Health::fault : loco::Health::absent);
  m.camera = !config_.camera.enabled ? loco::Health::absent
             : h.camera_ok           ? loco::Health::ok
             : camera_seen_          ? loco::Health::fault
                                     : loco::Health::absent;
  m.tilt = backends_.tilt ? loco::Health::ok : loco::Health::absent;  // health once wired
  if (h.can_bus_off) {
    m.can = loco::Health::fault;
  } else if (backends_.can && backends_.can->state() != hal::CanBusState::error_active) {
    m.can = loco::Health::degraded;
  } else {
    m.can = loco::Health::ok;
  }
  m.processing_latency_ms = 0;  // set by the pipeline once wired
  m.dropped_laser_scans_total = static_cast<std::uint16_t>(scans_.overruns() % loco::kDroppedTotalModulo);
  m.dropped_camera_frames_total = static_cast<std::uint16_t>(frames_.overruns() % loco::kDroppedTotalModulo);
  return m;
}

void CompositionRoot::send_heartbeat() noexcept {
  loco::TxFrame tx;
  if (!transmitter_.make(perception_status(), tx)) {
    ++counters_.can_send_errors;
    FOOTING_LOG(log_, LogLevel::error, "can.heartbeat", "heartbeat refused by the encoder",
                {"rejected", transmitter_.rejected()});
    return;
  }
  hal::CanFrame frame;
  frame.id = tx.id;
  frame.len = tx.len;
  std::memcpy(frame.data.data(), tx.data, tx.len);
  if (auto s = backends_.can->send(frame); !s) {
    ++counters_.can_send_errors;
    FOOTING_LOG(log_, LogLevel::warn, "can.heartbeat", "heartbeat not sent", {"error", to_string(s.error())},
                {"errors", counters_.can_send_errors});
    return;
  }
  ++counters_.heartbeats_sent;
}

int CompositionRoot::run(platform::StopSignals& stop, platform::SdNotifier& notify) {
  if (!notify.ready()) {
    FOOTING_LOG(log_, LogLevel::warn, "daemon.notify", "sd_notify READY=1 failed", {"errors", notify.errors()});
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
    auto stopping = stop.wait(flat_out ? 0 : std::max<Nanoseconds>(0, next - now));
    if (!stopping) {
      ++counters_.wait_errors;
      FOOTING_LOG(log_, LogLevel::error, "daemon.wait", "the stop-signal wait failed; stopping",
                  {"error", to_string(stopping.error())});
      status = 1;
      break;
    }
    if (*stopping) break;
    const Nanoseconds t = clock_.now_ns();
    if (!flat_out && t < next) continue;
    run_cycle(t);
    (void)notify.kick_watchdog(t);
    next += period_ns_;
    if (next <= t - period_ns_) {
      ++counters_.cycle_overruns;
      FOOTING_LOG(log_, LogLevel::warn, "daemon.overrun", "cycle started late", {"late_ms", (t - next) / kNsPerMs},
                  {"overruns", counters_.cycle_overruns});
      next = t + period_ns_;
    }
    if (replay_finished_) break;
  }
  (void)notify.stopping();
  FOOTING_LOG(log_, LogLevel::info, "daemon.stopping", "footingd stopping", {"signal", signal_name(stop.stop_signal())},
              {"cycles", counters_.cycles}, {"heartbeats", counters_.heartbeats},
              {"overruns", counters_.cycle_overruns}, {"replay_records", counters_.replay_records});
  if (recorder_) {
    recorder_->stop();
    FOOTING_LOG(log_, LogLevel::info, "record.stop", "recording closed", {"records", recorder_->written()},
                {"write_errors", recorder_->write_errors()},
                {"segments_deleted", recorder_->writer().counters().segments_deleted});
  }
  return status;
}

}  // namespace footing::daemon
