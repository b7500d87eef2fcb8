// The live view's JSON: snapshots in, one message in the channel's schema out. On the
// live view server's thread (allocates freely). The foxglove.* schemas follow
// @foxglove/schemas' JSON Schemas for the fields we send.
#include "live_encoders.hpp"

#include <nlohmann/json.hpp>

#include <cstring>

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

json change_json(const loco::TerrainChange& m) {
  return {{"distance_mm", m.distance_mm},
          {"no_change", m.distance_mm == loco::kNoChange_mm},
          {"distance_sigma_mm", m.distance_sigma_mm},
          {"current_class", terrain_name(m.current_class)},
          {"current_confidence_pct", m.current_confidence_pct},
          {"next_class", terrain_name(m.next_class)},
          {"next_confidence_pct", m.next_confidence_pct}};
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(std::span<const std::byte> in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const auto v = (std::to_integer<std::uint32_t>(in[i]) << 16) |
                   (std::to_integer<std::uint32_t>(in[i + 1]) << 8) |
                   std::to_integer<std::uint32_t>(in[i + 2]);
    out += kBase64[(v >> 18) & 63U];
    out += kBase64[(v >> 12) & 63U];
    out += kBase64[(v >> 6) & 63U];
    out += kBase64[v & 63U];
  }
  if (i < in.size()) {
    std::uint32_t v = std::to_integer<std::uint32_t>(in[i]) << 16;
    if (i + 1 < in.size()) v |= std::to_integer<std::uint32_t>(in[i + 1]) << 8;
    out += kBase64[(v >> 18) & 63U];
    out += kBase64[(v >> 12) & 63U];
    out += i + 1 < in.size() ? kBase64[(v >> 6) & 63U] : '=';
    out += '=';
  }
  return out;
}

int foxglove_level(platform::LogLevel l) {
  switch (l) {  // foxglove.LogLevel: UNKNOWN 0, DEBUG 1, INFO 2, WARNING 3, ERROR 4, FATAL 5
    case platform::LogLevel::debug: return 1;
    case platform::LogLevel::info: return 2;
    case platform::LogLevel::warn: return 3;
    case platform::LogLevel::error: return 4;
  }
  return 0;
}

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
"live_view":{"type":"object","description":"the live view's own counters: clients, sent, dropped_slow_client, dropped_queue, refused_token"}},
"required":["timestamp","mode"]})json";

const std::string_view kCanFrameSchema = R"json({"title":"footing.CanFrame","type":"object","properties":{
"timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}},
"id":{"type":"integer","description":"11-bit CAN identifier"},
"name":{"type":"string","enum":["TerrainZones","TerrainChange","PerceptionStatus","unknown"]},
"data":{"type":"string","description":"the 8 data bytes, hexadecimal"},
"alive_counter":{"type":"integer","minimum":0,"maximum":15},
"sent":{"type":"boolean","description":"the CAN backend took the frame"},
"decode":{"type":"string","description":"locomotion_if's decode status: ok, or why not"},
"message":{"type":"object","description":"the decoded signals (footing.dbc)"}},
"required":["timestamp","id","name","data"]})json";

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
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned i = 0; i < f.len && i < loco::kFrameLen; ++i) {
      hex += kHex[f.data[i] >> 4];
      hex += kHex[f.data[i] & 15U];
    }
    json j{{"timestamp", time_json(t)},
           {"id", f.id},
           {"data", hex},
           {"sent", s.sent},
           {"alive_counter", loco::alive_counter(f.data)}};
    const int offset = static_cast<int>(f.id) - static_cast<int>(s.base_id);
    loco::DecodeStatus st = loco::DecodeStatus::ok;
    json message = json::object();
    if (offset == 0) {
      loco::TerrainZones m;
      st = loco::decode(f.data, f.len, m);
      message = zones_json(m);
    } else if (offset == 1) {
      loco::TerrainChange m;
      st = loco::decode(f.data, f.len, m);
      message = change_json(m);
    } else if (offset == 2) {
      loco::PerceptionStatus m;
      st = loco::decode(f.data, f.len, m);
      message = status_json(m);
    }
    const bool known = offset >= 0 && offset < loco::kMessageCount;
    j["name"] = known ? loco::kMessages[offset].name : "unknown";
    j["decode"] = known ? loco::to_string(st) : "unknown id";
    if (known && st == loco::DecodeStatus::ok) j["message"] = std::move(message);
    out = j.dump();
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
    // error_handler_t::replace: a line cut inside a UTF-8 sequence still goes out.
    out = json{
        {"timestamp", time_json(t)},
        {"level", foxglove_level(static_cast<platform::LogLevel>(h.level))},
        {"message", std::string(text, text_len)},
        {"name", "footingd"},
        {"file", std::string(site, h.site_len)},
        {"line",
         0}}.dump(-1, ' ', false, json::error_handler_t::replace);
    return true;
  };
}

live_view::Encoder points_encoder() {
  return [](Nanoseconds t, std::span<const std::byte> raw, std::string& out) {
    PointsHeader h;
    if (!read_pod(raw, h) || raw.size() != sizeof h + std::size_t{h.count} * kPointRecordBytes) return false;
    auto field = [](const char* name, int offset, int type) {
      return json{{"name", name}, {"offset", offset}, {"type", type}};
    };
    out = json{{"timestamp", time_json(t)},
               {"frame_id", "robot"},
               {"pose",
                {{"position", {{"x", 0}, {"y", 0}, {"z", 0}}},
                 {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}}},
               {"point_stride", kPointRecordBytes},
               {"fields",
                json::array({field("x", 0, 7), field("y", 4, 7), field("z", 8, 7), field("class", 12, 1)})},
               {"data", base64(raw.subspan(sizeof h))}}
              .dump();
    return true;
  };
}

}  // namespace footing::daemon::live
