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

#include "footing/core/detailed_error.hpp"

namespace footing::platform {

// The whole content of `path`. Refuses a file larger than max_bytes before reading it
// (callers that parse untrusted files pass their format's cap). The error's code is
// io_error (open, read) or capacity_exceeded (larger than max_bytes); its message names
// the file and says why: "robot.yaml: cannot open: No such file or directory".
Detailed<std::string> read_file(const std::filesystem::path& path,
                                std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max());

// The bytes of a read_file() result, for the binary decoders.
inline std::span<const std::uint8_t> as_bytes(const std::string& content) noexcept {
  return {reinterpret_cast<const std::uint8_t*>(content.data()), content.size()};
}

}  // namespace footing::platform
