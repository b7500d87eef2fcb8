// Configuration loader: every kind of refusal names the key path and its line:column.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "footing/platform/config.hpp"

namespace fs = std::filesystem;
using namespace footing::platform;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

// A minimal valid configuration; calibration resolves against the examples directory.
const std::string kMinimal = R"(laser:
  backend: sim
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
can:
  backend: sim
)";

std::expected<DaemonConfig, ConfigErrors> load(const std::string& text) {
  return load_config_string(text, "test.yaml", kExamples);
}

std::string all(const ConfigErrors& errors) {
  std::string out;
  for (const auto& e : errors) out += format(e) + "\n";
  return out;
}

bool has_error(const ConfigErrors& errors, const std::string& path, int line, const std::string& fragment) {
  return std::any_of(errors.begin(), errors.end(), [&](const ConfigError& e) {
    return e.path == path && (line == 0 || e.line == line) && e.message.find(fragment) != std::string::npos;
  });
}

}  // namespace

TEST_CASE("the shipped example configurations are valid", "[config]") {
  for (const char* name : {"sim.yaml", "robot.yaml"}) {
    auto cfg = load_config_file(kExamples / name);
    INFO(name << "\n" << (cfg ? std::string() : all(cfg.error())));
    REQUIRE(cfg.has_value());
  }
  auto robot = load_config_file(kExamples / "robot.yaml");
  REQUIRE(robot.has_value());
  CHECK(robot->laser.backend == Backend::linux_device);
  CHECK(robot->laser.device == "/dev/hokuyo");
  CHECK_FALSE(robot->laser.tcp);
  CHECK(robot->laser.first_step == 180);
  CHECK(robot->laser.last_step == 900);
  CHECK(robot->camera.pixel_format == PixelFormat::mjpeg);
  CHECK(robot->camera.exposure_us == 0);  // auto
  CHECK(robot->can.base_id == 0x120);
  CHECK(robot->realtime.enabled);
  CHECK(robot->realtime.laser.priority == 80);
  CHECK(robot->realtime.laser.cpu == 1);
  CHECK(robot->logging.sink == LogSink::journal);
  CHECK(robot->record.max_bytes == 4294967296ULL);
  CHECK(robot->camera.calibration_file == (kExamples / "camera_info_640x480.yaml").lexically_normal());
}

TEST_CASE("defaults fill what a minimal file leaves out", "[config]") {
  auto cfg = load(kMinimal);
  INFO((cfg ? std::string() : all(cfg.error())));
  REQUIRE(cfg.has_value());
  CHECK(cfg->laser.last_step == 1080);
  CHECK(cfg->laser.command == LaserCommand::me);
  CHECK(cfg->camera.width == 640);
  CHECK(cfg->perception.felzenszwalb_k == Approx(300.0));
  CHECK_FALSE(cfg->realtime.enabled);
  CHECK(cfg->logging.level == LogLevel::info);
  CHECK(cfg->record.dir.empty());
}

TEST_CASE("an unknown key is refused with its path, position and a suggestion", "[config]") {
  auto cfg = load(kMinimal + "  heartbeat_hzz: 10\n");
  REQUIRE_FALSE(cfg.has_value());
  REQUIRE(cfg.error().size() == 1);
  const ConfigError& e = cfg.error()[0];
  CHECK(e.path == "can.heartbeat_hzz");
  CHECK(e.line == 8);
  CHECK(e.column == 3);
  CHECK(e.message == "unknown key (did you mean heartbeat_hz?)");
  CHECK(format(e) == "test.yaml:8:3: can.heartbeat_hzz: unknown key (did you mean heartbeat_hz?)");
}

TEST_CASE("an unknown section is refused", "[config]") {
  auto cfg = load(kMinimal + "lidar:\n  backend: sim\n");
  REQUIRE_FALSE(cfg.has_value());
  CHECK(has_error(cfg.error(), "lidar", 8, "unknown key"));
}

