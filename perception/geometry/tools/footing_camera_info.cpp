// footing-camera-info CAMERA.yaml: loads a camera_info calibration (ROS or OpenCV YAML),
// prints the intrinsics and checks that projection and unprojection round-trip over the
// image (the worst pixel error is printed; exit 1 above 0.01 px).
#include <algorithm>
#include <cstdio>
#include <string>

#include "footing/platform/camera_info_yaml.hpp"
#include "footing/tool/run_tool.hpp"

namespace {

int check_camera_info(const std::string& path) {
  const auto in = footing::geometry::tools::load_camera_info(path);
  if (!in) {
    std::fprintf(stderr, "footing-camera-info: %s\n", in.error().message.c_str());
    return 1;
  }
  const auto cam = footing::geometry::CameraModel::create(*in);
  if (!cam) return 1;
  std::printf("width=%d height=%d fx=%.3f fy=%.3f cx=%.3f cy=%.3f k1=%g k2=%g p1=%g p2=%g k3=%g\n",
              in->width_px, in->height_px, in->fx_px, in->fy_px, in->cx_px, in->cy_px,
              in->distortion[0], in->distortion[1], in->distortion[2], in->distortion[3],
              in->distortion[4]);
  float worst = 0.0F;
  for (int y = 0; y < in->height_px; y += 8) {
    for (int x = 0; x < in->width_px; x += 8) {
      const Eigen::Vector2f px(static_cast<float>(x), static_cast<float>(y));
      const auto back = cam->project(cam->unproject(px));
      if (back) worst = std::max(worst, (*back - px).norm());
    }
  }
  std::printf("round_trip_max_px=%.5f\n", static_cast<double>(worst));
  return worst <= 0.01F ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  return footing::tool::run_tool(
      argc, argv, "footing-camera-info",
      "Loads a camera_info calibration file (ROS camera_calibration or OpenCV YAML, plumb_bob distortion), "
      "prints "
      "it and the worst pixel error of unproject+project over a grid of the image. Exit 0 when the round "
      "trip is "
      "within 0.01 px, 1 otherwise or on errors.",
      [&](CLI::App& app) {
        app.add_option("CAMERA", path, "the calibration file")->type_name("CAMERA.yaml")->required();
      },
      [&] { return check_camera_info(path); });
}
