#include "footing/platform/config.hpp"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <system_error>
#include <utility>

#include "footing/core/laser_scan.hpp"
#include "footing/platform/camera_info_yaml.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/platform/yaml_document.hpp"
#include "footing/platform/yaml_schema.hpp"

namespace footing::platform {

namespace fs = std::filesystem;
using schema::Context;
using schema::Section;

namespace {

void read_laser(Section s, LaserConfig& c) {
  s.choice("backend", c.backend, {{"linux", Backend::linux_device}, {"sim", Backend::sim}}, schema::required);
  s.string("device", c.device, 0, 255);
  s.integer("first_step", c.first_step, 0, kUtm30lxLastStep);
  s.integer("last_step", c.last_step, 0, kUtm30lxLastStep);
  s.integer("cluster", c.cluster, 1, 99);
  s.choice("command", c.command, {{"ME", LaserCommand::me}, {"MD", LaserCommand::md}});
  if (c.first_step > c.last_step) {
    s.error_at("first_step", "first_step " + std::to_string(c.first_step) + " is after last_step " +
                                 std::to_string(c.last_step));
  }
  if (c.backend == Backend::linux_device && c.device.empty()) {
    s.error_at("backend", "the linux backend needs laser.device (\"/dev/hokuyo\" or \"host:port\")");
  }
  if (!c.device.empty() && c.device.front() != '/') {
    const auto colon = c.device.rfind(':');
    unsigned port = 0;
    const char* begin = c.device.data() + (colon == std::string::npos ? 0 : colon + 1);
    const char* end = c.device.data() + c.device.size();
    const auto [ptr, ec] = std::from_chars(begin, end, port);
    if (colon == std::string::npos || colon == 0 || ec != std::errc{} || ptr != end || port == 0 ||
        port > 65535) {
      s.error_at("device",
                 "\"" + c.device + "\" is neither an absolute device path nor host:port (port 1..65535)");
    } else {
      c.tcp = true;
      c.host = c.device.substr(0, colon);
      c.port = static_cast<std::uint16_t>(port);
    }
  }
}

void read_tilt(Section s, TiltConfig& c) {
  s.choice("backend", c.backend, {{"linux", Backend::linux_device}, {"sim", Backend::sim}});
  s.integer("pwm_chip", c.pwm_chip, 0, 63);
  s.integer("pwm_channel", c.pwm_channel, 0, 15);
  s.real("min_angle_deg", c.min_angle_deg, -90.0, 90.0);
  s.real("max_angle_deg", c.max_angle_deg, -90.0, 90.0);
  s.real("period_s", c.period_s, 0.2, 60.0);
  s.string("gpio_chip", c.gpio_chip, 1, 63);
  s.integer("index_line", c.index_line, 0, 511);
  if (!(c.min_angle_deg < c.max_angle_deg)) {
    s.error_at("min_angle_deg", "min_angle_deg must be below max_angle_deg");
  }
}

// The calibration file, read by start-up's own camera_info reader (its whole schema, and
// the size this camera is configured for); its errors are reported with the
// configuration's, each naming the calibration file and the key that refers to it.
void check_camera_info(Context& ctx, const CameraConfig& cam, Section& camera_section) {
  const std::string path = cam.calibration_file.string();
  auto info = geometry::tools::load_camera_info(path, geometry::tools::ImageSize{cam.width, cam.height});
  if (info) return;
  const std::string referenced_by = " (referenced by " + camera_section.key_path("calibration_file") + ")";
  for (ConfigError& e : info.error().errors) {
    if (e.line == 0 && e.path.empty()) {
      // The file as a whole (unreadable, too large): reported at the key that names it.
      camera_section.error_at("calibration_file", path + ": " + e.message);
      continue;
    }
    if (e.message.starts_with("YAML syntax error")) e.message += referenced_by;
    ctx.errors.push_back(std::move(e));
  }
}

void read_camera(Context& ctx, Section s, CameraConfig& c) {
  s.choice("backend", c.backend, {{"linux", Backend::linux_device}, {"sim", Backend::sim}}, schema::required);
  s.boolean("enabled", c.enabled);
  s.string("device", c.device, 1, 255);
  s.integer("width", c.width, 16, 4096);
  s.integer("height", c.height, 16, 4096);
  s.integer("fps", c.fps, 1, 120);
  s.choice("pixel_format", c.pixel_format, {{"yuyv", PixelFormat::yuyv}, {"mjpeg", PixelFormat::mjpeg}});
  s.auto_or_integer("exposure", c.exposure_us, 1, 1'000'000);
  s.auto_or_integer("white_balance", c.white_balance_k, 2000, 10000);
  s.path("calibration_file", c.calibration_file, c.enabled ? schema::required : schema::optional);
  s.path("extrinsics_file", c.extrinsics_file);
  if (c.enabled && !c.calibration_file.empty()) check_camera_info(ctx, c, s);
  if (!c.extrinsics_file.empty()) (void)ctx.load_other(c.extrinsics_file, s, "extrinsics_file");
}

void read_can(Section s, CanConfig& c) {
  s.choice("backend", c.backend, {{"linux", Backend::linux_device}, {"sim", Backend::sim}}, schema::required);
  s.string("interface", c.interface, 1, 15);
  s.integer("base_id", c.base_id, 0, 0x7F9);  // base + 0..6 within 11 bits
  s.real("heartbeat_hz", c.heartbeat_hz, 1.0, 100.0);
  s.real("terrain_hz", c.terrain_hz, 1.0, 200.0);
}

void read_perception(Section s, PerceptionConfig& c) {
  s.choice("segmenter", c.segmenter,
           {{"felzenszwalb", Segmenter::felzenszwalb}, {"laser_only", Segmenter::laser_only}});
  s.choice("classifier", c.classifier,
           {{"simple", ClassifierMethod::simple},
            {"probability", ClassifierMethod::probability},
            {"majority", ClassifierMethod::majority},
            {"probability_vote", ClassifierMethod::probability_vote},
            {"likelihood", ClassifierMethod::likelihood}});
  s.path("model_file", c.model_file);
  s.real("segment_fps", c.segment_fps, 1.0, 120.0);
  s.real("segment_scale", c.segment_scale, 0.5, 1.0);
  if (c.segment_scale != 1.0 && c.segment_scale != 0.5) s.error_at("segment_scale", "must be 1 or 0.5");
  if (Section f = s.section("felzenszwalb"); f.present()) {
    f.real("sigma", c.felzenszwalb_sigma, 0.0, 10.0);
    f.real("k", c.felzenszwalb_k, 1.0, 100000.0);
    f.integer("min_size", c.felzenszwalb_min_size, 1, 1'000'000);
  }
}

void read_thread(Section s, ThreadRealtime& t) {
  s.integer("priority", t.priority, 0, 99);
  s.integer("cpu", t.cpu, -1, 1023);
}

void read_realtime(Section s, RealtimeConfig& c) {
  s.boolean("enabled", c.enabled);
  s.boolean("lock_memory", c.lock_memory);
  if (Section t = s.section("threads"); t.present()) {
    read_thread(t.section("laser"), c.laser);
    read_thread(t.section("camera"), c.camera);
    read_thread(t.section("pipeline"), c.pipeline);
    read_thread(t.section("can"), c.can);
  }
}

void read_logging(Section s, LoggingConfig& c) {
  s.choice("level", c.level,
           {{"debug", LogLevel::debug},
            {"info", LogLevel::info},
            {"warn", LogLevel::warn},
            {"error", LogLevel::error}});
  s.choice("sink", c.sink, {{"stderr", LogSink::stderr_sink}, {"journal", LogSink::journal}});
  s.real("rate_limit_per_s", c.rate_limit_per_s, 0.1, 1000.0);
  s.integer("burst", c.burst, 1, 10000);
}

void read_health(Section s, HealthConfig& c) {
  s.integer("laser_timeout_ms", c.laser_timeout_ms, 10, 60000);
  s.integer("camera_timeout_ms", c.camera_timeout_ms, 10, 60000);
}

void read_queues(Section s, QueueConfig& c) {
  s.integer("scans", c.scans, 3, 1024);
  s.integer("frames", c.frames, 3, 256);
}

void read_record(Section s, RecordConfig& c) {
  s.path("dir", c.dir, schema::optional, /*must_exist=*/false);
  s.integer("max_bytes", c.max_bytes, std::int64_t{1} << 20, std::int64_t{16} << 40);
  s.integer("segment_bytes", c.segment_bytes, std::int64_t{64} << 10, std::int64_t{16} << 40);
  if (c.segment_bytes > c.max_bytes / 2) {
    s.error_at("segment_bytes", "segment_bytes " + std::to_string(c.segment_bytes) +
                                    " is more than half of max_bytes " + std::to_string(c.max_bytes) +
                                    " (rotation needs room for two segments)");
  }
}

void read_mount(Section s, MountConfig& c) {
  s.vec3("tilt_axis_m", c.tilt_axis_m);
  s.vec3("laser_offset_m", c.laser_offset_m);
  s.vec3("camera_position_m", c.camera_position_m);
  s.vec3("camera_rpy_deg", c.camera_rpy_deg);
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::abs(c.camera_rpy_deg[i]) > 360.0) {
      s.error_at("camera_rpy_deg", "angles must be within [-360, 360] degrees");
      break;
    }
  }
}

