#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "footing/platform/image_io.hpp"

namespace fp = footing::platform;

namespace {
std::string temp_path(const char* name) {
  return std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/footing_test_" + name;
}
footing::ImageRgb8 gradient(int w, int h) {
  footing::ImageRgb8 img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 10);
      p[1] = static_cast<std::uint8_t>(y * 20);
      p[2] = static_cast<std::uint8_t>(x + y);
    }
  return img;
}
}  // namespace

TEST_CASE("PNG and PPM round trips are lossless") {
  const auto img = gradient(7, 5);
  for (const bool png : {true, false}) {
    const auto path = temp_path(png ? "rt.png" : "rt.ppm");
    REQUIRE((png ? fp::write_png(path, img) : fp::write_ppm(path, img)).has_value());
    auto back = fp::read_image(path);
    REQUIRE(back.has_value());
    CHECK(back->width == 7);
    CHECK(back->height == 5);
    CHECK(back->data == img.data);
    std::remove(path.c_str());
  }
}

TEST_CASE("16-bit PGM keeps values above 255") {
  fp::ImageU16 img{3, 2, {0, 1, 255, 256, 40000, 65535}};
  const auto path = temp_path("ids.pgm");
  REQUIRE(fp::write_pgm16(path, img).has_value());
  auto back = fp::read_pgm(path);
  REQUIRE(back.has_value());
  CHECK(back->data == img.data);
  std::remove(path.c_str());
}

TEST_CASE("bad image files are refused with the file's name") {
  const auto path = temp_path("bad.ppm");
  {
    std::ofstream(path) << "P6\n4 4\n255\nabc";
  }
  auto r = fp::read_image(path);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == footing::Error::truncated);
  CHECK(r.error().message.find(path) != std::string::npos);
  std::remove(path.c_str());
  auto missing = fp::read_image(temp_path("does_not_exist.png"));
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == footing::Error::io_error);
}
