#include <turbojpeg.h>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <vector>

#include "footing/hal/pixel_format/pixel_convert.hpp"

using footing::Error;
using footing::ImageRgb8;
using footing::hal::MjpegDecoder;
using footing::hal::SequenceTracker;

namespace {

// One YUYV macropixel pair repeated: (Y0 U Y1 V).
std::vector<std::uint8_t> yuyv_fill(int w, int h, std::size_t stride, std::uint8_t y0, std::uint8_t u,
                                    std::uint8_t y1, std::uint8_t v) {
  std::vector<std::uint8_t> buf(stride * static_cast<std::size_t>(h), 0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; x += 2) {
      std::uint8_t* p = buf.data() + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * 2;
      p[0] = y0;
      p[1] = u;
      p[2] = y1;
      p[3] = v;
    }
  }
  return buf;
}

std::vector<std::uint8_t> encode_jpeg(const ImageRgb8& img, int quality) {
  tjhandle h = tjInitCompress();
  REQUIRE(h != nullptr);
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  REQUIRE(tjCompress2(h, img.data.data(), img.width, static_cast<int>(img.stride_bytes), img.height, TJPF_RGB,
                      &jpeg, &size, TJSAMP_422, quality, 0) == 0);
  std::vector<std::uint8_t> out(jpeg, jpeg + size);
  tjFree(jpeg);
  tjDestroy(h);
  return out;
}

}  // namespace

TEST_CASE("YUYV converts with BT.601 limited-range coefficients") {
  ImageRgb8 out;
  out.resize(4, 2);
  SECTION("black, white and grey") {
    auto buf = yuyv_fill(4, 2, 8, 16, 128, 235, 128);
    REQUIRE(footing::hal::yuyv_to_rgb8(buf, 8, out));
    CHECK(out.pixel(0, 0)[0] == 0);
    CHECK(out.pixel(0, 0)[1] == 0);
    CHECK(out.pixel(0, 0)[2] == 0);
    CHECK(out.pixel(1, 1)[0] == 255);
    CHECK(out.pixel(1, 1)[1] == 255);
    CHECK(out.pixel(1, 1)[2] == 255);
  }
  SECTION("saturated red (BT.601: Y 81, Cb 90, Cr 240)") {
    auto buf = yuyv_fill(4, 2, 8, 81, 90, 81, 240);
    REQUIRE(footing::hal::yuyv_to_rgb8(buf, 8, out));
    const std::uint8_t* p = out.pixel(2, 1);
    CHECK(p[0] >= 253);
    CHECK(p[1] <= 2);
    CHECK(p[2] <= 2);
  }
  SECTION("rows are read at the given stride, padding ignored") {
    auto buf = yuyv_fill(4, 2, 12, 16, 128, 16, 128);
    REQUIRE(footing::hal::yuyv_to_rgb8(buf, 12, out));
    CHECK(out.pixel(3, 1)[0] == 0);
  }
}

TEST_CASE("YUYV refuses short buffers, odd widths and short strides") {
  ImageRgb8 out;
  out.resize(4, 2);
  auto buf = yuyv_fill(4, 2, 8, 16, 128, 16, 128);
  CHECK(footing::hal::yuyv_to_rgb8(std::span(buf).first(15), 8, out).error() == Error::truncated);
  CHECK(footing::hal::yuyv_to_rgb8(buf, 6, out).error() == Error::invalid_argument);
  ImageRgb8 odd;
  odd.resize(3, 2);
  CHECK(footing::hal::yuyv_to_rgb8(buf, 8, odd).error() == Error::invalid_argument);
  ImageRgb8 unsized;
  CHECK(footing::hal::yuyv_to_rgb8(buf, 8, unsized).error() == Error::invalid_argument);
}

TEST_CASE("a stride whose product with the height wraps size_t is refused, not read past") {
  // A recording's bytes_per_line is whatever the file says: stride * (height - 1) used to
  // wrap to a small number and pass the length check.
  ImageRgb8 out;
  out.resize(4, 3);
  auto buf = yuyv_fill(4, 3, 8, 16, 128, 16, 128);
  const std::size_t wraps = (static_cast<std::size_t>(-1) / 2) + 1;  // x 2 rows = 0 mod 2^N
  CHECK(footing::hal::yuyv_to_rgb8(buf, wraps, out).error() == Error::truncated);
  CHECK(footing::hal::rgb24_to_rgb8(buf, wraps, out).error() == Error::truncated);
}

