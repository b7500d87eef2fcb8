// The live view's JSON: snapshots in, one message in the channel's schema out. On the
// live view server's thread (allocates freely). Every message but the health is made by
// platform/foxglove's encoders, the ones footing-export's MCAP files are written with.
#include "live_encoders.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_palette.hpp"
#include "footing/foxglove/jpeg_encoder.hpp"
#include "footing/foxglove/schemas.hpp"

#include "footing/locomotion_if/codec.hpp"
#include "footing/platform/log.hpp"

namespace footing::daemon::live {

using nlohmann::json;

namespace {

json time_json(Nanoseconds t) {
  const Nanoseconds ns = t < 0 ? 0 : t;
  return {{"sec", ns / kNsPerS}, {"nsec", ns % kNsPerS}};
}

template <typename T>
bool read_pod(std::span<const std::byte> raw, T& out, std::size_t at = 0) {
  if (raw.size() < at + sizeof(T)) return false;
  std::memcpy(&out, raw.data() + at, sizeof(T));
  return true;
}

const char* terrain_name(loco::TerrainClass c) {
  return loco::to_string(c);
}

json zone_json(const loco::ZoneLabel& z) {
  return {{"class", terrain_name(z.terrain_class)}, {"confidence_pct", z.confidence_pct}};
}

json zones_json(const loco::TerrainZones& m) {
  json out = json::object();
  const char* bands[] = {"near", "mid", "far"};
  for (std::uint8_t b = 0; b < loco::kBandCount; ++b) {
    out[bands[b]] = {{"left", zone_json(m.zone[b][0])}, {"right", zone_json(m.zone[b][1])}};
  }
  return out;
}

json status_json(const loco::PerceptionStatus& m) {
  return {{"state", loco::to_string(m.state)},
          {"laser", loco::to_string(m.laser)},
          {"tilt", loco::to_string(m.tilt)},
          {"camera", loco::to_string(m.camera)},
          {"can", loco::to_string(m.can)},
          {"processing_latency_ms", m.processing_latency_ms},
          {"dropped_laser_scans_total", m.dropped_laser_scans_total},
          {"dropped_camera_frames_total", m.dropped_camera_frames_total}};
}

foxglove::LogLevel foxglove_level(platform::LogLevel l) {
  switch (l) {
    case platform::LogLevel::debug: return foxglove::LogLevel::debug;
    case platform::LogLevel::info: return foxglove::LogLevel::info;
    case platform::LogLevel::warn: return foxglove::LogLevel::warning;
    case platform::LogLevel::error: return foxglove::LogLevel::error;
  }
  return foxglove::LogLevel::unknown;
}

constexpr std::array<std::string_view, kTopicCount> kTopicKeys{
    "health", "camera_image", "camera_overlay", "laser_scan", "points_labelled", "map_terrain", "tf",
    "log",    "can"};

}  // namespace

const std::string_view kHealthSchema = R"json({"title":"footing.Health","type":"object","properties":{
"timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}},
"mode":{"type":"string","enum":["normal","laser_only","no_laser"]},
"laser_ok":{"type":"boolean"},"camera_ok":{"type":"boolean"},"degraded":{"type":"boolean"},
"laser_age_ms":{"type":"number"},"camera_age_ms":{"type":"number"},
"laser_losses":{"type":"integer"},"camera_losses":{"type":"integer"},"can_errors":{"type":"integer"},"can_bus_off":{"type":"boolean"},
"heartbeat":{"type":"object","description":"the last PerceptionStatus sent on CAN"},
"zones":{"type":"object","description":"the last TerrainZones sent on CAN: near/mid/far x left/right"},
"pipeline":{"type":"object","description":"the terrain pipeline's counters"},
"loop":{"type":"object","properties":{"cycles":{"type":"integer"},"cycle_overruns":{"type":"integer"}}},
"live_view":{"type":"object","description":"the live view's own counters: clients, sent, dropped_slow_client, dropped_queue, refused_token, and per channel (channels.<topic>): published, throttled, dropped_queue, sent, dropped_slow_client"}},
"required":["timestamp","mode"]})json";

std::string_view topic_key(Topic t) noexcept {
  const auto i = static_cast<std::size_t>(t);
  return i < kTopicKeys.size() ? kTopicKeys[i] : std::string_view("unknown");
}

