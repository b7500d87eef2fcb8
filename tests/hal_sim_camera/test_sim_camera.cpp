#include <catch2/catch.hpp>

#include <cstdlib>
#include <vector>

#include "footing/hal/sim_camera/frame_encoder.hpp"
#include "footing/hal/sim_camera/sim_camera.hpp"

using namespace footing;
using namespace footing::hal;

namespace {
// Four flat colour quadrants: survives 4:2:2 chroma subsampling and JPEG away from edges.
void quadrants(Nanoseconds, ImageRgb8& img) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto* p = img.pixel(x, y);
      const bool right = x >= img.width / 2, bottom = y >= img.height / 2;
      p[0] = right ? 200 : 30;
      p[1] = bottom ? 180 : 60;
      p[2] = (right != bottom) ? 150 : 20;
    }
}
int max_error_at(const ImageRgb8& img, int x, int y, const std::uint8_t want[3]) {
  int e = 0;
  for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(int{img.pixel(x, y)[c]} - int{want[c]}));
  return e;
}
}  // namespace

TEST_CASE("simulated camera frames decode back to the rendered picture") {
  for (const auto format : {PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::rgb24}) {
    INFO(to_string(format));
    SimClock clock(1'000);
    SimCamera cam(clock, {.width = 64, .height = 48, .fps = 30.0, .format = format}, quadrants);
    REQUIRE(cam.start());
    ImageRgb8 frame;
    REQUIRE(cam.read_frame(frame, 0).value());
    CHECK(frame.stamp_ns == 1'000);
    const std::uint8_t top_left[3] = {30, 60, 20};
    const std::uint8_t bottom_right[3] = {200, 180, 20};
    CHECK(max_error_at(frame, 8, 8, top_left) <= 4);
    CHECK(max_error_at(frame, 56, 40, bottom_right) <= 4);
    CHECK_FALSE(cam.read_frame(frame, 0).value());  // next frame not due yet
  }
}

TEST_CASE("simulated camera paces frames, counts overruns, drops, stalls and corrupt frames") {
  SimClock clock;
  SimCamera cam(clock, {.width = 32, .height = 16, .fps = 10.0, .format = PixelFormat::mjpeg}, quadrants);
  REQUIRE(cam.start());
  ImageRgb8 frame;
  REQUIRE(cam.read_frame(frame, 0).value());
  clock.advance_ns(100'000'000);
  REQUIRE(cam.read_frame(frame, 0).value());
  CHECK(cam.counters().frames_dropped == 0);

  clock.advance_ns(350'000'000);  // three frame times pass unread
  REQUIRE(cam.read_frame(frame, 0).value());
  CHECK(frame.stamp_ns == 400'000'000);
  CHECK(cam.counters().frames_dropped == 2);

  cam.inject_drop(5);
  clock.advance_ns(100'000'000);
  REQUIRE(cam.read_frame(frame, 0).value());
  CHECK(cam.counters().frames_dropped == 7);

  cam.inject_corrupt(1);
  clock.advance_ns(100'000'000);
  CHECK_FALSE(cam.read_frame(frame, 0).value());
  CHECK(cam.counters().decode_errors == 1);

  cam.inject_stall(1'000'000'000);
  clock.advance_ns(100'000'000);
  CHECK_FALSE(cam.read_frame(frame, 0).value());
  CHECK(cam.counters().stalls == 1);
  clock.advance_ns(1'000'000'000);
  REQUIRE(cam.read_frame(frame, 0).value());
  CHECK(cam.counters().reopens == 1);
  CHECK(cam.counters().frames_ok == 5);
}

TEST_CASE("the frame encoder gives an unchanged image its previous bytes and re-encodes a changed one") {
  for (const auto format : {PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::rgb24}) {
    INFO(to_string(format));
    FrameEncoder enc(format, 64, 48);
    ImageRgb8 img;
    img.resize(64, 48);
    quadrants(0, img);
    auto first = enc.encode(img);
    REQUIRE(first);
    const std::vector<std::uint8_t> a(first->begin(), first->end());
    auto again = enc.encode(img);
    REQUIRE(again);
    CHECK(std::vector<std::uint8_t>(again->begin(), again->end()) == a);
    img.pixel(5, 5)[0] = 255;  // one pixel changed: a new encoding
    img.pixel(4, 5)[0] = 255;
    auto changed = enc.encode(img);
    REQUIRE(changed);
    CHECK(std::vector<std::uint8_t>(changed->begin(), changed->end()) != a);
    ImageRgb8 small;
    small.resize(32, 48);
    CHECK(enc.encode(small).error() == Error::invalid_argument);
  }
}

namespace {
struct CountingObserver final : RawFrameObserver {
  void on_raw_frame(const RawFrame& frame) noexcept override {
    ++frames;
    last_stamp_ns = frame.stamp_ns;
  }
  int frames = 0;
  Nanoseconds last_stamp_ns = -1;
};
}  // namespace

TEST_CASE("frames stamped before decode_from_ns reach the raw observer but are not decoded") {
  SimClock clock;
  SimCamera cam(clock, {.width = 32, .height = 16, .fps = 10.0, .format = PixelFormat::yuyv}, quadrants);
  CountingObserver observer;
  cam.set_raw_observer(&observer);
  REQUIRE(cam.start());
  ImageRgb8 frame;
  REQUIRE(cam.read_frame(frame, 0, 0).value());  // stamp 0: not before 0, decoded
  CHECK(frame.stamp_ns == 0);
  const std::vector<std::uint8_t> first = frame.data;
  clock.advance_ns(100'000'000);
  CHECK_FALSE(cam.read_frame(frame, 0, 150'000'000).value());  // stamp 100 ms: taken, not decoded
  CHECK(observer.frames == 2);
  CHECK(observer.last_stamp_ns == 100'000'000);
  CHECK(frame.stamp_ns == 0);  // untouched
  CHECK(frame.data == first);
  CHECK(cam.counters().frames_not_decoded == 1);
  CHECK(cam.counters().frames_ok == 1);
  CHECK(cam.counters().frames_dropped == 0);  // taken in sequence, not lost
  clock.advance_ns(100'000'000);
  REQUIRE(cam.read_frame(frame, 0, 150'000'000).value());  // stamp 200 ms
  CHECK(frame.stamp_ns == 200'000'000);
  CHECK(frame.sequence == 2);
  CHECK(cam.counters().frames_not_decoded == 1);
  CHECK(cam.counters().frames_ok == 2);
}