TEST_CASE("wrong types are refused with what was found", "[config]") {
  auto cfg = load(R"(laser:
  backend: sim
  first_step: twelve
  cluster: "2"
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
  width: [640]
  enabled: yes
can:
  backend: sim
  heartbeat_hz: fast
realtime: true
)");
  REQUIRE_FALSE(cfg.has_value());
  const auto& errors = cfg.error();
  INFO(all(errors));
  CHECK(has_error(errors, "laser.first_step", 3, "expected an integer, got \"twelve\""));
  CHECK(has_error(errors, "laser.cluster", 4, "expected an integer, got the string \"2\""));
  CHECK(has_error(errors, "camera.width", 8, "expected an integer, got a list"));
  CHECK(has_error(errors, "camera.enabled", 9, "expected true or false"));
  CHECK(has_error(errors, "can.heartbeat_hz", 12, "expected a number"));
  CHECK(has_error(errors, "realtime", 13, "expected a map"));
  CHECK(errors.size() == 6);
  // Every error is reported, in file order.
  CHECK(std::is_sorted(errors.begin(), errors.end(),
                       [](const ConfigError& a, const ConfigError& b) { return a.line < b.line; }));
}

TEST_CASE("out-of-range values are refused with the range", "[config]") {
  auto cfg = load(kMinimal + R"(  base_id: 0x800
  terrain_hz: 0.5
perception:
  felzenszwalb:
    k: 0
    min_size: -3
)");
  REQUIRE_FALSE(cfg.has_value());
  const auto& errors = cfg.error();
  INFO(all(errors));
  CHECK(has_error(errors, "can.base_id", 8, "2048 is out of range [0, 2041]"));
  CHECK(has_error(errors, "can.terrain_hz", 9, "0.5 is out of range [1, 200]"));
  CHECK(has_error(errors, "perception.felzenszwalb.k", 12, "out of range"));
  CHECK(has_error(errors, "perception.felzenszwalb.min_size", 13, "-3 is out of range"));
  CHECK(errors.size() == 4);
}

TEST_CASE("perception.segment_scale is 1 (default) or 0.5", "[config]") {
  auto def = load(kMinimal);
  REQUIRE(def.has_value());
  CHECK(def->perception.segment_scale == 1.0);
  auto half = load(kMinimal + "perception:\n  segment_scale: 0.5\n");
  REQUIRE(half.has_value());
  CHECK(half->perception.segment_scale == 0.5);
  auto bad = load(kMinimal + "perception:\n  segment_scale: 0.75\n");
  REQUIRE_FALSE(bad.has_value());
  INFO(all(bad.error()));
  CHECK(has_error(bad.error(), "perception.segment_scale", 9, "must be 1 or 0.5"));
  CHECK(bad.error().size() == 1);
  auto out = load(kMinimal + "perception:\n  segment_scale: 2\n");
  REQUIRE_FALSE(out.has_value());
  CHECK(has_error(out.error(), "perception.segment_scale", 9, "out of range"));
}

TEST_CASE("integers are decimal or 0x hexadecimal, never octal", "[config]") {
  auto cfg = load(kMinimal + "  base_id: 0x1F0\nlaser_dummy: 1\n");
  REQUIRE_FALSE(cfg.has_value());  // laser_dummy is unknown...
  CHECK(cfg.error().size() == 1);  // ...and 0x1F0 was accepted
  auto dec = load(R"(laser:
  backend: sim
  first_step: 010
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
can:
  backend: sim
)");
  REQUIRE(dec.has_value());
  CHECK(dec->laser.first_step == 10);
}

TEST_CASE("enumerations list the accepted names", "[config]") {
  auto cfg = load(R"(laser:
  backend: serial
  command: MS
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
can:
  backend: sim
logging:
  sink: syslog
)");
  REQUIRE_FALSE(cfg.has_value());
  INFO(all(cfg.error()));
  CHECK(has_error(cfg.error(), "laser.backend", 2, "expected one of linux | sim, got \"serial\""));
  CHECK(has_error(cfg.error(), "laser.command", 3, "expected one of ME | MD"));
  CHECK(has_error(cfg.error(), "logging.sink", 10, "expected one of stderr | journal"));
}

