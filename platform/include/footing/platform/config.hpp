// footingd's configuration: one YAML file, validated completely at start-up.
//
//   auto cfg = load_config_file("/etc/footing/robot.yaml");
//   if (!cfg) { for (const auto& e : cfg.error()) std::fprintf(stderr, "%s\n", format(e).c_str()); }
//
// Validation refuses, and reports every one of (not just the first):
//   - YAML syntax errors (with the parser's line:column),
//   - unknown keys (with a "did you mean" suggestion) and duplicate keys,
//   - wrong types (a string where an integer belongs, a list where a map belongs, ...),
//   - values out of their documented range, and unknown enumeration names,
//   - missing required keys, inconsistent combinations (first_step > last_step, a linux
//     backend without its device), calibration files that do not exist or do not parse.
// Each error carries the key's path ("camera.width"), the file name and the 1-based
// line:column of the offending node. docs/configuration.md lists every key, its type,
// range and default.
//
// Integers are decimal or 0x-prefixed hexadecimal ("010" is ten, never octal). Booleans
// are `true`/`false` only. Relative file paths are resolved against the directory of the
// configuration file.
//
// Allocation: the loader allocates freely (start-up only); the resulting DaemonConfig is
// plain data. Not thread-safe to load concurrently into the same object; otherwise pure.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/laser_scan.hpp"
#include "footing/platform/config_error.hpp"
#include "footing/platform/log.hpp"  // LogLevel, LogSink

