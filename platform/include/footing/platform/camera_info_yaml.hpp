// Loads camera intrinsics from the calibration YAML written by ROS camera_calibration
// (sensor_msgs/CameraInfo) and by OpenCV's calibration sample (cv::FileStorage, with its
// "%YAML:1.0" header and !!opencv-matrix nodes). Keys read (docs/file-formats.md):
// image_width, image_height, camera_matrix.data (3x3 row-major), distortion_model
// (plumb_bob or absent), distortion_coefficients.data (5 values; 4 or 8 accepted,
// extra rational terms must be 0). Platform code (it reads files): perception gets the plain struct.
#pragma once

#include <expected>
#include <string>
#include <string_view>

#include "footing/core/detailed_error.hpp"
#include "footing/geometry/camera_model.hpp"

namespace footing::geometry::tools {

// Errors are DetailedErrors (parse_error; a file that cannot be read keeps the reader's
// code) whose message names the source, the line and the field:
// "cam.yaml:4: camera_matrix.data: ..."
Detailed<CameraIntrinsics> parse_camera_info(std::string_view text, const std::string& source_name);
Detailed<CameraIntrinsics> load_camera_info(const std::string& path);

}  // namespace footing::geometry::tools
