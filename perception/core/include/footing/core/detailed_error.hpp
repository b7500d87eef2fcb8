// The one error type of start-up paths: loaders (configuration, scenes, calibration,
// model files, images), file readers and device set-up. `code` is the same enum the rest
// of Footing uses (code branches on it, counters count it); `message` is one line for a
// human that names what was read and where it went wrong: the file, the line or key path,
// the field ("robot.model: crc mismatch: stored 0x..., computed 0x..."). Whoever knows more
// context adds it in front (prefixed()), so the message that reaches the log is complete.
//
// Not for the real-time loop: a message allocates. After start-up, errors are plain
// footing::Error values (error.hpp), counted by the caller. Errors with a line:column
// position stay in their own shapes where a caller needs the position itself
// (platform's ConfigError list, the YAML reader's YamlError).
#pragma once

#include <expected>
#include <string>
#include <string_view>
#include <utility>

#include "footing/core/error.hpp"

namespace footing {

struct DetailedError {
  Error code = Error::invalid_argument;
  std::string message;  // names the file, line or field; never empty for a real error
};

template <typename T>
using Detailed = std::expected<T, DetailedError>;

// `return fail(Error::parse_error, "robot.yaml: camera.width: must be a number");`
inline std::unexpected<DetailedError> fail(Error code, std::string message) {
  return std::unexpected<DetailedError>(DetailedError{code, std::move(message)});
}

// The same error with `context` in front: prefixed("robot.yaml", e).message is
// "robot.yaml: " + e.message. The code is kept.
inline DetailedError prefixed(std::string_view context, DetailedError e) {
  e.message = std::string(context) + ": " + e.message;
  return e;
}

}  // namespace footing
