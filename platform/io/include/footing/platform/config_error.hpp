// One error in an input file (the configuration, a calibration file, a scene, a
// camera_info file): where it is and which key, so that every reader reports the same way
// ("robot.yaml:12:10: camera.width: 5000 is out of range [16, 4096]"). The schema layer
// (yaml_schema.hpp) collects them, every error of a file at once.
#pragma once

#include <string>
#include <vector>

namespace footing::platform {

struct ConfigError {
  std::string file;  // as given to the loader
  int line = 0;      // 1-based; 0 when the error has no position
  int column = 0;    // 1-based
  std::string path;  // "camera.width"; empty for file-level errors
  std::string message;
};

using ConfigErrors = std::vector<ConfigError>;

// "robot.yaml:12:10: camera.width: 5000 is out of range [16, 4096]"
std::string format(const ConfigError& e);

// Every error, formatted, one per line (no line break after the last).
std::string format(const ConfigErrors& errors);

}  // namespace footing::platform