live_view::Encoder health_encoder(const live_view::Server* server) {
  return [server](Nanoseconds t, std::span<const std::byte> raw, std::string& out) {
    HealthSample s;
    if (!read_pod(raw, s)) return false;
    const auto& h = s.health;
    const auto& p = s.pipeline;
    json j{{"timestamp", time_json(t)},
           {"mode", platform::to_string(h.mode)},
           {"laser_ok", h.laser_ok},
           {"camera_ok", h.camera_ok},
           {"degraded", h.degraded},
           {"laser_age_ms", static_cast<double>(h.laser_age_ns) / static_cast<double>(kNsPerMs)},
           {"camera_age_ms", static_cast<double>(h.camera_age_ns) / static_cast<double>(kNsPerMs)},
           {"laser_losses", h.laser_losses},
           {"camera_losses", h.camera_losses},
           {"can_errors", h.can_errors},
           {"can_bus_off", h.can_bus_off},
           {"heartbeat", status_json(s.status)},
           {"zones", zones_json(s.zones)},
           {"pipeline",
            {{"scans", p.scans},
             {"scans_without_tilt", p.scans_without_tilt},
             {"images", p.images},
             {"points", p.points},
             {"points_labelled", p.points_labelled},
             {"frames_sent", p.frames_sent},
             {"frames_failed", p.frames_failed}}},
           {"loop", {{"cycles", s.cycles}, {"cycle_overruns", s.cycle_overruns}}}};
    if (server != nullptr) {
      const live_view::ServerCounters c = server->counters();
      j["live_view"] = {{"clients", c.clients_connected},
                        {"sent", c.messages_sent},
                        {"dropped_slow_client", c.dropped_slow_client},
                        {"dropped_queue", c.dropped_queue},
                        {"refused_token", c.refused_token}};
      json channels = json::object();
      for (std::size_t i = 0; i < kTopicCount; ++i) {
        const auto id = static_cast<live_view::ChannelId>(i + 1);
        const live_view::ChannelQueueCounters q = server->channel_counters(id);
        const live_view::ChannelDelivery d = server->channel_delivery(id);
        channels[std::string(topic_key(static_cast<Topic>(i)))] = {
            {"published", q.published},
            {"throttled", s.throttled[i]},
            {"dropped_queue", q.dropped()},
            {"sent", d.sent},
            {"dropped_slow_client", d.dropped_slow_client}};
      }
      j["live_view"]["channels"] = std::move(channels);
    }
    out = j.dump();
    return true;
  };
}

live_view::Encoder can_encoder() {
  return [](Nanoseconds t, std::span<const std::byte> raw, std::string& out) {
    CanSample s;
    if (!read_pod(raw, s)) return false;
    const loco::TxFrame& f = s.frame;
    out.clear();
    (void)foxglove::encode_can_frame(
        out, t, f.id, std::span<const std::uint8_t>(f.data, std::min<std::size_t>(f.len, loco::kFrameLen)),
        s.base_id, s.sent);
    return true;
  };
}

live_view::Encoder log_encoder() {
  return [](Nanoseconds t, std::span<const std::byte> raw, std::string& out) {
    LogSampleHeader h;
    if (!read_pod(raw, h) || raw.size() < sizeof h + h.site_len) return false;
    const char* site = reinterpret_cast<const char*>(raw.data() + sizeof h);
    const char* text = site + h.site_len;
    const std::size_t text_len = raw.size() - sizeof h - h.site_len;
    out.clear();
    // The site is the Log's name, as in footing-export's files.
    foxglove::encode_log(out, t, foxglove_level(static_cast<platform::LogLevel>(h.level)),
                         std::string_view(text, text_len),
                         h.site_len > 0 ? std::string_view(site, h.site_len) : std::string_view("footingd"));
    return true;
  };
}

live_view::Encoder image_encoder(int jpeg_quality) {
  // The encoder and the image are the server thread's (one per channel): they grow to
  // the first image's size and are reused.
  struct State {
    explicit State(int q) : jpeg(q) {}
    foxglove::JpegEncoder jpeg;
    ImageRgb8 image;
    std::vector<TerrainClass> labels;
  };
  auto st = std::make_shared<State>(jpeg_quality);
  return [st](Nanoseconds /*t*/, std::span<const std::byte> raw, std::string& out) {
    ImageHeader h;
    if (!read_pod(raw, h) || h.width <= 0 || h.height <= 0) return false;
    const auto pixels = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
    const std::size_t need = sizeof h + pixels * 3 + (h.with_labels != 0 ? pixels : 0);
    if (raw.size() != need) return false;
    if (st->image.width != h.width || st->image.height != h.height) st->image.resize(h.width, h.height);
    st->image.stamp_ns = h.stamp_ns;
    st->image.sequence = h.sequence;
    std::memcpy(st->image.data.data(), raw.data() + sizeof h, pixels * 3);
    if (h.with_labels != 0) {
      st->labels.resize(pixels);
      std::memcpy(st->labels.data(), raw.data() + sizeof h + pixels * 3, pixels);
      (void)tint_terrain_labels(st->labels, st->image);  // the palette's colours, as footing-export's
    }
    auto jpeg = st->jpeg.encode(st->image);
    if (!jpeg) return false;
    out.clear();
    foxglove::encode_compressed_image(out, h.stamp_ns, foxglove::kCameraFrame, *jpeg, "jpeg");
    return true;
  };
}

