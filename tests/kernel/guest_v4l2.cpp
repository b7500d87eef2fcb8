// V4L2 driver tests against the kernel's vivid driver, inside the test VM
// (tests/kernel/guest-init loads vivid with one video capture node, /dev/video0, whose
// input 0 is a webcam offering 640x480 among its sizes).
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "footing/hal/v4l2/v4l2_camera.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/platform/monotonic_clock.hpp"
#include "guest_support.hpp"

using footing::Error;
using footing::ImageRgb8;
using footing::kNsPerMs;
using footing::kNsPerS;
using footing::Nanoseconds;
using footing::hal::PixelFormat;
using footing::hal::V4l2Camera;
using footing::hal::V4l2CameraConfig;

namespace {

footing::platform::MonotonicClock g_clock;

V4l2CameraConfig vivid(std::vector<PixelFormat> formats = {PixelFormat::yuyv}) {
  V4l2CameraConfig c;
  c.device = "/dev/video0";
  c.formats = std::move(formats);
  c.frame_rate_hz = 25;  // vivid's webcam offers up to 25 Hz at 640x480
  return c;
}

// The next frame within 5 s (the emulated machine is slow); fails the test otherwise.
void next(V4l2Camera& cam, ImageRgb8& img) {
  const auto end = guest::mono_ns() + 5 * kNsPerS;
  while (guest::mono_ns() < end) {
    auto r = cam.read_frame(img, 200 * kNsPerMs);
    REQUIRE(r.has_value());
    if (*r) return;
  }
  FAIL("no frame within 5 s");
}

// Mean absolute difference over rows [y0, y1) of two same-size images.
double mean_abs_diff(const ImageRgb8& a, const ImageRgb8& b, int y0, int y1) {
  double sum = 0;
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y) {
    for (std::size_t i = 0; i < 3 * static_cast<std::size_t>(a.width); ++i) {
      sum += std::abs(int{a.row(y)[i]} - int{b.row(y)[i]});
      ++n;
    }
  }
  return sum / static_cast<double>(n);
}

bool write_sysfs(const char* path, const char* value) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  const bool ok = std::fputs(value, f) >= 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

TEST_CASE("vivid negotiates 640x480 YUYV, streams, and stamps buffers on the monotonic clock") {
  V4l2Camera cam(vivid(), g_clock);
  const auto started_ns = guest::mono_ns();
  REQUIRE(cam.start());
  const auto& n = cam.negotiated();
  CHECK(n.driver == "vivid");
  CHECK(n.format == PixelFormat::yuyv);
  CHECK(n.fourcc == V4L2_PIX_FMT_YUYV);
  CHECK(n.width_px == 640);
  CHECK(n.height_px == 480);
  CHECK(n.bytes_per_line >= 1280);
  CHECK(n.buffers >= 2);
  CHECK(n.monotonic_stamps);
  CHECK(n.frame_rate_hz == Approx(25.0));

  ImageRgb8 img;
  Nanoseconds first_ns = 0;
  std::uint64_t first_seq = 0;
  Nanoseconds prev_ns = 0;
  constexpr int kFrames = 10;
  for (int i = 0; i < kFrames; ++i) {
    next(cam, img);
    const auto now_ns = guest::mono_ns();
    CHECK(img.width == 640);
    CHECK(img.height == 480);
    CHECK(img.stamp_ns >= started_ns);
    // vivid stamps each buffer with the ideal end-of-frame time of its frame, which may
    // lie up to a period after the moment its thread hands the buffer over.
    CHECK(img.stamp_ns <= now_ns + 40 * kNsPerMs);
    if (i == 0) {
      first_ns = img.stamp_ns;
      first_seq = img.sequence;
    } else {
      CHECK(img.stamp_ns > prev_ns);
    }
    prev_ns = img.stamp_ns;
  }
  // vivid stamps frames from its frame counter: the spacing is the negotiated period
  // per sequence step (frames dropped by a slow emulated reader included).
  const double period_ms = static_cast<double>(img.stamp_ns - first_ns) / 1e6 /
                           static_cast<double>(img.sequence - first_seq);
  CHECK(period_ms == Approx(1000.0 / 25.0).epsilon(0.2));
  // A frame that is not blank: vivid's colour bars.
  int distinct = 0;
  for (int x = 0; x < 640; x += 80) distinct += img.pixel(x, 300)[0] != img.pixel(x + 80 < 640 ? x + 80 : 0, 300)[0];
  CHECK(distinct >= 3);
  const auto c = cam.counters();
  CHECK(c.frames_ok == kFrames);
  CHECK(c.frames_dropped == img.sequence - first_seq + 1 - kFrames);
  CHECK(c.decode_errors == 0);
  cam.stop();
}

