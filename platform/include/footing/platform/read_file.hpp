// The one whole-file reader of the programs and their libraries (configuration, scenes,
// camera_info YAML, model files). Perception never reads files: its callers do, here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <limits>
#include <span>
#include <string>

#include "footing/core/error.hpp"

namespace footing::platform {

// What went wrong and with which file. message() is "robot.yaml: cannot open: No such file
// or directory"; reason alone is for reports that name the file themselves.
struct FileError {
  Error code;  // io_error (open, read), capacity_exceeded (larger than max_bytes)
  std::string path;
  std::string reason;
  [[nodiscard]] std::string message() const { return path + ": " + reason; }
};

// The whole content of `path`. Refuses a file larger than max_bytes before reading it
// (callers that parse untrusted files pass their format's cap).
std::expected<std::string, FileError> read_file(
    const std::filesystem::path& path, std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max());

// The bytes of a read_file() result, for the binary decoders.
inline std::span<const std::uint8_t> as_bytes(const std::string& content) noexcept {
  return {reinterpret_cast<const std::uint8_t*>(content.data()), content.size()};
}

}  // namespace footing::platform
