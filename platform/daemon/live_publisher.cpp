// The live view's channels and the loop's side of them (live_publisher.hpp).
#include "footing/daemon/live_publisher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "footing/foxglove/schemas.hpp"
#include "live_encoders.hpp"

namespace footing::daemon {

namespace {

template <typename T>
std::span<const std::byte> bytes_of(const T& v) noexcept {
  return std::as_bytes(std::span<const T>(&v, 1));
}

// Queue depths: a few periods of the server's drain at the highest rate; log lines come
// in bursts (start-up, a fault), so that queue is deeper.
constexpr std::size_t kSampleQueue = 8;
constexpr std::size_t kLogQueue = 256;

}  // namespace

Detailed<std::unique_ptr<LivePublisher>> LivePublisher::start(
    const platform::LiveViewConfig& config, const onboard_core::TerrainPipelineConfig& pipeline) {
  std::unique_ptr<LivePublisher> p(new LivePublisher());
  const auto period =
      static_cast<Nanoseconds>(std::llround(static_cast<double>(kNsPerS) / config.max_rate_hz));
  p->health_gate_ = RateGate(period);
  p->points_gate_ = RateGate(period);
  p->can_gates_.fill(RateGate(period));
  p->can_base_id_ = pipeline.can_base_id;
  const std::size_t max_points = pipeline.streaming.max_points_per_line;
  p->points_scratch_.resize(sizeof(live::PointsHeader) + max_points * live::kPointRecordBytes);

  live_view::Server& s = p->server_;
  p->health_ = s.add_channel({.topic = "/footing/health",
                              .schema_name = "footing.Health",
                              .schema = std::string(live::kHealthSchema),
                              .queue_capacity = kSampleQueue,
                              .max_message_bytes = sizeof(live::HealthSample),
                              .encode = live::health_encoder(&s)});
  p->can_ = s.add_channel({.topic = "/footing/can",
                           .schema_name = "footing.CanFrame",
                           .schema = std::string(live::kCanFrameSchema),
                           .queue_capacity = kSampleQueue * loco::kMessageCount,
                           .max_message_bytes = sizeof(live::CanSample),
                           .encode = live::can_encoder()});
  p->log_ = s.add_channel(
      {.topic = "/footing/log",
       .schema_name = std::string(foxglove::log_schema().name),
       .schema = std::string(foxglove::log_schema().data),
       .queue_capacity = kLogQueue,
       .max_message_bytes = sizeof(live::LogSampleHeader) + live::kMaxLogSite + platform::Logger::kMaxLine,
       .encode = live::log_encoder()});
  p->points_ = s.add_channel({.topic = "/footing/points",
                              .schema_name = std::string(foxglove::point_cloud_schema().name),
                              .schema = std::string(foxglove::point_cloud_schema().data),
                              .queue_capacity = kSampleQueue,
                              .max_message_bytes = p->points_scratch_.size(),
                              .encode = live::points_encoder()});
  live_view::ServerOptions o;
  o.bind_address = config.bind_address;
  o.port = static_cast<std::uint16_t>(config.port);
  o.token = config.token;
  o.client_buffer_bytes = static_cast<std::size_t>(config.client_buffer_kib) * 1024U;
  if (auto r = s.start(o); !r) return std::unexpected(r.error());
  return p;
}

LivePublisher::~LivePublisher() {
  server_.stop();
}

void LivePublisher::publish(live_view::ChannelId id, std::span<const std::byte> bytes) noexcept {
  if (server_.publish(id, now_ns_, bytes)) {
    ++published_;
  } else {
    ++refused_;
  }
}

void LivePublisher::on_cycle(const onboard_core::TerrainPipeline& pipeline, std::uint64_t cycles,
                             std::uint64_t overruns) noexcept {
  if (!health_gate_.due(now_ns_)) return;
  live::HealthSample s;
  s.health = pipeline.health();
  s.status = pipeline.last_status();
  s.zones = pipeline.last_zones();
  s.pipeline = pipeline.counters();
  s.cycles = cycles;
  s.cycle_overruns = overruns;
  publish(health_, bytes_of(s));
}

void LivePublisher::on_line(const onboard_core::LineResult& line) noexcept {
  if (line.points == nullptr || !points_gate_.due(now_ns_)) return;
  const PointCloud& pc = *line.points;
  const std::size_t max_points =
      (points_scratch_.size() - sizeof(live::PointsHeader)) / live::kPointRecordBytes;
  const std::size_t n = std::min({pc.size(), line.labels.size(), max_points});
  live::PointsHeader h;
  h.count = static_cast<std::uint32_t>(n);
  h.laser_only = line.laser_only ? 1 : 0;
  std::byte* out = points_scratch_.data();
  std::memcpy(out, &h, sizeof h);
  out += sizeof h;
  for (std::size_t i = 0; i < n; ++i, out += live::kPointRecordBytes) {
    std::memcpy(out, &pc.x_m[i], 4);
    std::memcpy(out + 4, &pc.y_m[i], 4);
    std::memcpy(out + 8, &pc.z_m[i], 4);
    out[12] = static_cast<std::byte>(line.labels[i]);
  }
  publish(points_,
          std::span<const std::byte>(points_scratch_.data(), sizeof h + n * live::kPointRecordBytes));
}

void LivePublisher::on_can_frame(const loco::TxFrame& frame, bool sent) noexcept {
  const int offset = static_cast<int>(frame.id) - static_cast<int>(can_base_id_);
  RateGate& gate =
      can_gates_[offset >= 0 && offset < loco::kMessageCount ? static_cast<std::size_t>(offset) : 0];
  if (!gate.due(now_ns_)) return;
  live::CanSample s;
  s.frame = frame;
  s.base_id = can_base_id_;
  s.sent = sent;
  publish(can_, bytes_of(s));
}

void LivePublisher::on_line(Nanoseconds stamp_ns, platform::LogLevel level, std::string_view site,
                            std::string_view text) noexcept {
  // Any thread: a buffer on the stack, no shared scratch.
  std::byte buf[sizeof(live::LogSampleHeader) + live::kMaxLogSite + platform::Logger::kMaxLine];
  live::LogSampleHeader h;
  h.level = static_cast<std::uint8_t>(level);
  h.site_len = static_cast<std::uint8_t>(std::min(site.size(), live::kMaxLogSite));
  const std::size_t text_len = std::min(text.size(), platform::Logger::kMaxLine);
  std::memcpy(buf, &h, sizeof h);
  std::memcpy(buf + sizeof h, site.data(), h.site_len);
  std::memcpy(buf + sizeof h + h.site_len, text.data(), text_len);
  if (server_.publish(log_, stamp_ns, std::span<const std::byte>(buf, sizeof h + h.site_len + text_len))) {
    log_published_.fetch_add(1, std::memory_order_relaxed);
  } else {
    log_refused_.fetch_add(1, std::memory_order_relaxed);
  }
}

LivePublisherCounters LivePublisher::counters() const noexcept {
  LivePublisherCounters c;
  c.published = published_ + log_published_.load(std::memory_order_relaxed);
  c.refused = refused_ + log_refused_.load(std::memory_order_relaxed);
  c.throttled = health_gate_.throttled() + points_gate_.throttled();
  for (const RateGate& g : can_gates_) c.throttled += g.throttled();
  return c;
}

}  // namespace footing::daemon
