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

TEST_CASE("camera_info errors name the file, the line, the column and the field") {
  std::string bad = kRos;
  bad.replace(bad.find("515.2, 238"), 5, "abc");
  const auto e = parse_camera_info(bad, "front.yaml");
  REQUIRE_FALSE(e);
  CHECK(e.error().message == "front.yaml:7:30: camera_matrix.data[4]: expected a number, got \"abc\"");

  std::string no_width = kRos;
  no_width.erase(0, no_width.find('\n') + 1);
  const auto e2 = parse_camera_info(no_width, "front.yaml");
  REQUIRE_FALSE(e2);
  CHECK(e2.error().message == "front.yaml:1:1: image_width: required key is missing");

  std::string fisheye = kRos;
  fisheye.replace(fisheye.find("plumb_bob"), 9, "equidistant");
  const auto e3 = parse_camera_info(fisheye, "front.yaml");
  REQUIRE_FALSE(e3);
  CHECK(e3.error().message ==
        "front.yaml:8:19: distortion_model: expected one of plumb_bob, got \"equidistant\"");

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
  CHECK(error_of(with("520.1, 0, 322.5", "1e308, 0, 322.5")) ==
        "cam.yaml:7:10: camera_matrix.data[0]: fx 1e+308 is out of range [32, 32000]");
  CHECK(error_of(with("515.2, 238", "0.001, 238")) ==
        "cam.yaml:7:30: camera_matrix.data[4]: fy 0.001 is out of range [32, 32000]");
  CHECK(error_of(with("322.5, 0, 515.2", "9999, 0, 515.2")) ==
        "cam.yaml:7:20: camera_matrix.data[2]: cx 9999 is out of range [0, 640]");
  CHECK(error_of(with("-0.28, 0.07", "1e300, 0.07")) ==
        "cam.yaml:12:10: distortion_coefficients.data[0]: k1 1e+300 is out of range [-10, 10]");
  CHECK(error_of(with("0.0012, -0.0007", "5, -0.0007")) ==
        "cam.yaml:12:23: distortion_coefficients.data[2]: p1 5 is out of range [-1, 1]");
  CHECK(error_of(with("-0.0007, 0]", "-0.0007, .nan]")) ==
        "cam.yaml:12:40: distortion_coefficients.data[4]: expected a number, got \".nan\"");
  CHECK(error_of(with("0, 0, 1]\ndistortion_model", "0, 0, 2]\ndistortion_model")) ==
        "cam.yaml:7:9: camera_matrix.data: not a camera matrix [fx s cx, 0 fy cy, 0 0 1]");
  CHECK(error_of(with("image_width: 640", "image_width: 1000000")) ==
        "cam.yaml:1:14: image_width: 1000000 is out of range [1, 8192]");
  CHECK(error_of(with("image_height: 480", "image_height: 0")) ==
        "cam.yaml:2:15: image_height: 0 is out of range [1, 8192]");
}

// Issue 18: YAML that is not one YAML document was accepted.
TEST_CASE("camera_info YAML is one complete document") {
  CHECK(error_of(ros_plus("---\nimage_width: 320\n"))
            .starts_with("cam.yaml:21:1: YAML syntax error: a second"));
  CHECK(error_of(ros_plus("---\n[unclosed\n")).starts_with("cam.yaml:"));
  CHECK(error_of(ros_plus("camera_name: \"front\n")).find("unterminated quoted string") != std::string::npos);
  CHECK(
      error_of(ros_plus("camera_name: 'front\n\n")).find("cam.yaml:21:14: YAML syntax error: unterminated") ==
      0);
  CHECK(error_of(std::string(1024 * 1024 + 1, '#')).find("larger than the limit") != std::string::npos);
}

TEST_CASE("every error of a camera_info file is reported at once, with line:column and key") {
  const auto r = parse_camera_info(with("image_height: 480", "image_height: -4"), "cam.yaml");
  REQUIRE_FALSE(r);
  const auto& errors = r.error().errors;
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].file == "cam.yaml");
  CHECK(errors[0].line == 2);
  CHECK(errors[0].column == 15);
  CHECK(errors[0].path == "image_height");
  CHECK(errors[0].message == "-4 is out of range [1, 8192]");
  // Two wrong values in different places: both reported, in file order.
  std::string several = with("-0.28, 0.07", "1e300, 0.07");
  several.replace(several.find("image_width: 640"), 16, "image_width: 0");
  const auto r2 = parse_camera_info(several, "cam.yaml");
  REQUIRE_FALSE(r2);
  CHECK(r2.error().message ==
        "cam.yaml:1:14: image_width: 0 is out of range [1, 8192]\n"
        "cam.yaml:12:10: distortion_coefficients.data[0]: k1 1e+300 is out of range [-10, 10]");
  CHECK(r2.error().errors.size() == 2);
}
