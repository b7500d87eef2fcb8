// footing-grab: grabs frames from a V4L2 camera through Footing's driver, saves them as
// PNG and prints the negotiated format, rate and every frame's stamp.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "footing/hal/v4l2/v4l2_camera.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/platform/monotonic_clock.hpp"
#include "footing/tool/run_tool.hpp"

namespace {

struct Options {
  footing::hal::V4l2CameraConfig config;
  long count = 1;
  long timeout_ms = 5000;
  std::string out_dir;
  std::string format;
  std::string size;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--device", o.config.device, "the V4L2 capture device, e.g. /dev/video0")
      ->type_name("PATH")
      ->required();
  app.add_option("--count", o.count, "frames to grab")
      ->type_name("N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "save each frame as DIR/frame-SEQUENCE.png (8-bit RGB); DIR is created")
      ->type_name("DIR");
  app.add_option("--format", o.format,
                 "yuyv, mjpeg or rgb24 (default: the first of yuyv, mjpeg, rgb24 offered)")
      ->type_name("yuyv|mjpeg|rgb24")
      ->check(footing::tool::one_of({"yuyv", "mjpeg", "rgb24"}));
  app.add_option("--size", o.size, "frame size (default 640x480)")->type_name("WxH");
  app.add_option("--fps", o.config.frame_rate_hz, "frame rate asked for")
      ->type_name("R")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--buffers", o.config.buffer_count, "mmap buffers")
      ->type_name("N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--timeout-ms", o.timeout_ms, "give up when no frame arrives for MS milliseconds")
      ->type_name("MS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

int grab(Options& o) {
  footing::hal::V4l2CameraConfig& config = o.config;
  const long count = o.count;
  const long timeout_ms = o.timeout_ms;
  const std::string& out_dir = o.out_dir;
  if (o.format == "yuyv") config.formats = {footing::hal::PixelFormat::yuyv};
  if (o.format == "mjpeg") config.formats = {footing::hal::PixelFormat::mjpeg};
  if (o.format == "rgb24") config.formats = {footing::hal::PixelFormat::rgb24};
  if (!o.size.empty()) {
    int w = 0;
    int h = 0;
    char extra = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0) {
      throw footing::tool::UsageError("--size wants WxH (e.g. 640x480), got '" + o.size + "'");
    }
    config.width_px = w;
    config.height_px = h;
  }
  if (!out_dir.empty() && ::mkdir(out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "footing-grab: cannot create %s: %s\n", out_dir.c_str(), std::strerror(errno));
    return 1;
  }

  footing::platform::MonotonicClock clock;
  footing::hal::V4l2Camera camera(config, clock);
  if (auto st = camera.start(); !st) {
    std::fprintf(stderr, "footing-grab: cannot stream from %s at %dx%d: %s\n", config.device.c_str(),
                 config.width_px, config.height_px, std::string(footing::to_string(st.error())).c_str());
    return 1;
  }
  const auto& n = camera.negotiated();
  std::printf("device %s driver %s card \"%s\" bus %s\n", n.device_path.c_str(), n.driver.c_str(),
              n.card.c_str(), n.bus_info.c_str());
  std::printf("format %s %dx%d bytes_per_line %u rate_hz %.3f buffers %d stamps %s\n",
              footing::hal::to_string(n.format), n.width_px, n.height_px, n.bytes_per_line, n.frame_rate_hz,
              n.buffers, n.monotonic_stamps ? "monotonic" : "dequeue-time");

  int status = 0;
  footing::ImageRgb8 image;
  long got = 0;
  footing::Nanoseconds last_stamp_ns = 0;
  footing::Nanoseconds waited_ns = 0;
  const footing::Nanoseconds slice_ns = 100 * footing::kNsPerMs;
  while (got < count) {
    auto r = camera.read_frame(image, slice_ns);
    if (!r) {
      if (r.error() == footing::Error::parse_error) continue;  // counted; try the next one
      std::fprintf(stderr, "footing-grab: %s: %s (reopening)\n", config.device.c_str(),
                   std::string(footing::to_string(r.error())).c_str());
    }
    if (!r || !*r) {
      waited_ns += slice_ns;
      if (waited_ns >= timeout_ms * footing::kNsPerMs) {
        std::fprintf(stderr, "footing-grab: no frame for %ld ms\n", timeout_ms);
        status = 3;
        break;
      }
      continue;
    }
    waited_ns = 0;
    ++got;
    const double dt_ms = last_stamp_ns == 0 ? 0.0 : static_cast<double>(image.stamp_ns - last_stamp_ns) / 1e6;
    last_stamp_ns = image.stamp_ns;
    std::printf("frame %llu stamp_ns %lld dt_ms %.3f", static_cast<unsigned long long>(image.sequence),
                static_cast<long long>(image.stamp_ns), dt_ms);
    if (!out_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame-%06llu.png", static_cast<unsigned long long>(image.sequence));
      const std::string path = out_dir + name;
      if (auto w = footing::platform::write_png(path, image); !w) {
        std::printf("\n");
        std::fprintf(stderr, "footing-grab: %s\n", w.error().message.c_str());
        status = 1;
        break;
      }
      std::printf(" saved %s", path.c_str());
    }
    std::printf("\n");
  }
  const auto c = camera.all_counters();
  std::printf("summary frames %llu dropped %llu decode_errors %llu stalls %llu reopens %llu\n",
              static_cast<unsigned long long>(c.camera.frames_ok),
              static_cast<unsigned long long>(c.camera.frames_dropped),
              static_cast<unsigned long long>(c.camera.decode_errors),
              static_cast<unsigned long long>(c.camera.stalls),
              static_cast<unsigned long long>(c.camera.reopens));
  camera.stop();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-grab",
      "Streams from the V4L2 capture device PATH with Footing's V4L2 driver. Prints the negotiated device, "
      "format, size and rate, then one line per frame: 'frame SEQUENCE stamp_ns STAMP dt_ms INTERVAL [saved "
      "FILE]', and a summary with the frames dropped (sequence gaps) and decode errors. Exit status 3: "
      "timeout.",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return grab(o); });
}