namespace footing::platform {

enum class Backend : std::uint8_t { linux_device, sim };  // YAML: linux | sim

enum class LaserCommand : std::uint8_t { me, md };  // SCIP ME (range + intensity) | MD (range only)

enum class PixelFormat : std::uint8_t { yuyv, mjpeg };

enum class Segmenter : std::uint8_t { felzenszwalb, laser_only };

// The intensity classifier's segment method (footing/intensity/classifier.hpp).
enum class ClassifierMethod : std::uint8_t { simple, probability, majority, probability_vote, likelihood };

struct LaserConfig {
  Backend backend = Backend::sim;
  std::string device;                // linux: "/dev/hokuyo" (USB serial) or "host:port" (TCP)
  bool tcp = false;                  // derived: device is host:port
  std::string host;                  // derived when tcp
  std::uint16_t port = 0;            // derived when tcp
  int first_step = 0;                // 0..1080, <= last_step
  int last_step = kUtm30lxLastStep;  // 0..1080
  int cluster = 1;                   // 1..99 steps merged per reading
  LaserCommand command = LaserCommand::me;
};

struct TiltConfig {
  Backend backend = Backend::sim;
  int pwm_chip = 0;              // /sys/class/pwm/pwmchipN, 0..63
  int pwm_channel = 0;           // 0..15
  double min_angle_deg = -10.0;  // -90..90, < max_angle_deg
  double max_angle_deg = 40.0;   // -90..90
  double period_s = 2.0;         // one full nod, 0.2..60
  std::string gpio_chip = "gpiochip0";
  int index_line = 0;  // 0..511, the index switch's line offset
};

struct CameraConfig {
  Backend backend = Backend::sim;
  std::string device = "/dev/video0";
  int width = 640;   // 16..4096
  int height = 480;  // 16..4096
  int fps = 30;      // 1..120
  PixelFormat pixel_format = PixelFormat::yuyv;
  int exposure_us = 0;                     // 0 = auto (YAML "auto"), else 1..1'000'000 us
  int white_balance_k = 0;                 // 0 = auto (YAML "auto"), else 2000..10000 K
  std::filesystem::path calibration_file;  // camera_info YAML; required, must exist
  std::filesystem::path extrinsics_file;   // camera-from-laser transform YAML; optional
  bool enabled = true;                     // false: laser-only from the start
};

struct CanConfig {
  Backend backend = Backend::sim;
  std::string interface = "can0";  // 1..15 characters (IFNAMSIZ - 1)
  std::uint32_t base_id = 0x120;   // 11-bit base id, 0..0x7F9: the contract uses base + 0..6
  double heartbeat_hz = 10.0;      // 1..100
  double terrain_hz = 20.0;        // 1..200
};

struct PerceptionConfig {
  Segmenter segmenter = Segmenter::felzenszwalb;
  ClassifierMethod classifier = ClassifierMethod::likelihood;
  std::filesystem::path model_file;  // intensity model; required, must exist
  double felzenszwalb_sigma = 0.8;   // 0..10 (0 = no smoothing)
  double felzenszwalb_k = 300.0;     // 1..100000
  int felzenszwalb_min_size = 50;    // 1..1000000 pixels
  // Camera frames segmented per second, at most (1..120). Streaming labels update at scan
  // rate from the newest segmented frame; the paper used one image per tilt sweep.
  double segment_fps = 10.0;
  // 1, or 0.5: segment a half-size copy of each frame (k and min_size scaled to match) and
  // give each pixel its 2x2 box's label; a quarter of the camera thread's Felzenszwalb work.
  double segment_scale = 1.0;
};

struct ThreadRealtime {
  int priority = 0;  // SCHED_FIFO 1..99; 0 = normal scheduling
  int cpu = -1;      // pin to this CPU, 0..1023; -1 = no pinning
};

struct RealtimeConfig {
  bool enabled = false;      // false: every thread runs SCHED_OTHER, unpinned
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  ThreadRealtime laser{80, -1};
  ThreadRealtime camera{60, -1};
  ThreadRealtime pipeline{50, -1};
  ThreadRealtime can{70, -1};
};

struct LoggingConfig {
  LogLevel level = LogLevel::info;
  LogSink sink = LogSink::stderr_sink;
  double rate_limit_per_s = 5.0;  // lines per second per call site, 0.1..1000
  int burst = 10;                 // lines a call site may emit at once, 1..10000
};

struct HealthConfig {
  int laser_timeout_ms = 500;   // no scan for this long: laser lost, 10..60000
  int camera_timeout_ms = 500;  // no frame for this long: camera lost, 10..60000
};

struct QueueConfig {
  int scans = 8;   // laser scan slots, 3..1024
  int frames = 4;  // camera frame slots, 3..256
};

struct RecordConfig {
  std::filesystem::path dir;                  // empty: not recording (--record DIR overrides)
  std::uint64_t max_bytes = 1ULL << 30;       // whole directory, 1 MiB..16 TiB
  std::uint64_t segment_bytes = 64ULL << 20;  // one segment file, 64 KiB..max_bytes/2
};

// Where the sensors sit on the robot (robot frame: x forward, y left, z up, metres),
// for the linux backends. With the simulated devices the scene's own mount is used.
struct MountConfig {
  std::array<double, 3> tilt_axis_m{0.10, 0.0, 0.38};   // the tilt axis' origin
  std::array<double, 3> laser_offset_m{0.0, 0.0, 0.0};  // the scanner's origin in the tilted frame
  std::array<double, 3> camera_position_m{0.12, 0.0, 0.45};
  // Camera orientation as roll, pitch, yaw of a body frame (x along the view) about the
  // robot's x, y, z axes; pitch > 0 looks down. The optical frame (z along the view, x
  // right, y down) follows from it.
  std::array<double, 3> camera_rpy_deg{0.0, 35.0, 0.0};
};

enum class SimCameraSource : std::uint8_t { render, still };  // YAML: render | still

// The simulated devices (any backend set to sim): a bench scene seen by a simulated
// Hokuyo on a pseudo-terminal, a rendered camera and a simulated index switch.
struct SimConfig {
  std::string scene = "outdoor1";  // a built-in bench scenario name or a scene file
  std::uint64_t seed = 1;          // the world's noise
  // Without perception.model_file the model is trained at start from this many readings
  // per material collected in the scene's laser model, 25'000..5'000'000 (fewer train a
  // model too thin to classify: docs/intensity-model.md, "Model checks").
  int training_per_material = 60'000;
  // render: every frame is rendered from the world (costly: ~0.2 s a frame here);
  // still: the first rendered frame is reused (a standing robot; benchmarks).
  SimCameraSource camera_source = SimCameraSource::render;
  std::string laser_link;  // the pty's symlink; empty: /tmp/footingd-sim-hokuyo-<pid>
  // With can.backend sim: the reference gait selector listens on the simulated bus and
  // logs terrain labels and gait decisions (site=terrain.zones, gait.decision).
  bool monitor = true;
};

// The live view: a Foxglove WebSocket server in footingd (docs/live_view.md). Off by
// default; bound to localhost unless configured (reach it over an SSH tunnel).
struct LiveViewConfig {
  bool enabled = false;
  std::string bind_address = "127.0.0.1";  // a numeric IPv4 or IPv6 address
  int port = 8765;                         // 0..65535; 0: any free port (logged at start)
  double max_rate_hz = 10.0;               // per sampled channel (health, CAN, points), 0.1..100
  std::string token;                       // non-empty: clients must present it (?token= or Bearer)
  int client_buffer_kib = 1024;            // unsent bytes per viewer before its messages drop, 16..65536
};

// The terrain map (docs/terrain-map.md) and the robot's abilities it judges the ground
// by. The ability defaults describe the same robot as the gait selector's shape limits
// and the simulator's ground truth (docs/terrain-map.md, "One robot"; a test keeps them
// together).
struct MapConfig {
  bool enabled = true;               // false: no map, no shape messages (a footing-terrain-1 sender)
  double cell_m = 0.04;              // cell side, 0.01..0.5 m
  int cells = 200;                   // cells per side, 16..400 (123 bytes a cell: 400 is 19.7 MB)
  int update_period_ms = 100;        // derived layers + CRF at most this often (scan time), 0..1000
  double max_step_m = 0.16;          // highest step up or down the high-step gait climbs, 0.01..1
  double max_slope_deg = 20.0;       // steepest slope walked, 1..60
  double max_roughness_m = 0.05;     // residual std. dev. that is an obstacle, 0.005..0.5
  double max_gap_m = 0.25;           // widest hole stepped across, 0.02..2
  double gap_depth_m = 0.12;         // a cell this far below its rim is part of a hole, 0.01..1
  double gap_close_radius_m = 0.30;  // how far the gap check looks for a hole's far side, 0.05..2
  double free_min_score = 0.5;       // score below which a cell is rough, 0.05..0.95
};

struct DaemonConfig {
  LaserConfig laser;
  TiltConfig tilt;
  CameraConfig camera;
  CanConfig can;
  PerceptionConfig perception;
  RealtimeConfig realtime;
  LoggingConfig logging;
  HealthConfig health;
  QueueConfig queues;
  RecordConfig record;
  MountConfig mount;
  SimConfig sim;
  LiveViewConfig live_view;
  MapConfig map;
};

// ConfigError, ConfigErrors and format(): footing/platform/config_error.hpp (platform_io,
// shared with the scene and camera_info readers).

// Reads and validates a file. Relative paths inside resolve against its directory.
std::expected<DaemonConfig, ConfigErrors> load_config_file(const std::filesystem::path& file);

// Validates YAML text; `file_name` is used in messages, `base_dir` resolves relative paths.
std::expected<DaemonConfig, ConfigErrors> load_config_string(std::string_view yaml,
                                                             std::string_view file_name,
                                                             const std::filesystem::path& base_dir);

std::string_view to_string(Backend b) noexcept;

}  // namespace footing::platform