void read_sim(Section s, SimConfig& c) {
  s.string("scene", c.scene, 1, 4095);
  s.integer("seed", c.seed, 0, std::numeric_limits<std::int64_t>::max());
  s.integer("training_per_material", c.training_per_material, 25'000, 5'000'000);
  s.choice("camera_source", c.camera_source,
           {{"render", SimCameraSource::render}, {"still", SimCameraSource::still}});
  s.string("laser_link", c.laser_link, 0, 255);
  s.boolean("monitor", c.monitor);
  if (!c.laser_link.empty() && c.laser_link.front() != '/') {
    s.error_at("laser_link", "laser_link must be an absolute path");
  }
}

void read_live_view(Section s, LiveViewConfig& c) {
  s.boolean("enabled", c.enabled);
  s.string("bind_address", c.bind_address, 1, 63);
  s.integer("port", c.port, 0, 65535);
  s.real("max_rate_hz", c.max_rate_hz, 0.1, 100.0);
  s.string("token", c.token, 0, 255);
  s.integer("client_buffer_kib", c.client_buffer_kib, 16, 65536);
  // Numeric only: the server binds exactly this address, no name lookup at start.
  in6_addr scratch{};
  if (::inet_pton(AF_INET, c.bind_address.c_str(), &scratch) != 1 &&
      ::inet_pton(AF_INET6, c.bind_address.c_str(), &scratch) != 1) {
    s.error_at("bind_address",
               "\"" + c.bind_address + "\" is not a numeric IPv4 or IPv6 address (e.g. 127.0.0.1)");
  }
  const bool token_ok = std::all_of(c.token.begin(), c.token.end(), [](char ch) {
    return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-' ||
           ch == '_' || ch == '.' || ch == '~';
  });
  if (!token_ok)
    s.error_at("token", "the token may hold only A-Z a-z 0-9 - _ . ~ (it travels in a URL query)");
}

void read_map(Section s, MapConfig& c) {
  s.boolean("enabled", c.enabled);
  s.real("cell_m", c.cell_m, 0.01, 0.5);
  s.integer("cells", c.cells, 16, 400);
  s.integer("update_period_ms", c.update_period_ms, 0, 1000);
  if (Section a = s.section("ability"); a.present()) {
    a.real("max_step_m", c.max_step_m, 0.01, 1.0);
    a.real("max_slope_deg", c.max_slope_deg, 1.0, 60.0);
    a.real("max_roughness_m", c.max_roughness_m, 0.005, 0.5);
    a.real("max_gap_m", c.max_gap_m, 0.02, 2.0);
    a.real("gap_depth_m", c.gap_depth_m, 0.01, 1.0);
    a.real("gap_close_radius_m", c.gap_close_radius_m, 0.05, 2.0);
    a.real("free_min_score", c.free_min_score, 0.05, 0.95);
    if (!(c.gap_close_radius_m > c.max_gap_m)) {
      a.error_at("gap_close_radius_m",
                 "gap_close_radius_m must be above max_gap_m (else no gap is ever closed)");
    }
  }
  // The window must hold the sensor's look-ahead: the shape zones reach 1.15 m ahead of
  // the robot origin and the hazard search 4 m; below 2.5 m the zones fall off its edge.
  if (static_cast<double>(c.cells) * c.cell_m < 2.5) {
    s.error_at("cells",
               "the window (cells x cell_m = " + std::to_string(static_cast<double>(c.cells) * c.cell_m) +
                   " m) must be at least 2.5 m across");
  }
}

std::expected<DaemonConfig, ConfigErrors> load_node(Context& ctx, const YAML::Node& root) {
  DaemonConfig cfg;
  if (!root.IsDefined() || root.IsNull()) {
    ctx.error_plain(0, 0, "", "the file is empty: laser, camera and can sections are required");
    return std::unexpected(std::move(ctx.errors));
  }
  Section top(ctx, root, "", ctx.file);
  if (!top.is_map()) return std::unexpected(std::move(ctx.errors));
  read_laser(top.section("laser", schema::required), cfg.laser);
  read_tilt(top.section("tilt"), cfg.tilt);
  read_camera(ctx, top.section("camera", schema::required), cfg.camera);
  read_can(top.section("can", schema::required), cfg.can);
  read_perception(top.section("perception"), cfg.perception);
  read_realtime(top.section("realtime"), cfg.realtime);
  read_logging(top.section("logging"), cfg.logging);
  read_health(top.section("health"), cfg.health);
  read_queues(top.section("queues"), cfg.queues);
  read_record(top.section("record"), cfg.record);
  read_mount(top.section("mount"), cfg.mount);
  read_sim(top.section("sim"), cfg.sim);
  read_live_view(top.section("live_view"), cfg.live_view);
  read_map(top.section("map"), cfg.map);
  top.finish();
  if (!ctx.errors.empty()) return std::unexpected(std::move(ctx).sorted_errors());
  return cfg;
}

}  // namespace

