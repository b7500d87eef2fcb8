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

namespace {

std::string with(const std::string& from, const std::string& to) {
  std::string s = kRos;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// (std::string(kRos) + "..." trips g++ 12's -Warray-bounds false positive.)
std::string ros_plus(const char* tail) {
  std::string s(kRos);
  s.append(tail);
  return s;
}

std::string error_of(const std::string& yaml) {
  const auto r = parse_camera_info(yaml, "cam.yaml");
  REQUIRE_FALSE(r);
  return r.error().message;
}

}  // namespace

// Issue 18: fx = 1e308 and k1 = 1e300 were accepted (finite, positive).
TEST_CASE("camera_info values outside a real camera's range are refused by field") {
  CHECK(error_of(with("520.1, 0, 322.5", "1e308, 0, 322.5"))
            .starts_with("cam.yaml:7: camera_matrix.data: fx 1e+308"));
  CHECK(error_of(with("515.2, 238", "0.001, 238")).find("camera_matrix.data: fy") != std::string::npos);
  CHECK(error_of(with("322.5, 0, 515.2", "9999, 0, 515.2")).find("camera_matrix.data: cx 9999") !=
        std::string::npos);
  CHECK(error_of(with("-0.28, 0.07", "1e300, 0.07"))
            .starts_with("cam.yaml:12: distortion_coefficients.data: k1"));
  CHECK(error_of(with("0.0012, -0.0007", "5, -0.0007")).find("distortion_coefficients.data: p1 5") !=
        std::string::npos);
  CHECK(error_of(with("-0.0007, 0]", "-0.0007, .nan]")).find("distortion_coefficients.data") !=
        std::string::npos);
  CHECK(error_of(with("0, 0, 1]\ndistortion_model", "0, 0, 2]\ndistortion_model"))
            .find("not a camera matrix") != std::string::npos);
  CHECK(error_of(with("image_width: 640", "image_width: 1000000"))
            .starts_with("cam.yaml:1: image_width: must be in"));
  CHECK(error_of(with("image_height: 480", "image_height: 0"))
            .starts_with("cam.yaml:2: image_height: must be in"));
}

// Issue 18: YAML that is not one YAML document was accepted.
TEST_CASE("camera_info YAML is one complete document") {
  CHECK(error_of(ros_plus("---\nimage_width: 320\n")).starts_with("cam.yaml:"));
  CHECK(error_of(ros_plus("---\n[unclosed\n")).starts_with("cam.yaml:"));
  CHECK(error_of(ros_plus("camera_name: \"front\n")).find("unterminated quoted string") != std::string::npos);
  CHECK(error_of(ros_plus("camera_name: 'front\n\n")).find("cam.yaml:21:14: yaml: unterminated") == 0);
  CHECK(error_of(std::string(1024 * 1024 + 1, '#')).find("larger than the limit") != std::string::npos);
}
