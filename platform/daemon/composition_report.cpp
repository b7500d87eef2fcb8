// CompositionRoot, part 3: what the root reports: the health and CAN transition lines,
// the ready and stop summaries, the overlay and the figures. See composition_root.hpp.
#include "footing/daemon/composition_root.hpp"

#include <array>
#include <csignal>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/negotiability.hpp"
#include "footing/core/terrain_legend.hpp"
#include "footing/core/terrain_palette.hpp"
#include "footing/daemon/can_monitor.hpp"
#include "footing/platform/image_io.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace footing::daemon {

using platform::LogLevel;

namespace {

const char* signal_name(int sig) noexcept {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "none";
  }
}

// The overlay's legend. Unknown pixels are the camera image darkened to a third
// (tint_terrain_labels): the swatch is a dark grey, the darkened look of a grey ground.
LegendFrame overlay_legend(std::string_view title) noexcept {
  return LegendFrame{.title = title,
                     .unknown_colour = {40, 40, 40},
                     .unknown_label = "no label (darkened)",
                     .px_per_m = 0.0,
                     .note = "perspective view: no scale"};
}

}  // namespace

void CompositionRoot::log_ready(platform::SdNotifier& notify) noexcept {
  if (!notify.ready()) {
    FOOTING_LOG(log_, LogLevel::warn, "daemon.notify", "sd_notify READY=1 failed",
                {"errors", notify.errors()});
  }
  FOOTING_LOG(log_, LogLevel::info, "daemon.ready", "footingd running", {"version", FOOTING_VERSION},
              {"period_ms", static_cast<double>(period_ns_) / static_cast<double>(kNsPerMs)},
              {"watchdog_ms", notify.watchdog_timeout_ns() / kNsPerMs}, {"replay", replay_ != nullptr},
              {"record", recorder_ != nullptr});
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

// The stop summary: the pipeline's totals, what the gait selector saw, the overlay, the
// loop's counters and the recording's.
void CompositionRoot::log_stop(int signal) {
  {
    const PipelineFigures f = figures();
    const auto& pc = pipeline_->counters();
    FOOTING_LOG(log_, LogLevel::info, "pipeline.summary", "terrain pipeline", {"scans", pc.scans},
                {"scans_without_tilt", pc.scans_without_tilt}, {"images", pc.images}, {"points", pc.points},
                {"labelled", pc.points_labelled},
                {"images_segmented_by_camera_thread", frames_segmented_.load()},
                {"camera_frames_not_segmented",
                 frames_skipped_.load() + (backends_.camera ? backends_.camera->counters().frames_not_decoded : 0)},
                {"frames_sent", pc.frames_sent},
                {"frames_failed", pc.frames_failed}, {"latency_p50_ms", f.latency_p50_ms},
                {"latency_p99_ms", f.latency_p99_ms}, {"latency_max_ms", f.latency_max_ms});
  }
  if (backends_.laser) {
    // The laser driver's and its thread's counters: a run with no scans says here whether
    // the sensor never answered (start_or_read_errors, no scans_ok), answered but timed
    // out streaming (timeouts, reconnects) or sent damaged lines (checksums, truncated).
    const hal::LaserScannerCounters lc = backends_.laser->counters();
    const AcquisitionCounters& tc = laser_thread_.counters();
    FOOTING_LOG(log_, LogLevel::info, "laser.summary", "laser driver", {"scans_ok", lc.scans_ok},
                {"scans_dropped", lc.scans_dropped}, {"bad_checksums", lc.bad_checksums},
                {"truncated_lines", lc.truncated_lines}, {"status_errors", lc.status_errors},
                {"reconnects", lc.reconnects}, {"timeouts", lc.timeouts}, {"frozen_stamps", lc.frozen_stamps},
                {"published", tc.published.load()}, {"start_or_read_errors", tc.errors.load()});
  }
  if (pipeline_->config().map_enabled) {
    // The terrain map's totals (mapping::TerrainMapCounts) and its fingerprint: two
    // replays of one recording give the same map, bit for bit.
    const auto& pc = pipeline_->counters();
    const auto& m = pipeline_->terrain_map();
    const auto& mc = m.counts();
    // The window's negotiability at stop, cell by cell: what the shape zones were read from.
    std::array<std::uint64_t, kNegotiabilityCount> cells{};
    const auto origin = m.origin_cell();
    const float cell_m = m.config().cell_m;
    for (int wy = 0; wy < m.config().cells; ++wy) {
      for (int wx = 0; wx < m.config().cells; ++wx) {
        const float x = (static_cast<float>(origin[0] + wx) + 0.5F) * cell_m;
        const float y = (static_cast<float>(origin[1] + wy) + 0.5F) * cell_m;
        ++cells[static_cast<std::size_t>(m.negotiability_at(x, y))];
      }
    }
    FOOTING_LOG(log_, LogLevel::info, "map.summary", "terrain map", {"scans", pc.map_scans},
                {"updates", pc.map_updates}, {"spatial_steps", pc.map_spatial_steps}, {"points", mc.points},
                {"initialised", mc.initialised}, {"fused", mc.fused}, {"replaced_above", mc.replaced_above},
                {"ignored_below", mc.ignored_below}, {"rejected_above", mc.rejected_above},
                {"rejected_below", mc.rejected_below}, {"out_of_window", mc.out_of_window},
                {"invalid", mc.invalid}, {"class_evidence", mc.class_evidence},
                {"invalid_label", mc.invalid_label}, {"window_moves", mc.window_moves},
                {"cells_unknown", cells[0]}, {"cells_free", cells[1]}, {"cells_rough", cells[2]},
                {"cells_obstacle", cells[3]}, {"cells_gap", cells[4]}, {"shape_frames", pc.shape_frames},
                {"shape_saturated", pc.shape_saturated}, {"messages_rejected", pc.messages_rejected},
                {"memory_bytes", m.memory_bytes()}, {"fingerprint", m.fingerprint()});
  }
  if (monitor_) {
    monitor_->poll(pipeline_now_ns(clock_.now_ns()));
    FOOTING_LOG(log_, LogLevel::info, "can.digest", "frames seen by the gait selector",
                {"frames", monitor_->frames()}, {"fnv1a", monitor_->digest()},
                {"gait_switches", monitor_->gait_switches()});
  }
  if (!overlay_png_.empty()) {
    if (auto s = write_overlay(overlay_png_); s) {
      FOOTING_LOG(log_, LogLevel::info, "overlay.written", "terrain labels over the last image",
                  {"file", overlay_png_.c_str()});
    } else {
      FOOTING_LOG(log_, LogLevel::warn, "overlay.failed", "no overlay written",
                  {"file", overlay_png_.c_str()}, {"why", s.error().message.c_str()});
    }
  }
  FOOTING_LOG(log_, LogLevel::info, "daemon.stopping", "footingd stopping", {"signal", signal_name(signal)},
              {"cycles", counters_.cycles}, {"heartbeats", pipeline_->counters().status_built},
              {"overruns", counters_.cycle_overruns},
              {"replay_records", replay_ ? replay_->counters().records : std::uint64_t{0}});
  if (live_) log_live_view_summary();
  if (recorder_) {
    recorder_->stop();
    FOOTING_LOG(log_, LogLevel::info, "record.stop", "recording closed", {"records", recorder_->written()},
                {"write_errors", recorder_->write_errors()},
                {"segments_deleted", recorder_->writer().counters().segments_deleted},
                {"dropped_laser", record_channels_.laser->dropped()},
                {"dropped_camera", record_channels_.camera->dropped() + camera_tap_->oversized()},
                {"dropped_events", record_channels_.events->dropped()});
  }
}

// The live view's figures: what it sent, what it dropped and for whom, what it refused.
// Then the log tap goes and the server stops (no viewer sees lines after this).
void CompositionRoot::log_live_view_summary() {
  const live_view::ServerCounters c = live_->server().counters();
  const LivePublisherCounters p = live_->counters();
  FOOTING_LOG(log_, LogLevel::info, "live_view.summary", "live view", {"clients", c.clients_accepted},
              {"messages_sent", c.messages_sent}, {"dropped_slow_client", c.dropped_slow_client},
              {"dropped_queue", c.dropped_queue}, {"refused_token", c.refused_token},
              {"refused_subprotocol", c.refused_subprotocol}, {"client_errors", c.client_errors},
              {"encode_errors", c.encode_errors}, {"published", p.published}, {"throttled", p.throttled});
  // Per channel: what it queued, skipped by its rate, lost to a full queue, sent, and
  // lost for a slow viewer (docs/live_view.md).
  for (std::size_t i = 0; i < live_->server().channel_count(); ++i) {
    const live_view::ChannelId id = LivePublisher::channel_id(i);
    const live_view::ChannelQueueCounters q = live_->server().channel_counters(id);
    const live_view::ChannelDelivery d = live_->server().channel_delivery(id);
    FOOTING_LOG(log_, LogLevel::info, "live_view.channel", "live view channel",
                {"topic", LivePublisher::topic(i)}, {"published", q.published},
                {"throttled", live_->throttled(i)}, {"dropped_queue", q.dropped()}, {"sent", d.sent},
                {"dropped_slow_client", d.dropped_slow_client}, {"encode_errors", d.encode_errors});
  }
  for (const live_view::ClientStats& cl : live_->server().clients()) {
    FOOTING_LOG(log_, LogLevel::info, "live_view.client", "live view client", {"client", cl.id},
                {"remote", cl.remote.c_str()}, {"sent", cl.sent}, {"dropped", cl.dropped});
  }
  log_.set_tap(nullptr);
  live_->stop();
}

std::optional<ImageRgb8> CompositionRoot::overlay_image() const {
  if (last_image_ == nullptr) return std::nullopt;
  std::vector<TerrainClass> labels(static_cast<std::size_t>(last_image_->width) *
                                   static_cast<std::size_t>(last_image_->height));
  pipeline_->streaming().render(labels);
  ImageRgb8 out = *last_image_;
  (void)tint_terrain_labels(labels, out);  // the palette's colours (docs/architecture.md)
  return out;
}

// The file a person reads: the overlay between a title line and a legend strip drawn in
// C++ (terrain_legend.hpp; no plotting library on the robot). A camera image is a
// perspective view, so it gets no scale bar: the strip says so.
Detailed<void> CompositionRoot::write_overlay(const std::filesystem::path& file) const {
  const std::optional<ImageRgb8> out = overlay_image();
  if (!out) return fail(Error::not_connected, "no camera image reached the pipeline");
  const std::string title = "footingd: terrain labels on camera frame " + std::to_string(out->sequence);
  const ImageRgb8 framed = frame_terrain_picture(*out, overlay_legend(title));
  if (auto w = platform::write_png(file.string(), framed); !w)
    return fail(Error::io_error, w.error().message);
  return {};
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

}  // namespace footing::daemon