TEST_CASE("RGB24 is copied row by row") {
  ImageRgb8 out;
  out.resize(2, 2);
  const std::vector<std::uint8_t> src = {1, 2, 3, 4, 5, 6, 0, 0, 7, 8, 9, 10, 11, 12};  // stride 8
  REQUIRE(footing::hal::rgb24_to_rgb8(src, 8, out));
  CHECK(out.pixel(1, 0)[2] == 6);
  CHECK(out.pixel(0, 1)[0] == 7);
  CHECK(out.pixel(1, 1)[2] == 12);
  CHECK(footing::hal::rgb24_to_rgb8(std::span(src).first(13), 8, out).error() == Error::truncated);
}

TEST_CASE("MJPEG frames decode to the expected picture; corrupt ones are errors") {
  ImageRgb8 src;
  src.resize(64, 48);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = src.pixel(x, y);
      p[0] = x < 32 ? 200 : 20;
      p[1] = y < 24 ? 180 : 60;
      p[2] = 100;
    }
  }
  const auto jpeg = encode_jpeg(src, 95);
  MjpegDecoder dec;
  ImageRgb8 out;
  out.resize(64, 48);
  REQUIRE(dec.decode(jpeg, out));
  // Block interiors survive JPEG at quality 95 within a few levels.
  for (auto [x, y] : {std::pair{8, 8}, std::pair{56, 8}, std::pair{8, 40}, std::pair{56, 40}}) {
    for (int c = 0; c < 3; ++c) CHECK(std::abs(int{out.pixel(x, y)[c]} - int{src.pixel(x, y)[c]}) <= 6);
  }
  SECTION("garbage is a parse error") {
    std::vector<std::uint8_t> junk(500, 0x42);
    CHECK(dec.decode(junk, out).error() == Error::parse_error);
    CHECK(dec.decode({}, out).error() == Error::parse_error);
  }
  SECTION("a truncated frame does not decode cleanly") {
    auto cut = std::span(jpeg).first(jpeg.size() / 3);
    // libjpeg-turbo may fill the missing part and warn; either way the frame is refused.
    CHECK_FALSE(dec.decode(cut, out).has_value());
  }
  SECTION("a frame of another size is refused") {
    ImageRgb8 wrong;
    wrong.resize(32, 48);
    CHECK(dec.decode(jpeg, wrong).error() == Error::unsupported);
  }
}

TEST_CASE("sequence gaps count lost frames, across the 32-bit wrap") {
  SequenceTracker t;
  CHECK(t.observe(10) == 0);  // first frame
  CHECK(t.observe(11) == 0);
  CHECK(t.observe(14) == 2);
  CHECK(t.observe(0xFFFFFFFEU) == 0);  // backwards: a restart, not a loss
  CHECK(t.observe(0xFFFFFFFFU) == 0);
  CHECK(t.observe(2) == 2);  // wrapped: 0 and 1 lost
  CHECK(t.observe(2) == 0);  // repeated
  t.reset();
  CHECK(t.observe(100) == 0);
}

TEST_CASE("buffer timevals become nanoseconds") {
  CHECK(footing::hal::timeval_to_ns(12, 345678) == 12'345'678'000);
  CHECK(footing::hal::timeval_to_ns(0, 0) == 0);
}

TEST_CASE("YUYV decodes every (Y, U, V) exactly as the BT.601 fixed-point arithmetic") {
  // The decoder looks the products and the clamp up in tables; this is the arithmetic
  // they were made from, over all 2^24 inputs (one row of 65536 pixel pairs per Y).
  auto clamp = [](int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); };
  ImageRgb8 out;
  out.resize(2 * 65536, 1);
  std::vector<std::uint8_t> src(4 * 65536);
  std::size_t mismatches = 0;
  for (int yv = 0; yv < 256; ++yv) {
    for (int uv = 0; uv < 65536; ++uv) {
      std::uint8_t* p = src.data() + 4 * static_cast<std::size_t>(uv);
      p[0] = static_cast<std::uint8_t>(yv);
      p[1] = static_cast<std::uint8_t>(uv >> 8);
      p[2] = static_cast<std::uint8_t>(255 - yv);
      p[3] = static_cast<std::uint8_t>(uv & 0xFF);
    }
    REQUIRE(footing::hal::yuyv_to_rgb8(src, src.size(), out));
    for (int uv = 0; uv < 65536; ++uv) {
      const std::uint8_t* p = src.data() + 4 * static_cast<std::size_t>(uv);
      const int u = p[1] - 128, v = p[3] - 128;
      const std::uint8_t* d = out.row(0) + 6 * static_cast<std::size_t>(uv);
      for (int k = 0; k < 2; ++k) {
        const int c = 298 * (p[2 * k] - 16);
        mismatches += d[3 * k] != clamp((c + 409 * v + 128) >> 8);
        mismatches += d[3 * k + 1] != clamp((c - 100 * u - 208 * v + 128) >> 8);
        mismatches += d[3 * k + 2] != clamp((c + 516 * u + 128) >> 8);
      }
    }
  }
  CHECK(mismatches == 0);
}
