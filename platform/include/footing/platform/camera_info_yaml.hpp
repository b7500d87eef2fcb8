// Loads camera intrinsics from the calibration YAML written by ROS camera_calibration
// (sensor_msgs/CameraInfo) and by OpenCV's calibration sample (cv::FileStorage, with its
// "%YAML:1.0" header and !!opencv-matrix nodes). Keys read (docs/file-formats.md):
// image_width, image_height, camera_matrix.data (3x3 row-major), distortion_model
// (plumb_bob or absent), distortion_coefficients.data (5 values; 4 or 8 accepted,
// extra rational terms must be 0). Platform code (it reads files): perception gets the plain struct.
#pragma once

#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include "footing/geometry/camera_model.hpp"
#include "footing/platform/config_error.hpp"

namespace footing::geometry::tools {

// Every error of the file at once (the schema layer, footing/platform/yaml_schema.hpp),
// each with the source, line:column and key path:
// "cam.yaml:7:10: camera_matrix.data[0]: fx 1e+308 is out of range [32, 32000]".
// A DetailedError (parse_error; a file that cannot be read keeps the reader's code) whose
// message is all of them, one per line; errors the same, one entry each.
using LoadError = platform::FileErrors;

// The image size a calibration must be for: the configuration's camera.width and height
// (the configuration loader checks the file it names with this reader, so that the
// configuration check and start-up refuse the same files). A file for another size is
// refused at its image_width.
struct ImageSize {
  int width_px = 0;
  int height_px = 0;
};

std::expected<CameraIntrinsics, LoadError> parse_camera_info(std::string_view text,
                                                             const std::string& source_name,
                                                             std::optional<ImageSize> expected = std::nullopt);
std::expected<CameraIntrinsics, LoadError> load_camera_info(const std::string& path,
                                                            std::optional<ImageSize> expected = std::nullopt);

}  // namespace footing::geometry::tools
