// What footingd shows in its live view (config `live_view`, docs/live_view.md): the
// channels it adds to a live_view::Server and what the loop publishes on them.
//
//   /footing/health  footing.Health       the pipeline's health, heartbeat and counters, the
//                                         loop's, and the live view's own drop counters
//   /footing/can     footing.CanFrame     each frame handed to the CAN bus, decoded with
//                                         locomotion_if's codec (per message id)
//   /footing/log     foxglove.Log         every line footingd's logger writes
//   /footing/points  foxglove.PointCloud  each scan line's 3D points with their terrain class
//
// TODO(issue 16): when platform/foxglove's encoders (the MCAP recording's) are merged, add
// the channels the recording has and the live view lacks, with those encoders and schemas:
// /footing/camera (foxglove.CompressedImage), the overlay, /footing/scan
// (foxglove.LaserScan), the terrain map layers (foxglove.Grid) and /tf
// (foxglove.FrameTransforms). A channel is one add_channel() with its encoder in
// live_encoders.cpp and one publish call where the loop has the data.
//
// Real-time contract: the loop's calls (set_time, on_cycle, on_line, on_can_frame) copy a
// small fixed-size snapshot into the channel's queue at most max_rate_hz times a second
// per channel (per message id for CAN); nothing allocates, nothing waits. Encoding to
// JSON happens on the server's thread. Capacities are fixed by start().
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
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
  std::uint64_t published = 0;  // snapshots queued, every channel
  std::uint64_t refused = 0;    // refused by a full queue (the server counts them too)
  std::uint64_t throttled = 0;  // skipped by max_rate_hz (by design, not a loss)
};

class LivePublisher final : public platform::LogTap {
 public:
  // Adds the channels and starts the server (binds the configured address). The error
  // names the address when it cannot be bound.
  static Detailed<std::unique_ptr<LivePublisher>> start(const platform::LiveViewConfig& config,
                                                        const onboard_core::TerrainPipelineConfig& pipeline);
  ~LivePublisher() override;

  // The time stamps the loop's samples carry (the pipeline's clock: recorded in a replay).
  void set_time(Nanoseconds t) noexcept { now_ns_ = t; }
  // After each cycle's poll: the health channel.
  void on_cycle(const onboard_core::TerrainPipeline& pipeline, std::uint64_t cycles,
                std::uint64_t overruns) noexcept;
  // After each scan: the points channel.
  void on_line(const onboard_core::LineResult& line) noexcept;
  // Each frame the pipeline handed to CAN, and whether the bus took it.
  void on_can_frame(const loco::TxFrame& frame, bool sent) noexcept;
  // platform::LogTap: every log line (any thread).
  void on_line(Nanoseconds stamp_ns, platform::LogLevel level, std::string_view site,
               std::string_view text) noexcept override;

  [[nodiscard]] const live_view::Server& server() const noexcept { return server_; }
  [[nodiscard]] std::uint16_t port() const noexcept { return server_.port(); }
  [[nodiscard]] LivePublisherCounters counters() const noexcept;
  void stop() noexcept { server_.stop(); }

 private:
  LivePublisher() = default;
  void publish(live_view::ChannelId id, std::span<const std::byte> bytes) noexcept;

  live_view::Server server_;
  live_view::ChannelId health_ = 0, can_ = 0, log_ = 0, points_ = 0;
  Nanoseconds now_ns_ = 0;
  RateGate health_gate_, points_gate_;
  std::array<RateGate, loco::kMessageCount> can_gates_;
  std::uint16_t can_base_id_ = loco::kDefaultBaseId;
  std::vector<std::byte> points_scratch_;  // one line's points, sized at start
  std::uint64_t published_ = 0, refused_ = 0;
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
