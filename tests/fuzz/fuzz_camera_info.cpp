// libFuzzer target: the camera_info YAML reader (camera_info_yaml.cpp), ROS and OpenCV
// layouts. Whatever the text, a value comes back (no exception escapes): intrinsics a
// CameraModel accepts, with a positive size and finite numbers throughout (a NaN
// principal point or distortion term would poison every projection), or an error whose
// message names the source.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "footing/platform/camera_info_yaml.hpp"

using namespace footing::geometry;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto info = tools::parse_camera_info(text, "fuzz.yaml");
  if (!info) {
    if (info.error().message.rfind("fuzz.yaml", 0) != 0 || info.error().errors.empty()) std::abort();
    for (const auto& e : info.error().errors) {
      if (e.file != "fuzz.yaml" || e.message.empty() || e.line < 0 || e.column < 0) std::abort();
    }
    return 0;
  }
  if (info->width_px <= 0 || info->height_px <= 0) std::abort();
  if (!(info->fx_px > 0.0) || !(info->fy_px > 0.0)) std::abort();
  for (const double v : {info->fx_px, info->fy_px, info->cx_px, info->cy_px}) {
    if (!std::isfinite(v)) std::abort();
  }
  for (const double d : info->distortion) {
    if (!std::isfinite(d)) std::abort();
  }
  if (!CameraModel::create(*info)) std::abort();
  return 0;
}