TEST_CASE("the camera is found by card name and by bus info") {
  V4l2CameraConfig cfg = vivid();
  cfg.device.clear();
  cfg.card_name = "vivid";
  V4l2Camera cam(cfg, g_clock);
  REQUIRE(cam.start());
  CHECK(cam.negotiated().device_path == "/dev/video0");
  const std::string bus = cam.negotiated().bus_info;
  cam.stop();

  cfg.card_name.clear();
  cfg.bus_info = bus;
  V4l2Camera by_bus(cfg, g_clock);
  REQUIRE(by_bus.start());
  by_bus.stop();

  cfg.bus_info = "usb-no-such-camera";
  V4l2Camera none(cfg, g_clock);
  CHECK(none.start().error() == Error::not_connected);
  V4l2CameraConfig missing = vivid();
  missing.device = "/dev/video9";
  V4l2Camera absent(missing, g_clock);
  CHECK(absent.start().error() == Error::not_connected);
}

TEST_CASE("RGB24 when asked, and our YUYV conversion matches vivid's own RGB24 picture") {
  V4l2Camera rgb(vivid({PixelFormat::rgb24}), g_clock);
  REQUIRE(rgb.start());
  CHECK(rgb.negotiated().format == PixelFormat::rgb24);
  ImageRgb8 from_rgb;
  next(rgb, from_rgb);
  rgb.stop();

  V4l2Camera yuyv(vivid({PixelFormat::yuyv}), g_clock);
  REQUIRE(yuyv.start());
  ImageRgb8 from_yuyv;
  next(yuyv, from_yuyv);
  yuyv.stop();
  // Compare below vivid's text overlay (top rows); the colour bars do not move.
  const double diff = mean_abs_diff(from_rgb, from_yuyv, 240, 470);
  INFO("mean |RGB24 - YUYV->RGB| = " << diff);
  CHECK(diff < 6.0);
  CHECK(footing::platform::write_png("/tmp/vivid-yuyv.png", from_yuyv).has_value());
}

TEST_CASE("formats and sizes vivid does not offer are refused") {
  V4l2Camera mjpeg(vivid({PixelFormat::mjpeg}), g_clock);  // vivid has no compressed formats
  CHECK(mjpeg.start().error() == Error::unsupported);
  V4l2CameraConfig odd = vivid();
  odd.width_px = 641;
  odd.height_px = 479;
  V4l2Camera odd_cam(odd, g_clock);
  CHECK(odd_cam.start().error() == Error::unsupported);
  // The preference list falls through to what is offered.
  V4l2Camera fallback(vivid({PixelFormat::mjpeg, PixelFormat::rgb24}), g_clock);
  REQUIRE(fallback.start());
  CHECK(fallback.negotiated().format == PixelFormat::rgb24);
}

TEST_CASE("controls are set where the device offers them and counted where it does not") {
  V4l2CameraConfig cfg = vivid();
  cfg.extra_controls = {{V4L2_CID_BRIGHTNESS, 200}, {V4L2_CID_CONTRAST, 100000}};  // contrast: clamped
  cfg.exposure_100us = 100;
  cfg.auto_white_balance = false;
  V4l2Camera cam(cfg, g_clock);
  REQUIRE(cam.start());
  const auto c = cam.all_counters();
  CHECK(c.controls_set + c.controls_unavailable + c.controls_rejected == 4);
  CHECK(c.controls_set >= 2);
  const int fd = ::open("/dev/video0", O_RDWR);
  REQUIRE(fd >= 0);
  v4l2_control brightness{V4L2_CID_BRIGHTNESS, 0};
  REQUIRE(::ioctl(fd, VIDIOC_G_CTRL, &brightness) == 0);
  CHECK(brightness.value == 200);
  v4l2_queryctrl q{};
  q.id = V4L2_CID_CONTRAST;
  REQUIRE(::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0);
  v4l2_control contrast{V4L2_CID_CONTRAST, 0};
  REQUIRE(::ioctl(fd, VIDIOC_G_CTRL, &contrast) == 0);
  CHECK(contrast.value == q.maximum);
  // Whatever was unavailable really is absent.
  std::uint64_t absent = 0;
  for (std::uint32_t id : {std::uint32_t{V4L2_CID_EXPOSURE_ABSOLUTE}, std::uint32_t{V4L2_CID_AUTO_WHITE_BALANCE}}) {
    v4l2_queryctrl qc{};
    qc.id = id;
    absent += ::ioctl(fd, VIDIOC_QUERYCTRL, &qc) != 0 ? 1U : 0U;
  }
  CHECK(absent == c.controls_unavailable);
  ::close(fd);
}

TEST_CASE("frames lost to a slow reader are counted from the sequence numbers") {
  V4l2CameraConfig cfg = vivid();
  cfg.buffer_count = 2;
  V4l2Camera cam(cfg, g_clock);
  REQUIRE(cam.start());
  REQUIRE(cam.negotiated().buffers == 2);
  ImageRgb8 img;
  next(cam, img);
  const auto first_seq = img.sequence;
  // The fault injected: the reader falls behind for ~15 frame periods while only two
  // buffers are queued, so vivid must skip frames.
  const timespec behind{0, 500 * 1000 * 1000};
  nanosleep(&behind, nullptr);
  for (int i = 0; i < 4; ++i) next(cam, img);
  const auto c = cam.counters();
  INFO("sequence " << first_seq << " -> " << img.sequence);
  CHECK(c.frames_dropped > 0);
  CHECK(c.frames_dropped == img.sequence - first_seq + 1 - c.frames_ok);
}