TEST_CASE("required sections and keys, and cross-field rules", "[config]") {
  auto cfg = load(R"(laser:
  backend: linux
  first_step: 900
  last_step: 100
tilt:
  min_angle_deg: 30
  max_angle_deg: 10
record:
  max_bytes: 1048576
  segment_bytes: 1048576
)");
  REQUIRE_FALSE(cfg.has_value());
  const auto& errors = cfg.error();
  INFO(all(errors));
  CHECK(has_error(errors, "camera", 0, "required section is missing"));
  CHECK(has_error(errors, "can", 0, "required section is missing"));
  CHECK(has_error(errors, "laser.first_step", 3, "is after last_step 100"));
  CHECK(has_error(errors, "laser.backend", 2, "needs laser.device"));
  CHECK(has_error(errors, "tilt.min_angle_deg", 6, "below max_angle_deg"));
  CHECK(has_error(errors, "record.segment_bytes", 10, "more than half of max_bytes"));
}

TEST_CASE("a laser device is a path or host:port", "[config]") {
  auto tcp = load(R"(laser:
  backend: linux
  device: 192.168.0.10:10940
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
can:
  backend: sim
)");
  REQUIRE(tcp.has_value());
  CHECK(tcp->laser.tcp);
  CHECK(tcp->laser.host == "192.168.0.10");
  CHECK(tcp->laser.port == 10940);
  auto bad = load(R"(laser:
  backend: linux
  device: hokuyo:99999
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
can:
  backend: sim
)");
  REQUIRE_FALSE(bad.has_value());
  CHECK(has_error(bad.error(), "laser.device", 3, "neither an absolute device path nor host:port"));
}

TEST_CASE("duplicate keys and YAML syntax errors are refused", "[config]") {
  auto dup = load(kMinimal + "  backend: linux\n");
  REQUIRE_FALSE(dup.has_value());
  CHECK(has_error(dup.error(), "can.backend", 8, "duplicate key"));

  auto syntax = load("laser: {backend: sim\ncamera: [\n");
  REQUIRE_FALSE(syntax.has_value());
  REQUIRE(syntax.error().size() == 1);
  CHECK(syntax.error()[0].line > 0);
  CHECK(syntax.error()[0].message.find("YAML syntax error") == 0);

  auto empty = load("");
  REQUIRE_FALSE(empty.has_value());
  CHECK(empty.error()[0].message.find("empty") != std::string::npos);

  auto missing = load_config_file("/nonexistent/footing.yaml");
  REQUIRE_FALSE(missing.has_value());
  CHECK(format(missing.error()[0]) == "/nonexistent/footing.yaml: cannot open: No such file or directory");
}

TEST_CASE("calibration files are checked by path and content", "[config]") {
  auto missing = load(R"(laser:
  backend: sim
camera:
  backend: sim
  calibration_file: nowhere.yaml
can:
  backend: sim
)");
  REQUIRE_FALSE(missing.has_value());
  CHECK(has_error(missing.error(), "camera.calibration_file", 5, "no such file"));

  // A calibration for another resolution, with a short camera matrix.
  const fs::path dir = fs::temp_directory_path() / "footing_test_config";
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "cam.yaml");
    f << "image_width: 320\nimage_height: 240\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 2, x]\n";
  }
  auto wrong = load_config_string(R"(laser:
  backend: sim
camera:
  backend: sim
  calibration_file: cam.yaml
can:
  backend: sim
)",
                                  "t.yaml", dir);
  REQUIRE_FALSE(wrong.has_value());
  INFO(all(wrong.error()));
  const std::string cam = (dir / "cam.yaml").string();
  CHECK(std::any_of(wrong.error().begin(), wrong.error().end(), [&](const ConfigError& e) {
    return e.file == cam && e.line == 1 && e.message.find("calibration is for 320x240") != std::string::npos;
  }));
  CHECK(std::any_of(wrong.error().begin(), wrong.error().end(), [&](const ConfigError& e) {
    return e.file == cam && e.path == "camera_matrix.data" &&
           e.message.find("list of 9 numbers") != std::string::npos;
  }));

  // With the camera disabled no calibration is needed.
  auto disabled =
      load("laser: {backend: sim}\ncamera: {backend: sim, enabled: false}\ncan: {backend: sim}\n");
  INFO((disabled ? std::string() : all(disabled.error())));
  CHECK(disabled.has_value());
  fs::remove_all(dir);
}

