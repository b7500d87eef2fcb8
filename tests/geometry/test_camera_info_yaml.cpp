#include <catch2/catch.hpp>

#include "footing/platform/camera_info_yaml.hpp"

using footing::geometry::tools::parse_camera_info;

namespace {

constexpr const char* kRos = R"(image_width: 640
image_height: 480
camera_name: footing_front
camera_matrix:
  rows: 3
  cols: 3
  data: [520.1, 0, 322.5, 0, 515.2, 238, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28, 0.07, 0.0012, -0.0007, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [520.1, 0, 322.5, 0, 0, 515.2, 238, 0, 0, 0, 1, 0]
)";

constexpr const char* kOpenCv = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.2e+02, 0., 3.2e+02, 0., 5.1e+02, 2.4e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.25, 0.05, 0., 0., 0.01 ]
)";

}  // namespace

TEST_CASE("camera_info YAML from ROS camera_calibration") {
  const auto in = parse_camera_info(kRos, "front.yaml");
  REQUIRE(in);
  CHECK(in->width_px == 640);
  CHECK(in->height_px == 480);
  CHECK(in->fx_px == 520.1);
  CHECK(in->fy_px == 515.2);
  CHECK(in->cx_px == 322.5);
  CHECK(in->cy_px == 238.0);
  CHECK(in->distortion[0] == -0.28);
  CHECK(in->distortion[3] == -0.0007);
}

TEST_CASE("camera YAML from OpenCV's calibration (FileStorage)") {
  const auto in = parse_camera_info(kOpenCv, "cv.yaml");
  REQUIRE(in);
  CHECK(in->fx_px == 520.0);
  CHECK(in->cy_px == 240.0);
  CHECK(in->distortion[4] == 0.01);
}

TEST_CASE("camera_info errors name the file, the line and the field") {
  std::string bad = kRos;
  bad.replace(bad.find("515.2, 238"), 5, "abc");
  const auto e = parse_camera_info(bad, "front.yaml");
  REQUIRE_FALSE(e);
  CHECK(e.error().message.find("front.yaml:7: camera_matrix.data: not a number: abc") != std::string::npos);

  std::string no_width = kRos;
  no_width.erase(0, no_width.find('\n') + 1);
  const auto e2 = parse_camera_info(no_width, "front.yaml");
  REQUIRE_FALSE(e2);
  CHECK(e2.error().message.find("image_width: missing") != std::string::npos);

  std::string fisheye = kRos;
  fisheye.replace(fisheye.find("plumb_bob"), 9, "equidistant");
  const auto e3 = parse_camera_info(fisheye, "front.yaml");
  REQUIRE_FALSE(e3);
  CHECK(e3.error().message.find("front.yaml:8: distortion_model") != std::string::npos);

  const auto e4 = parse_camera_info("image_width: [", "broken.yaml");
  REQUIRE_FALSE(e4);
  CHECK(e4.error().message.find("broken.yaml:") == 0);
}