TEST_CASE("a stalled stream is detected and reopened") {
  V4l2CameraConfig cfg = vivid();
  cfg.frame_rate_hz = 1;  // one frame a second...
  cfg.stall_timeout_ns = 300 * kNsPerMs;  // ...so the stream looks stalled between frames
  cfg.reopen_backoff_min_ns = 10 * kNsPerMs;
  V4l2Camera cam(cfg, g_clock);
  REQUIRE(cam.start());
  CHECK(cam.negotiated().frame_rate_hz == Approx(1.0));
  ImageRgb8 img;
  bool saw_not_connected = false;
  REQUIRE(guest::until([&] { return cam.counters().reopens >= 1; }, [&] {
    auto r = cam.read_frame(img, 100 * kNsPerMs);
    if (!r) {
      CHECK(r.error() == Error::not_connected);
      saw_not_connected = true;
    }
  }));
  CHECK(saw_not_connected);
  CHECK(cam.counters().stalls >= 1);
  CHECK(cam.streaming());
}

TEST_CASE("a device that vanishes (driver unbound) is detected, and reopened when it returns") {
  const char* unbind = "/sys/bus/platform/drivers/vivid/unbind";
  const char* bind = "/sys/bus/platform/drivers/vivid/bind";
  V4l2CameraConfig cfg = vivid();
  cfg.reopen_backoff_min_ns = 20 * kNsPerMs;
  cfg.reopen_backoff_max_ns = 200 * kNsPerMs;
  V4l2Camera cam(cfg, g_clock);
  REQUIRE(cam.start());
  ImageRgb8 img;
  next(cam, img);
  // What unplugging a USB camera does to its open file: the device is unregistered.
  REQUIRE(write_sysfs(unbind, "vivid.0"));
  REQUIRE(guest::until([&] { return cam.all_counters().vanished == 1; },
                       [&] { (void)cam.read_frame(img, 100 * kNsPerMs); }));
  CHECK_FALSE(cam.streaming());
  // Reopen attempts fail, with backoff, while the device is away.
  REQUIRE(guest::until([&] { return cam.all_counters().reopen_failures >= 3; }, [&] {
    auto r = cam.read_frame(img, 100 * kNsPerMs);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error() == Error::not_connected);
  }));
  REQUIRE(write_sysfs(bind, "vivid.0"));
  REQUIRE(guest::until([&] { return cam.streaming(); }, [&] { (void)cam.read_frame(img, 100 * kNsPerMs); }));
  const auto before = cam.counters().frames_ok;
  next(cam, img);
  CHECK(cam.counters().frames_ok == before + 1);
  CHECK(cam.counters().reopens == 1);
}

TEST_CASE("unloading the vivid module: refused while streaming, then the camera finds it gone") {
  V4l2Camera cam(vivid(), g_clock);
  REQUIRE(cam.start());
  ImageRgb8 img;
  next(cam, img);
  // An open video node holds a reference on its driver module: the kernel refuses.
  CHECK(guest::run({"rmmod", "vivid"}) != 0);
  next(cam, img);
  cam.stop();
  REQUIRE(guest::run({"rmmod", "vivid"}) == 0);
  CHECK(cam.start().error() == Error::not_connected);
  REQUIRE(guest::run({"modprobe", "vivid", "n_devs=1", "node_types=0x1"}) == 0);
  REQUIRE(guest::until([] { return ::access("/dev/video0", F_OK) == 0; }, guest::brief_wait));
  REQUIRE(cam.start());
  next(cam, img);
}

TEST_CASE("footing-grab saves PNGs and prints the negotiated format, rate and stamps") {
  const std::string out = "/tmp/grab";
  REQUIRE(guest::run({"sh", "-c", "footing-grab --device /dev/video0 --count 3 --out /tmp/grab > /tmp/grab.txt"}) == 0);
  const std::string text = guest::read_file("/tmp/grab.txt");
  INFO(text);
  CHECK(text.find("driver vivid") != std::string::npos);
  CHECK(text.find("format YUYV 640x480") != std::string::npos);
  CHECK(text.find("rate_hz 25.000") != std::string::npos);  // asked 30: vivid's nearest
  std::size_t frames = 0;
  for (std::size_t p = text.find("\nframe "); p != std::string::npos; p = text.find("\nframe ", p + 1)) {
    ++frames;
    const auto saved = text.find(" saved ", p);
    REQUIRE(saved != std::string::npos);
    const std::string path = text.substr(saved + 7, text.find('\n', saved) - saved - 7);
    auto img = footing::platform::read_image(path);
    REQUIRE(img.has_value());
    CHECK(img->width == 640);
    CHECK(img->height == 480);
  }
  CHECK(frames == 3);
  CHECK(guest::run({"footing-grab", "--device", "/dev/video7"}) == 1);
  CHECK(guest::run({"footing-grab", "--device", "/dev/video0", "--format", "bogus"}) == 2);
}
