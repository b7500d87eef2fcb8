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

namespace {

void usage(std::FILE* to) {
  std::fputs(
      "usage: footing-grab --device PATH [--count N] [--out DIR] [--format F] [--size WxH] [--fps R]\n"
      "                    [--buffers N] [--timeout-ms MS]\n"
      "Streams from the V4L2 capture device PATH (e.g. /dev/video0) with Footing's V4L2 driver.\n"
      "  --count N       frames to grab (default 1)\n"
      "  --out DIR       save each frame as DIR/frame-SEQUENCE.png (8-bit RGB); DIR is created\n"
      "  --format F      yuyv, mjpeg or rgb24 (default: the first of yuyv, mjpeg, rgb24 offered)\n"
      "  --size WxH      frame size (default 640x480)\n"
      "  --fps R         frame rate asked for (default 30)\n"
      "  --buffers N     mmap buffers (default 4)\n"
      "  --timeout-ms MS give up when no frame arrives for MS milliseconds (default 5000)\n"
      "Prints the negotiated device, format, size and rate, then one line per frame:\n"
      "  frame SEQUENCE stamp_ns STAMP dt_ms INTERVAL [saved FILE]\n"
      "and a summary with the frames dropped (sequence gaps) and decode errors.\n"
      "Exit status: 0 ok, 1 device or file error, 2 usage, 3 timeout.\n",
      to);
}

bool parse_int(const char* s, long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s, &end, 10);
  return errno == 0 && end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  footing::hal::V4l2CameraConfig config;
  long count = 1;
  long timeout_ms = 5000;
  std::string out_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footing-grab: %s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    auto positive = [&](long& dst) {
      const char* v = value();
      if (!parse_int(v, dst) || dst <= 0) {
        std::fprintf(stderr, "footing-grab: %s needs a positive integer, got '%s'\n", argv[i - 1], v);
        std::exit(2);
      }
    };
    long n = 0;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--device") {
      config.device = value();
    } else if (a == "--count") {
      positive(count);
    } else if (a == "--out") {
      out_dir = value();
    } else if (a == "--timeout-ms") {
      positive(timeout_ms);
    } else if (a == "--fps") {
      positive(n);
      config.frame_rate_hz = static_cast<int>(n);
    } else if (a == "--buffers") {
      positive(n);
      config.buffer_count = static_cast<int>(n);
    } else if (a == "--format") {
      const std::string_view f = value();
      if (f == "yuyv") config.formats = {footing::hal::PixelFormat::yuyv};
      else if (f == "mjpeg") config.formats = {footing::hal::PixelFormat::mjpeg};
      else if (f == "rgb24") config.formats = {footing::hal::PixelFormat::rgb24};
      else {
        std::fprintf(stderr, "footing-grab: --format is yuyv, mjpeg or rgb24, not '%s'\n", argv[i]);
        return 2;
      }
    } else if (a == "--size") {
      const char* v = value();
      int w = 0;
      int h = 0;
      char extra = 0;
      if (std::sscanf(v, "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0) {
        std::fprintf(stderr, "footing-grab: --size wants WxH (e.g. 640x480), got '%s'\n", v);
        return 2;
      }
      config.width_px = w;
      config.height_px = h;
    } else {
      std::fprintf(stderr, "footing-grab: unknown argument '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (config.device.empty()) {
    std::fprintf(stderr, "footing-grab: --device is required (see --help)\n");
    return 2;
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
  std::printf("device %s driver %s card \"%s\" bus %s\n", n.device_path.c_str(), n.driver.c_str(), n.card.c_str(),
              n.bus_info.c_str());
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
              static_cast<unsigned long long>(c.camera.decode_errors), static_cast<unsigned long long>(c.camera.stalls),
              static_cast<unsigned long long>(c.camera.reopens));
  camera.stop();
  return status;
}
