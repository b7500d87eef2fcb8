// libFuzzer target: footingd's configuration schema (platform/src/config.cpp and
// platform/io/src/yaml_schema.cpp) from YAML text. Whatever the text, loading returns a value: a
// DaemonConfig within the documented ranges, or a non-empty list of errors that each say
// something and name the file. No exception escapes (libFuzzer reports one as a crash).
// Relative file names resolve in a scratch directory holding a camera_info and a model
// file, so that the seeds reach the calibration checks.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "footing/platform/config.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace footing::platform;

namespace {

constexpr std::string_view kCameraInfo =
    "image_width: 640\nimage_height: 480\ncamera_name: fuzz\n"
    "camera_matrix: {rows: 3, cols: 3, data: [525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0]}\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients: {rows: 1, cols: 5, data: [0.0, 0.0, 0.0, 0.0, 0.0]}\n";

fs::path g_dir;

void write(const fs::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

template <typename T>
void in_range(T v, T lo, T hi) {
  if (v < lo || v > hi) std::abort();
}

void check_ok(const DaemonConfig& c) {
  in_range(c.laser.first_step, 0, c.laser.last_step);
  in_range(c.laser.last_step, 0, 1080);
  in_range(c.laser.cluster, 1, 99);
  if (c.laser.backend == Backend::linux_device && c.laser.device.empty()) std::abort();
  if (!(c.tilt.min_angle_deg < c.tilt.max_angle_deg)) std::abort();
  in_range(c.tilt.period_s, 0.2, 60.0);
  in_range(c.camera.width, 16, 4096);
  in_range(c.camera.height, 16, 4096);
  in_range(c.camera.fps, 1, 120);
  in_range(c.can.base_id, 0U, 0x7F9U);
  in_range(c.can.interface.size(), std::size_t{1}, std::size_t{15});
  in_range(c.can.heartbeat_hz, 1.0, 100.0);
  in_range(c.can.terrain_hz, 1.0, 200.0);
  in_range(c.perception.segment_fps, 1.0, 120.0);
  in_range(c.perception.segment_scale, 0.5, 1.0);
  in_range(c.queues.scans, 3, 1024);
  in_range(c.queues.frames, 3, 256);
  if (c.record.segment_bytes > c.record.max_bytes / 2) std::abort();
  if (c.camera.enabled && c.camera.calibration_file.empty()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_dir = footing::fuzz::make_scratch_dir(fs::temp_directory_path(), "footing-fuzz-config-");
  write(g_dir / "camera_info_640x480.yaml", kCameraInfo);
  write(g_dir / "terrain.model", "FTIM");  // the schema only checks that it exists
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto cfg = load_config_string(text, "fuzz.yaml", g_dir);
  if (cfg) {
    check_ok(*cfg);
    return 0;
  }
  if (cfg.error().empty()) std::abort();  // a refusal always says why
  for (const ConfigError& e : cfg.error()) {
    if (e.message.empty() || e.file.empty() || e.line < 0 || e.column < 0) std::abort();
    if (format(e).empty()) std::abort();
  }
  return 0;
}