live_view::Encoder laser_scan_encoder() {
  auto scan = std::make_shared<LaserScan>();
  return [scan](Nanoseconds /*t*/, std::span<const std::byte> raw, std::string& out) {
    ScanHeader h;
    if (!read_pod(raw, h) || raw.size() != sizeof h + std::size_t{h.count} * sizeof(LaserStep)) return false;
    scan->host_stamp_ns = h.host_stamp_ns;
    scan->steps.resize(h.count);
    std::memcpy(scan->steps.data(), raw.data() + sizeof h, std::size_t{h.count} * sizeof(LaserStep));
    out.clear();
    (void)foxglove::encode_laser_scan(out, *scan, foxglove::kLaserFrame);
    return true;
  };
}

live_view::Encoder points_encoder() {
  struct State {
    PointCloud points;
    std::vector<TerrainClass> labels;
    std::vector<std::byte> scratch;
  };
  auto st = std::make_shared<State>();
  return [st](Nanoseconds /*t*/, std::span<const std::byte> raw, std::string& out) {
    PointsHeader h;
    if (!read_pod(raw, h) || raw.size() != sizeof h + std::size_t{h.count} * sizeof(PointRecord))
      return false;
    PointCloud& pc = st->points;
    pc.x_m.resize(h.count);
    pc.y_m.resize(h.count);
    pc.z_m.resize(h.count);
    pc.intensity.resize(h.count);
    st->labels.resize(h.count);
    for (std::uint32_t i = 0; i < h.count; ++i) {
      PointRecord r;
      std::memcpy(&r, raw.data() + sizeof h + i * sizeof(PointRecord), sizeof r);
      pc.x_m[i] = r.x_m;
      pc.y_m[i] = r.y_m;
      pc.z_m[i] = r.z_m;
      pc.intensity[i] = r.intensity;
      st->labels[i] = r.terrain;
    }
    out.clear();
    foxglove::encode_point_cloud(out, h.reference_ns, foxglove::kRobotFrame, pc, st->labels, st->scratch);
    return true;
  };
}

live_view::Encoder grid_encoder() {
  struct State {
    std::vector<TerrainClass> terrain;
    std::vector<std::uint8_t> confidence;
    std::vector<std::byte> scratch;
  };
  auto st = std::make_shared<State>();
  return [st](Nanoseconds /*t*/, std::span<const std::byte> raw, std::string& out) {
    GridHeader h;
    if (!read_pod(raw, h)) return false;
    const std::size_t cells = h.window.side * h.window.side;
    if (raw.size() != sizeof h + 2 * cells) return false;
    st->terrain.resize(cells);
    st->confidence.resize(cells);
    std::memcpy(st->terrain.data(), raw.data() + sizeof h, cells);
    std::memcpy(st->confidence.data(), raw.data() + sizeof h + cells, cells);
    out.clear();
    foxglove::encode_grid(out, foxglove::kOdomFrame,
                          {.stamp_ns = h.window.stamp_ns,
                           .origin_x_m = h.window.origin_x_m,
                           .origin_y_m = h.window.origin_y_m,
                           .cell_m = h.window.cell_m,
                           .columns = h.window.side,
                           .rows = h.window.side,
                           .terrain = st->terrain,
                           .confidence_pct = st->confidence},
                          st->scratch);
    return true;
  };
}

live_view::Encoder transforms_encoder() {
  return [](Nanoseconds /*t*/, std::span<const std::byte> raw, std::string& out) {
    TransformsSample s;
    if (!read_pod(raw, s) || s.count > s.transforms.size()) return false;
    out.clear();
    foxglove::encode_frame_transforms(out,
                                      std::span<const foxglove::Transform>(s.transforms.data(), s.count));
    return true;
  };
}

}  // namespace footing::daemon::live
