// The live view's channels and the loop's side of them (live_publisher.hpp).
#include "footing/daemon/live_publisher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "footing/foxglove/schemas.hpp"
#include "live_encoders.hpp"

namespace footing::daemon {

namespace {

using live::Topic;

template <typename T>
std::span<const std::byte> bytes_of(const T& v) noexcept {
  return std::as_bytes(std::span<const T>(&v, 1));
}

constexpr std::size_t idx(Topic t) noexcept {
  return static_cast<std::size_t>(t);
}

// Queue depths: a few periods of the server's drain at the highest rate; log lines come
// in bursts (start-up, a fault), so that queue is deeper; images and maps are large and
// slow, so two slots (one being drained, one filling) are enough.
constexpr std::size_t kSampleQueue = 8;
constexpr std::size_t kLogQueue = 256;
constexpr std::size_t kLargeQueue = 2;
constexpr int kJpegQuality = 85;  // as footing-export's default

Nanoseconds period_of(double hz) noexcept {
  return static_cast<Nanoseconds>(std::llround(static_cast<double>(kNsPerS) / hz));
}

// A channel of footing-export's (topic and schema from platform/foxglove).
live_view::ChannelSpec foxglove_channel(foxglove::Channel c, std::size_t capacity, std::size_t max_bytes,
                                        live_view::Encoder encode) {
  const foxglove::ChannelSpec& f = foxglove::channel_spec(c);
  live_view::ChannelSpec s;
  s.topic = std::string(f.topic);
  s.encoding = std::string(f.message_encoding);
  s.schema_name = std::string(f.schema.name);
  s.schema = std::string(f.schema.data);
  s.schema_encoding = std::string(f.schema.encoding);
  s.queue_capacity = capacity;
  s.max_message_bytes = max_bytes;
  s.encode = std::move(encode);
  return s;
}

}  // namespace

Detailed<std::unique_ptr<LivePublisher>> LivePublisher::start(const platform::LiveViewConfig& config,
                                                              const onboard_core::TerrainPipeline& pipeline,
                                                              int camera_width, int camera_height) {
  std::unique_ptr<LivePublisher> p(new LivePublisher());
  p->pipeline_ = &pipeline;
  const Nanoseconds period = period_of(config.max_rate_hz);
  p->health_gate_ = RateGate(period);
  p->scan_gate_ = RateGate(period);
  p->points_gate_ = RateGate(period);
  p->tf_gate_ = RateGate(period);
  p->camera_gate_ = RateGate(period_of(std::min(config.max_rate_hz, kLiveCameraMaxHz)));
  p->overlay_gate_ = RateGate(period_of(kLiveOverlayHz));
  p->map_gate_ = RateGate(period_of(kLiveMapHz));
  p->can_gates_.fill(RateGate(period));
  p->can_base_id_ = pipeline.config().can_base_id;

  const std::size_t max_points = pipeline.config().streaming.max_points_per_line;
  p->points_scratch_.resize(sizeof(live::PointsHeader) + max_points * sizeof(live::PointRecord));
  p->scan_scratch_.resize(sizeof(live::ScanHeader) + kUtm30lxStepCount * sizeof(LaserStep));
  const std::size_t pixels = static_cast<std::size_t>(std::max(camera_width, 0)) *
                             static_cast<std::size_t>(std::max(camera_height, 0));
  p->image_scratch_.resize(sizeof(live::ImageHeader) + pixels * 3);
  p->overlay_scratch_.resize(sizeof(live::ImageHeader) + pixels * 4);
  p->labels_.resize(pixels);
  const auto side = static_cast<std::size_t>(std::max(pipeline.grid().config().cells, 1));
  p->map_scratch_.resize(sizeof(live::GridHeader) + 2 * side * side);
  p->map_row_ = side;

  live_view::Server& s = p->server_;
  // In live::Topic order: channel id = topic index + 1.
  (void)s.add_channel({.topic = "/health",
                       .schema_name = "footing.Health",
                       .schema = std::string(live::kHealthSchema),
                       .queue_capacity = kSampleQueue,
                       .max_message_bytes = sizeof(live::HealthSample),
                       .encode = live::health_encoder(&s)});
  using FC = foxglove::Channel;
  (void)s.add_channel(
      foxglove_channel(FC::camera, kLargeQueue, p->image_scratch_.size(), live::image_encoder(kJpegQuality)));
  (void)s.add_channel(foxglove_channel(FC::overlay, kLargeQueue, p->overlay_scratch_.size(),
                                       live::image_encoder(kJpegQuality)));
  (void)s.add_channel(
      foxglove_channel(FC::laser_scan, kSampleQueue, p->scan_scratch_.size(), live::laser_scan_encoder()));
  (void)s.add_channel(
      foxglove_channel(FC::points, kSampleQueue, p->points_scratch_.size(), live::points_encoder()));
  (void)s.add_channel(
      foxglove_channel(FC::terrain_map, kLargeQueue, p->map_scratch_.size(), live::grid_encoder()));
  (void)s.add_channel(foxglove_channel(FC::transforms, kSampleQueue, sizeof(live::TransformsSample),
                                       live::transforms_encoder()));
  (void)s.add_channel(foxglove_channel(
      FC::log, kLogQueue, sizeof(live::LogSampleHeader) + live::kMaxLogSite + platform::Logger::kMaxLine,
      live::log_encoder()));
  (void)s.add_channel(foxglove_channel(FC::can, kSampleQueue * loco::kMessageCount, sizeof(live::CanSample),
                                       live::can_encoder()));
  p->camera_tf_ = camera_transform(pipeline.config(), 0);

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

void LivePublisher::publish(std::size_t topic, Nanoseconds stamp_ns,
                            std::span<const std::byte> bytes) noexcept {
  if (server_.publish(channel_id(topic), stamp_ns, bytes)) {
    ++published_;
  } else {
    ++refused_;
  }
}

std::string_view LivePublisher::topic(std::size_t topic) noexcept {
  using FC = foxglove::Channel;
  switch (static_cast<Topic>(topic)) {
    case Topic::health: return "/health";
    case Topic::camera: return foxglove::channel_spec(FC::camera).topic;
    case Topic::overlay: return foxglove::channel_spec(FC::overlay).topic;
    case Topic::laser_scan: return foxglove::channel_spec(FC::laser_scan).topic;
    case Topic::points: return foxglove::channel_spec(FC::points).topic;
    case Topic::terrain_map: return foxglove::channel_spec(FC::terrain_map).topic;
    case Topic::transforms: return foxglove::channel_spec(FC::transforms).topic;
    case Topic::log: return foxglove::channel_spec(FC::log).topic;
    case Topic::can: return foxglove::channel_spec(FC::can).topic;
  }
  return "";
}

std::uint64_t LivePublisher::throttled(std::size_t topic) const noexcept {
  switch (static_cast<Topic>(topic)) {
    case Topic::health: return health_gate_.throttled();
    case Topic::camera: return camera_gate_.throttled();
    case Topic::overlay: return overlay_gate_.throttled();
    case Topic::laser_scan: return scan_gate_.throttled();
    case Topic::points: return points_gate_.throttled();
    case Topic::terrain_map: return map_gate_.throttled();
    case Topic::transforms: return tf_gate_.throttled();
    case Topic::log: return 0;
    case Topic::can: {
      std::uint64_t n = 0;
      for (const RateGate& g : can_gates_) n += g.throttled();
      return n;
    }
  }
  return 0;
}

void LivePublisher::on_cycle(const onboard_core::TerrainPipeline& pipeline, std::uint64_t cycles,
                             std::uint64_t overruns) noexcept {
  if (health_gate_.due(now_ns_)) {
    live::HealthSample s;
    s.health = pipeline.health();
    s.status = pipeline.last_status();
    s.zones = pipeline.last_zones();
    s.pipeline = pipeline.counters();
    s.cycles = cycles;
    s.cycle_overruns = overruns;
    for (std::size_t i = 0; i < live::kTopicCount; ++i) s.throttled[i] = throttled(i);
    publish(idx(Topic::health), now_ns_, bytes_of(s));
  }
  if (have_overlay_image_ && overlay_gate_.due(now_ns_)) publish_overlay(pipeline);
  step_map(pipeline);
}

// The newest frame (the publisher's copy) with the labels the pipeline gives its pixels
// now, as footing-export's overlay; tinted and encoded on the server's thread.
void LivePublisher::publish_overlay(const onboard_core::TerrainPipeline& pipeline) noexcept {
  live::ImageHeader h;
  std::memcpy(&h, overlay_scratch_.data(), sizeof h);
  const auto pixels = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
  const std::span<TerrainClass> labels(labels_.data(), pixels);
  pipeline.streaming().render(labels);
  std::byte* out = overlay_scratch_.data() + sizeof h + pixels * 3;
  std::memcpy(out, labels.data(), pixels);
  publish(idx(Topic::overlay), now_ns_,  // the image keeps its own stamp
          std::span<const std::byte>(overlay_scratch_.data(), sizeof h + pixels * 4));
}

// A map is started when due and read kLiveMapRowsPerCycle rows a cycle, then queued.
void LivePublisher::step_map(const onboard_core::TerrainPipeline& pipeline) noexcept {
  if (!map_reading_) {
    if (!map_gate_.due(now_ns_)) return;
    map_window_ = map_window(pipeline, now_ns_);
    const std::size_t cells = map_window_.side * map_window_.side;
    if (sizeof(live::GridHeader) + 2 * cells > map_scratch_.size()) return;  // the grid cannot grow
    map_reading_ = true;
    map_row_ = 0;
  }
  const std::size_t side = map_window_.side;
  const std::size_t cells = side * side;
  auto* terrain = reinterpret_cast<TerrainClass*>(map_scratch_.data() + sizeof(live::GridHeader));
  auto* confidence = reinterpret_cast<std::uint8_t*>(map_scratch_.data() + sizeof(live::GridHeader) + cells);
  const std::size_t end = std::min(side, map_row_ + kLiveMapRowsPerCycle);
  read_map_rows(pipeline, map_window_, map_row_, end, std::span<TerrainClass>(terrain, cells),
                std::span<std::uint8_t>(confidence, cells));
  map_row_ = end;
  if (map_row_ < side) return;
  map_reading_ = false;
  const live::GridHeader h{map_window_};
  std::memcpy(map_scratch_.data(), &h, sizeof h);
  publish(idx(Topic::terrain_map), map_window_.stamp_ns,
          std::span<const std::byte>(map_scratch_.data(), sizeof h + 2 * cells));
}

void LivePublisher::on_image(const ImageRgb8& image) noexcept {
  const auto pixels = static_cast<std::size_t>(std::max(image.width, 0)) *
                      static_cast<std::size_t>(std::max(image.height, 0));
  const std::size_t row = static_cast<std::size_t>(std::max(image.width, 0)) * 3;
  if (pixels == 0 || sizeof(live::ImageHeader) + pixels * 4 > overlay_scratch_.size() ||
      image.data.size() < image.stride_bytes * static_cast<std::size_t>(image.height) ||
      image.stride_bytes < row) {
    ++image_oversized_;
    return;
  }
  live::ImageHeader h;
  h.width = image.width;
  h.height = image.height;
  h.stamp_ns = image.stamp_ns;
  h.sequence = image.sequence;
  // The overlay's copy, taken now: the frame's slot is the camera thread's again after
  // this cycle.
  h.with_labels = 1;
  std::memcpy(overlay_scratch_.data(), &h, sizeof h);
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(overlay_scratch_.data() + sizeof h + static_cast<std::size_t>(y) * row,
                image.data.data() + static_cast<std::size_t>(y) * image.stride_bytes, row);
  }
  have_overlay_image_ = true;
  if (!camera_gate_.due(now_ns_)) return;
  h.with_labels = 0;
  std::memcpy(image_scratch_.data(), &h, sizeof h);
  std::memcpy(image_scratch_.data() + sizeof h, overlay_scratch_.data() + sizeof h, pixels * 3);
  publish(idx(Topic::camera), h.stamp_ns,
          std::span<const std::byte>(image_scratch_.data(), sizeof h + pixels * 3));
}

void LivePublisher::on_scan(const LaserScan& scan, const onboard_core::LineResult& line) noexcept {
  if (scan_gate_.due(now_ns_)) {
    live::ScanHeader h;
    h.host_stamp_ns = scan.host_stamp_ns;
    const std::size_t n = std::min(scan.steps.size(), (scan_scratch_.size() - sizeof h) / sizeof(LaserStep));
    h.count = static_cast<std::uint32_t>(n);
    std::memcpy(scan_scratch_.data(), &h, sizeof h);
    std::memcpy(scan_scratch_.data() + sizeof h, scan.steps.data(), n * sizeof(LaserStep));
    publish(idx(Topic::laser_scan), h.host_stamp_ns,
            std::span<const std::byte>(scan_scratch_.data(), sizeof h + n * sizeof(LaserStep)));
  }
  if (tf_gate_.due(now_ns_) && pipeline_ != nullptr) {
    live::TransformsSample s;
    std::array<foxglove::Transform, kMaxScanTransforms> tf{};
    const std::size_t n = scan_transforms(*pipeline_, scan, line, tf);
    std::copy_n(tf.begin(), n, s.transforms.begin());
    // The camera's fixed mount in every message: a viewer that connects late has it too.
    s.transforms[n] = camera_tf_;
    s.transforms[n].stamp_ns = scan.host_stamp_ns;
    s.count = static_cast<std::uint32_t>(n + 1);
    publish(idx(Topic::transforms), scan.host_stamp_ns, bytes_of(s));
  }
  if (line.points == nullptr || line.points->empty() || !points_gate_.due(now_ns_)) return;
  const PointCloud& pc = *line.points;
  const std::size_t max_points =
      (points_scratch_.size() - sizeof(live::PointsHeader)) / sizeof(live::PointRecord);
  const std::size_t n = std::min({pc.size(), line.labels.size(), max_points});
  live::PointsHeader h;
  h.reference_ns = line.reference_ns;
  h.count = static_cast<std::uint32_t>(n);
  std::byte* out = points_scratch_.data();
  std::memcpy(out, &h, sizeof h);
  out += sizeof h;
  for (std::size_t i = 0; i < n; ++i, out += sizeof(live::PointRecord)) {
    const live::PointRecord r{pc.x_m[i], pc.y_m[i], pc.z_m[i], pc.intensity[i], line.labels[i]};
    std::memcpy(out, &r, sizeof r);
  }
  // Received at the scan's time (as footing-export writes it); the cloud's own stamp is
  // the image time its points are expressed at, which can be older than the last scan.
  publish(idx(Topic::points), scan.host_stamp_ns,
          std::span<const std::byte>(points_scratch_.data(), sizeof h + n * sizeof(live::PointRecord)));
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
  publish(idx(Topic::can), now_ns_, bytes_of(s));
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
  if (server_.publish(channel_id(idx(Topic::log)), stamp_ns,
                      std::span<const std::byte>(buf, sizeof h + h.site_len + text_len))) {
    log_published_.fetch_add(1, std::memory_order_relaxed);
  } else {
    log_refused_.fetch_add(1, std::memory_order_relaxed);
  }
}

LivePublisherCounters LivePublisher::counters() const noexcept {
  LivePublisherCounters c;
  c.published = published_ + log_published_.load(std::memory_order_relaxed);
  c.refused = refused_ + log_refused_.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < live::kTopicCount; ++i) c.throttled += throttled(i);
  c.image_oversized = image_oversized_;
  return c;
}

}  // namespace footing::daemon
