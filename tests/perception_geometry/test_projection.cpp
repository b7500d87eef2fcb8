#include <catch2/catch.hpp>

#include <vector>

#include "footing/geometry/projection.hpp"

using namespace footing;
using namespace footing::geometry;

namespace {

CameraModel pinhole() {
  CameraIntrinsics in;
  in.width_px = 64;
  in.height_px = 48;
  in.fx_px = in.fy_px = 50.0;
  in.cx_px = 32.0;
  in.cy_px = 24.0;
  return CameraModel::create(in).value();
}

void add(PointCloud& c, float x, float y, float z) {
  Point p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  REQUIRE(c.push_back(p));
}

}  // namespace

TEST_CASE("projection assigns pixels and hides points behind nearer ones at the same pixel") {
  PointProjector proj(pinhole(), 16);
  PointCloud cloud;
  cloud.reserve(16);
  add(cloud, 0.0F, 0.0F, 4.0F);    // 0: behind point 1 on the optical axis
  add(cloud, 0.0F, 0.0F, 2.0F);    // 1: visible at the principal point
  add(cloud, 0.0F, 0.0F, 2.03F);   // 2: same surface as 1 (within the margin): visible
  add(cloud, 0.2F, 0.1F, 1.0F);    // 3: pixel (42, 29)
  add(cloud, 0.0F, 0.0F, -1.0F);   // 4: behind the camera
  add(cloud, 5.0F, 0.0F, 1.0F);    // 5: outside the image
  std::vector<std::int32_t> pixel(cloud.size(), 99);
  proj.begin_frame();
  const auto c = proj.project(cloud, 0, cloud.size(), Eigen::Isometry3f::Identity(), pixel);
  REQUIRE(c);
  CHECK(pixel[0] == kOccluded);
  CHECK(pixel[1] == 24 * 64 + 32);
  CHECK(pixel[2] == 24 * 64 + 32);
  CHECK(pixel[3] == 29 * 64 + 42);
  CHECK(pixel[4] == kBehindCamera);
  CHECK(pixel[5] == kOutsideImage);
  CHECK(c->visible == 3);
  CHECK(c->occluded == 1);
  CHECK(c->behind_camera == 1);
  CHECK(c->outside_image == 1);
}

TEST_CASE("streaming: a later line is tested against earlier ones until the next frame") {
  PointProjector proj(pinhole(), 16);
  PointCloud cloud;
  cloud.reserve(4);
  add(cloud, 0.0F, 0.0F, 2.0F);
  add(cloud, 0.0F, 0.0F, 5.0F);
  std::vector<std::int32_t> pixel(cloud.size());
  proj.begin_frame();
  REQUIRE(proj.project(cloud, 0, 1, Eigen::Isometry3f::Identity(), pixel));
  REQUIRE(proj.project(cloud, 1, 1, Eigen::Isometry3f::Identity(), pixel));
  CHECK(pixel[1] == kOccluded);
  proj.begin_frame();  // a new image: the depth buffer is forgotten
  REQUIRE(proj.project(cloud, 1, 1, Eigen::Isometry3f::Identity(), pixel));
  CHECK(pixel[1] == 24 * 64 + 32);
}

TEST_CASE("projection uses the extrinsics and refuses bad ranges") {
  PointProjector proj(pinhole(), 2);
  PointCloud cloud;
  cloud.reserve(4);
  add(cloud, 2.0F, 0.0F, 0.0F);  // 2 m ahead in a robot frame with x forward, z up
  add(cloud, 2.0F, 0.0F, 0.0F);
  add(cloud, 2.0F, 0.0F, 0.0F);
  // Camera looking along robot x: camera z = robot x, camera x = -robot y, camera y = -robot z.
  Eigen::Matrix3f r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Isometry3f camera_from_robot = Eigen::Isometry3f::Identity();
  camera_from_robot.linear() = r;
  std::vector<std::int32_t> pixel(cloud.size());
  proj.begin_frame();
  REQUIRE(proj.project(cloud, 0, 1, camera_from_robot, pixel));
  CHECK(pixel[0] == 24 * 64 + 32);
  CHECK(proj.project(cloud, 0, 3, camera_from_robot, pixel).error() == Error::capacity_exceeded);
  CHECK(proj.project(cloud, 2, 2, camera_from_robot, pixel).error() == Error::invalid_argument);
  std::vector<std::int32_t> short_out(1);
  CHECK(proj.project(cloud, 0, 1, camera_from_robot, short_out).error() == Error::invalid_argument);
}

TEST_CASE("points on the image's pixel borders land in the image") {
  // fx = fy = 64 so that the border coordinates below are exact in binary floating point.
  CameraIntrinsics in;
  in.width_px = 64;
  in.height_px = 48;
  in.fx_px = in.fy_px = 64.0;
  in.cx_px = 32.0;
  in.cy_px = 24.0;
  PointProjector proj(CameraModel::create(in).value(), 4);
  PointCloud cloud;
  cloud.reserve(4);
  // u = 64 x / z + 32 = -0.5 and v = -0.5: the top-left corner of pixel (0, 0) (lround
  // would give pixel -1 here).
  add(cloud, -32.5F / 64.0F, -24.5F / 64.0F, 1.0F);
  // Just inside the right and bottom borders.
  add(cloud, 31.25F / 64.0F, 23.25F / 64.0F, 1.0F);
  std::vector<std::int32_t> pixel(cloud.size());
  proj.begin_frame();
  REQUIRE(proj.project(cloud, 0, cloud.size(), Eigen::Isometry3f::Identity(), pixel));
  CHECK(pixel[0] == 0);
  CHECK(pixel[1] == 47 * 64 + 63);
}
