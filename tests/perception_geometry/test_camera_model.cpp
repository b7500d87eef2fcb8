#include <catch2/catch.hpp>

#include <cmath>

#include "footing/geometry/camera_model.hpp"

using namespace footing;
using namespace footing::geometry;

namespace {

CameraIntrinsics typical() {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx_px = 520.0;
  in.fy_px = 515.0;
  in.cx_px = 322.5;
  in.cy_px = 238.0;
  in.distortion = {-0.28, 0.07, 0.0012, -0.0007, 0.0};
  return in;
}

}  // namespace

TEST_CASE("camera model refuses impossible intrinsics") {
  auto in = typical();
  in.fx_px = 0.0;
  CHECK(CameraModel::create(in).error() == Error::invalid_argument);
  in = typical();
  in.width_px = 0;
  CHECK(CameraModel::create(in).error() == Error::invalid_argument);
  in = typical();
  in.distortion[1] = std::nan("");
  CHECK(CameraModel::create(in).error() == Error::invalid_argument);
}

TEST_CASE("plumb_bob distortion matches the formula at a hand-computed point") {
  const auto cam = CameraModel::create(typical()).value();
  // x=0.3, y=-0.2: r2=0.13, radial=1-0.28*0.13+0.07*0.0169=0.964783
  // xd=0.3*0.964783 + 2*0.0012*0.3*(-0.2) + (-0.0007)*(0.13+0.18) = 0.2890739
  // yd=-0.2*0.964783 + 0.0012*(0.13+0.08) + 2*(-0.0007)*0.3*(-0.2) = -0.192621
  const Eigen::Vector2f d = cam.distort({0.3F, -0.2F});
  CHECK(d.x() == Approx(0.2890739).margin(1e-6));
  CHECK(d.y() == Approx(-0.1926206).margin(1e-6));
}

TEST_CASE("distort and undistort round-trip over the field of view") {
  const auto cam = CameraModel::create(typical()).value();
  float worst = 0.0F;
  for (float x = -0.6F; x <= 0.6F; x += 0.05F)
    for (float y = -0.45F; y <= 0.45F; y += 0.05F) {
      const Eigen::Vector2f n(x, y);
      worst = std::max(worst, (cam.undistort(cam.distort(n)) - n).norm());
    }
  CHECK(worst < 1e-5F);
}

TEST_CASE("project and unproject round-trip on every 16th pixel") {
  const auto cam = CameraModel::create(typical()).value();
  float worst = 0.0F;
  for (int v = 0; v < 480; v += 16)
    for (int u = 0; u < 640; u += 16) {
      const Eigen::Vector2f px(static_cast<float>(u), static_cast<float>(v));
      const Eigen::Vector3f ray = cam.unproject(px);
      CHECK(ray.z() == 1.0F);
      const auto back = cam.project(ray * 3.7F);  // any depth on the ray
      REQUIRE(back);
      worst = std::max(worst, (*back - px).norm());
    }
  CHECK(worst < 1e-3F);
}

TEST_CASE("projection of the optical axis, of points behind, and image bounds") {
  const auto cam = CameraModel::create(typical()).value();
  const auto c = cam.project({0.0F, 0.0F, 2.0F});
  REQUIRE(c);
  CHECK(c->x() == Approx(322.5F));
  CHECK(c->y() == Approx(238.0F));
  CHECK_FALSE(cam.project({0.0F, 0.0F, -1.0F}));
  CHECK_FALSE(cam.project({0.1F, 0.0F, 0.0F}));
  CHECK(cam.in_image({-0.49F, 0.0F}));
  CHECK_FALSE(cam.in_image({-0.51F, 0.0F}));
  CHECK(cam.in_image({639.49F, 479.49F}));
  CHECK_FALSE(cam.in_image({639.5F, 10.0F}));
  CHECK_FALSE(cam.in_image({10.0F, 479.5F}));
}