TEST_CASE("auto-or-number fields", "[config]") {
  auto cfg = load(R"(laser:
  backend: sim
camera:
  backend: sim
  calibration_file: camera_info_640x480.yaml
  exposure: 8000
  white_balance: 1000
can:
  backend: sim
)");
  REQUIRE_FALSE(cfg.has_value());
  CHECK(cfg.error().size() == 1);
  CHECK(has_error(cfg.error(), "camera.white_balance", 7, "1000 is out of range [2000, 10000] (or auto)"));
}

TEST_CASE("mount vectors and the sim section", "[config]") {
  // The same mount and sim sections, with the camera's yaw written as `yaw`.
  auto with_yaw = [](const std::string& yaw) {
    return load(std::string(kMinimal) + "mount:\n  tilt_axis_m: [0.2, 0.0, 0.4]\n  camera_rpy_deg: [0, 30, " +
                yaw + "]\nsim:\n  scene: sidewalk2\n  camera_source: still\n  monitor: false\n");
  };
  auto hex = with_yaw("0x0");
  REQUIRE_FALSE(hex.has_value());  // 0x0 is an integer string, not a real: refused
  INFO(all(hex.error()));
  CHECK(has_error(hex.error(), "mount.camera_rpy_deg[2]", 0, "expected a number"));

  auto good = with_yaw("5");
  REQUIRE(good.has_value());
  CHECK(good->mount.tilt_axis_m == std::array<double, 3>{0.2, 0.0, 0.4});
  CHECK(good->mount.camera_rpy_deg == std::array<double, 3>{0.0, 30.0, 5.0});
  CHECK(good->mount.laser_offset_m == std::array<double, 3>{0.0, 0.0, 0.0});  // default
  CHECK(good->sim.scene == "sidewalk2");
  CHECK(good->sim.camera_source == SimCameraSource::still);
  CHECK_FALSE(good->sim.monitor);

  auto bad = load(std::string(kMinimal) + R"(mount:
  tilt_axis_m: [0.2, 0.0]
  camera_rpy_deg: [0, 400, 0]
sim:
  camera_source: photo
  laser_link: relative/path
  training_per_material: 10
)");
  REQUIRE_FALSE(bad.has_value());
  const auto& errors = bad.error();
  INFO(all(errors));
  CHECK(has_error(errors, "mount.tilt_axis_m", 0, "expected a list of 3 numbers, got 2 items"));
  CHECK(has_error(errors, "mount.camera_rpy_deg", 0, "within [-360, 360]"));
  CHECK(has_error(errors, "sim.camera_source", 0, "render | still"));
  CHECK(has_error(errors, "sim.laser_link", 0, "absolute path"));
  CHECK(has_error(errors, "sim.training_per_material", 0, "out of range"));
}

TEST_CASE("the live_view section: off by default, localhost, every key checked", "[config]") {
  auto plain = load(kMinimal);
  REQUIRE(plain.has_value());
  CHECK_FALSE(plain->live_view.enabled);
  CHECK(plain->live_view.bind_address == "127.0.0.1");
  CHECK(plain->live_view.port == 8765);
  CHECK(plain->live_view.token.empty());

  auto good = load(std::string(kMinimal) +
                   "live_view:\n  enabled: true\n  bind_address: \"::1\"\n  port: 0\n  max_rate_hz: 2.5\n"
                   "  token: abc-DEF_1.~\n  client_buffer_kib: 64\n");
  REQUIRE(good.has_value());
  CHECK(good->live_view.enabled);
  CHECK(good->live_view.bind_address == "::1");
  CHECK(good->live_view.port == 0);
  CHECK(good->live_view.max_rate_hz == 2.5);
  CHECK(good->live_view.token == "abc-DEF_1.~");
  CHECK(good->live_view.client_buffer_kib == 64);

  auto bad = load(std::string(kMinimal) + R"(live_view:
  enabled: yes please
  bind_address: localhost
  port: 70000
  max_rate_hz: 0
  token: "a b&c"
  client_buffer_kib: 1
  tokn: x
)");
  REQUIRE_FALSE(bad.has_value());
  const auto& errors = bad.error();
  INFO(all(errors));
  CHECK(has_error(errors, "live_view.enabled", 0, ""));
  CHECK(has_error(errors, "live_view.bind_address", 0, "not a numeric IPv4 or IPv6 address"));
  CHECK(has_error(errors, "live_view.port", 0, "out of range"));
  CHECK(has_error(errors, "live_view.max_rate_hz", 0, "out of range"));
  CHECK(has_error(errors, "live_view.token", 0, "A-Z a-z 0-9"));
  CHECK(has_error(errors, "live_view.client_buffer_kib", 0, "out of range"));
  CHECK(has_error(errors, "live_view.tokn", 0, ""));
}