std::expected<DaemonConfig, ConfigErrors> load_config_string(std::string_view yaml,
                                                             std::string_view file_name,
                                                             const fs::path& base_dir) {
  Context ctx;
  ctx.file = std::string(file_name);
  ctx.base_dir = base_dir;
  auto doc = parse_yaml_document(yaml, kMaxConfigYamlBytes);
  if (!doc) {
    ctx.yaml_error(doc.error());
    return std::unexpected(std::move(ctx.errors));
  }
  const YAML::Node root = *doc;
  try {
    return load_node(ctx, root);
  } catch (const YAML::Exception& e) {  // defensive: the schema never indexes a wrong node kind
    ctx.error_plain(e.mark.line + 1, e.mark.column + 1, "", std::string("YAML error: ") + e.msg);
    return std::unexpected(std::move(ctx.errors));
  }
}

std::expected<DaemonConfig, ConfigErrors> load_config_file(const fs::path& file) {
  auto text = read_file(file, kMaxConfigYamlBytes);
  if (!text)
    return std::unexpected(
        ConfigErrors{{file.string(), 0, 0, "", reason_after_path(file.string(), text.error())}});
  fs::path base = file.parent_path();
  if (base.empty()) base = ".";
  return load_config_string(*text, file.string(), base);
}

std::string_view to_string(Backend b) noexcept {
  switch (b) {
    case Backend::linux_device: return "linux";
    case Backend::sim: return "sim";
  }
  return "?";
}

}  // namespace footing::platform
