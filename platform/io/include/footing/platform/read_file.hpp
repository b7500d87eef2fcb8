// The one whole-file reader of the programs and their libraries (configuration, scenes,
// camera_info YAML, model files). Perception never reads files: its callers do, here.
// In platform_io (below platform) so that the simulator reads its scenes the same way.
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

// The whole content of `path`. A file larger than max_bytes is refused before it is read
// ("larger than the limit of N bytes (M bytes)"; callers that parse untrusted files pass
// their format's cap), and the cap holds while reading too, so a file that grows, a pipe
// or /dev/zero cannot get past it. The error's code is io_error (open, read, a directory)
// or capacity_exceeded (larger than max_bytes); its message names the file and says why:
// "robot.yaml: cannot open: No such file or directory".
Detailed<std::string> read_file(const std::filesystem::path& path,
                                std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max());

// The bytes of a read_file() result, for the binary decoders.
inline std::span<const std::uint8_t> as_bytes(const std::string& content) noexcept {
  return {reinterpret_cast<const std::uint8_t*>(content.data()), content.size()};
}

}  // namespace footing::platform
