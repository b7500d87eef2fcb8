// One error in an input file (the configuration, a calibration file, a scene, a
// camera_info file): where it is and which key, so that every reader reports the same way
// ("robot.yaml:12:10: camera.width: 5000 is out of range [16, 4096]"). The schema layer
// (yaml_schema.hpp) collects them, every error of a file at once.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "footing/core/detailed_error.hpp"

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

// A refused input file (a scene, a camera_info file): the DetailedError every start-up
// path returns (code; message: every error formatted, one per line) and the same errors
// one by one with their positions, for callers that want the line and column.
struct FileErrors : DetailedError {
  ConfigErrors errors;
};

// A read_file() error's message without the "path: " it starts with (the reason alone,
// for an entry that names the file in its own field).
std::string reason_after_path(const std::string& path, const DetailedError& e);

// code and message as given, errors: one entry for the whole file (a file that cannot be
// read: read_file()'s error, whose message starts with the path).
FileErrors file_errors(const std::string& path, DetailedError e);
// code as given, message formatted from `errors`.
FileErrors file_errors(Error code, ConfigErrors errors);

}  // namespace footing::platform