TEST_CASE("can.base_id leaves room for the seven ids base + 0..6 (footing-terrain-2)", "[config]") {
  auto top = load(kMinimal + "  base_id: 0x7F9\n");
  REQUIRE(top.has_value());
  CHECK(top->can.base_id == 0x7F9);  // 0x7F9 + 6 = 0x7FF, the last 11-bit id
  auto over = load(kMinimal + "  base_id: 0x7FA\n");
  REQUIRE_FALSE(over.has_value());
  INFO(all(over.error()));
  CHECK(has_error(over.error(), "can.base_id", 8, "2042 is out of range [0, 2041]"));
  auto old_limit = load(kMinimal + "  base_id: 0x7FD\n");  // terrain-1's limit
  CHECK_FALSE(old_limit.has_value());
}

TEST_CASE("the map section: defaults, every key read, ranges and cross-checks refused", "[config]") {
  auto plain = load(kMinimal);
  REQUIRE(plain.has_value());
  const MapConfig& d = plain->map;
  CHECK(d.enabled);
  CHECK(d.cell_m == 0.04);
  CHECK(d.cells == 200);
  CHECK(d.update_period_ms == 100);

  auto good = load(kMinimal + R"(map:
  enabled: false
  cell_m: 0.05
  cells: 120
  update_period_ms: 0
  ability:
    max_step_m: 0.12
    max_slope_deg: 15
    max_roughness_m: 0.04
    max_gap_m: 0.2
    gap_depth_m: 0.1
    gap_close_radius_m: 0.45
    free_min_score: 0.6
)");
  REQUIRE(good.has_value());
  const MapConfig& m = good->map;
  CHECK_FALSE(m.enabled);
  CHECK(m.cell_m == 0.05);
  CHECK(m.cells == 120);
  CHECK(m.update_period_ms == 0);
  CHECK(m.max_step_m == 0.12);
  CHECK(m.max_slope_deg == 15.0);
  CHECK(m.max_roughness_m == 0.04);
  CHECK(m.max_gap_m == 0.2);
  CHECK(m.gap_depth_m == 0.1);
  CHECK(m.gap_close_radius_m == 0.45);
  CHECK(m.free_min_score == 0.6);

  auto bad = load(kMinimal + R"(map:
  enabled: maybe
  cell_m: 0
  cells: 5000
  ability:
    max_step_m: 2
    max_gap_m: 0.4
    gap_close_radius_m: 0.3
    max_hight_m: 1
)");
  REQUIRE_FALSE(bad.has_value());
  const auto& errors = bad.error();
  INFO(all(errors));
  CHECK(has_error(errors, "map.enabled", 9, ""));
  CHECK(has_error(errors, "map.cell_m", 10, "out of range [0.01, 0.5]"));
  CHECK(has_error(errors, "map.cells", 11, "5000 is out of range [16, 400]"));
  CHECK(has_error(errors, "map.ability.max_step_m", 13, "out of range"));
  CHECK(has_error(errors, "map.ability.gap_close_radius_m", 15, "must be above max_gap_m"));
  CHECK(has_error(errors, "map.ability.max_hight_m", 16, ""));
  for (const auto& e : errors) CHECK(e.file == "test.yaml");
  for (const auto& e : errors) CHECK(e.column > 0);

  auto small = load(kMinimal + "map:\n  cells: 16\n");  // 0.64 m: the zones fall off the window
  REQUIRE_FALSE(small.has_value());
  CHECK(has_error(small.error(), "map.cells", 9, "at least 2.5 m"));
}
