// What footingd shows in its live view (config `live_view`, docs/live_view.md): the
// channels it adds to a live_view::Server and what the loop publishes on them. The
// topics, schemas and message encoders are footing-export's (platform/foxglove), so one
// Foxglove layout opens both a recording's MCAP file and the live view:
//
//   /health           footing.Health            the pipeline's health, heartbeat and counters,
//                                               the loop's, and the live view's own (per channel)
//   /camera/image     foxglove.CompressedImage  camera frames as JPEG      min(max_rate_hz, 5)
//   /camera/overlay   foxglove.CompressedImage  the terrain labels over it 2 Hz
//   /laser/scan       foxglove.LaserScan        each scan                  max_rate_hz
//   /points/labelled  foxglove.PointCloud       each scan line's labelled points
//   /map/terrain      foxglove.Grid             the terrain map window     1 Hz
//   /tf               foxglove.FrameTransforms  odom -> base_link -> laser, camera
//   /log              foxglove.Log              every line footingd's logger writes
//   /can              footing.CanFrame          each frame handed to CAN (per message id)
//
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/daemon/frame_tree.hpp"
#include "footing/live_view/server.hpp"
#include "footing/locomotion_if/transmitter.hpp"
#include "footing/onboard_core/frame_sink.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/log.hpp"

namespace footing::daemon {

// Lets through at most one sample per period; counts the rest (throttled, not lost).
class RateGate {
 public:
  RateGate() noexcept = default;
  explicit RateGate(Nanoseconds period_ns) noexcept : period_ns_(period_ns) {}
  bool due(Nanoseconds t) noexcept {
    if (started_ && t < next_ns_) {
      ++throttled_;
      return false;
    }
    started_ = true;
    next_ns_ = t + period_ns_;
    return true;
  }
  [[nodiscard]] std::uint64_t throttled() const noexcept { return throttled_; }

 private:
  Nanoseconds period_ns_ = 0;
  Nanoseconds next_ns_ = 0;
  bool started_ = false;
  std::uint64_t throttled_ = 0;
};

struct LivePublisherCounters {
  std::uint64_t published = 0;        // snapshots queued, every channel
  std::uint64_t refused = 0;          // refused by a full queue (the server counts them too)
  std::uint64_t throttled = 0;        // skipped by a channel's rate (by design, not a loss)
  std::uint64_t image_oversized = 0;  // camera frames larger than camera.width x height: not shown
};

// The live view's fixed rates (docs/live_view.md), besides max_rate_hz.
inline constexpr double kLiveCameraMaxHz = 5.0;          // JPEG of each frame costs the server's thread
inline constexpr double kLiveOverlayHz = 2.0;            // as footing-export's overlay (every 0.5 s)
inline constexpr double kLiveMapHz = 1.0;                // as footing-export's map (every 1 s)
inline constexpr std::size_t kLiveMapRowsPerCycle = 32;  // map rows the loop reads per cycle

class LivePublisher final : public platform::LogTap {
 public:
  // Adds the channels and starts the server (binds the configured address). The error
  // names the address when it cannot be bound.
  // `pipeline` must outlive the publisher (the transforms and the map are read from it);
  // camera frames up to camera_width x camera_height are shown.
  static Detailed<std::unique_ptr<LivePublisher>> start(const platform::LiveViewConfig& config,
                                                        const onboard_core::TerrainPipeline& pipeline,
                                                        int camera_width, int camera_height);
  ~LivePublisher() override;

  // The time stamps the loop's samples carry (the pipeline's clock: recorded in a replay).
  void set_time(Nanoseconds t) noexcept { now_ns_ = t; }
  // After each cycle's poll (the CAN frames are out): the health, the overlay and a few
  // rows of the terrain map.
  void on_cycle(const onboard_core::TerrainPipeline& pipeline, std::uint64_t cycles,
                std::uint64_t overruns) noexcept;
  // After each scan: the laser scan, the labelled points and the transforms.
  void on_scan(const LaserScan& scan, const onboard_core::LineResult& line) noexcept;
  // Each frame the pipeline took, while its slot is the loop's: the camera channel, and
  // the copy the overlay is made from.
  void on_image(const ImageRgb8& image) noexcept;
  // Each frame the pipeline handed to CAN, and whether the bus took it.
  void on_can_frame(const loco::TxFrame& frame, bool sent) noexcept;
  // platform::LogTap: every log line (any thread).
  void on_line(Nanoseconds stamp_ns, platform::LogLevel level, std::string_view site,
               std::string_view text) noexcept override;

  [[nodiscard]] const live_view::Server& server() const noexcept { return server_; }
  [[nodiscard]] std::uint16_t port() const noexcept { return server_.port(); }
  [[nodiscard]] LivePublisherCounters counters() const noexcept;
  // Channel `topic`'s id on the server (its index + 1, live_encoders.hpp's Topic order).
  [[nodiscard]] static live_view::ChannelId channel_id(std::size_t topic) noexcept {
    return static_cast<live_view::ChannelId>(topic + 1);
  }
  // Channel `topic`'s name ("/health", "/camera/image", ...; "" past the last).
  [[nodiscard]] static std::string_view topic(std::size_t topic) noexcept;
  // Samples channel `topic` skipped by its rate.
  [[nodiscard]] std::uint64_t throttled(std::size_t topic) const noexcept;
  void stop() noexcept { server_.stop(); }

 private:
  LivePublisher() = default;
  void publish(std::size_t topic, Nanoseconds stamp_ns, std::span<const std::byte> bytes) noexcept;
  void publish_overlay(const onboard_core::TerrainPipeline& pipeline) noexcept;
  void step_map(const onboard_core::TerrainPipeline& pipeline) noexcept;

  live_view::Server server_;
  const onboard_core::TerrainPipeline* pipeline_ = nullptr;
  Nanoseconds now_ns_ = 0;
  // One gate per channel (log has none: every line goes), and per message id for CAN.
  RateGate health_gate_, camera_gate_, overlay_gate_, scan_gate_, points_gate_, map_gate_, tf_gate_;
  std::array<RateGate, loco::kMessageCount> can_gates_;
  std::uint16_t can_base_id_ = loco::kDefaultBaseId;
  foxglove::Transform camera_tf_{};
  // Sized at start; each holds one channel's snapshot as it goes into the queue.
  std::vector<std::byte> scan_scratch_, points_scratch_, image_scratch_;
  // The overlay's own copy of the newest camera frame (header + RGB + room for labels).
  std::vector<std::byte> overlay_scratch_;
  bool have_overlay_image_ = false;
  std::vector<TerrainClass> labels_;  // the overlay's labels, camera width x height
  // The terrain map being read: header + classes + confidences; map_row_ == side when idle.
  std::vector<std::byte> map_scratch_;
  MapWindow map_window_{};
  std::size_t map_row_ = 0;
  bool map_reading_ = false;
  std::uint64_t published_ = 0, refused_ = 0, image_oversized_ = 0;
  std::atomic<std::uint64_t> log_published_{0}, log_refused_{0};
};

// The pipeline's frame sink with a tap: each frame goes to `inner` and then to the live
// view with the result. Real-time path.
class LiveCanTap final : public onboard_core::FrameSink {
 public:
  LiveCanTap(onboard_core::FrameSink& inner, LivePublisher& live) noexcept : inner_(inner), live_(live) {}
  Status send(const loco::TxFrame& frame) noexcept override {
    const Status s = inner_.send(frame);
    live_.on_can_frame(frame, s.has_value());
    return s;
  }

 private:
  onboard_core::FrameSink& inner_;
  LivePublisher& live_;
};

}  // namespace footing::daemon
