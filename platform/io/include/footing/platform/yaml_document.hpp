// The one guarded way Footing reads a YAML file (configuration, camera_info, extrinsics,
// scenes). yaml-cpp alone accepts things that are not one YAML document, so every
// loader goes through here:
//
//   - a file larger than its cap is refused before it is read (read_file.hpp; a 50 MB
//     list took 25 s and 5 GB in yaml-cpp before its error). yaml-cpp needs up to ~1.6 us per byte
//     (a flow list of small numbers, measured on a loaded 2-core host), so the caps keep
//     the worst case under a second: kMaxConfigYamlBytes for configuration and
//     calibration files (real ones are ~3 KB), kMaxSceneYamlBytes for scenes (the
//     built-in ones are ~3 KB; 20,000 polygon points take ~300 KB);
//   - the text must be UTF-8 (YAML's own rule); the first bad byte is reported;
//   - exactly one document: anything after a `---` separator is refused, even when it
//     parses (yaml-cpp's Load silently ignored it, broken or not);
//   - a quoted string must be closed: yaml-cpp 0.7 takes an unterminated "..." or '...'
//     that runs into the end of the file (after a line break) as a string, swallowing
//     the keys after it; such a scalar is the document's last node, whose closing quote
//     this reader checks;
//   - yaml-cpp's exceptions become an error with line:column (1-based).
//
// In platform_io (footing::platform_io). Allocates; start-up only. The typed reading of a
// document (keys, ranges, every error with its key path) is yaml_schema.hpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>

#include "footing/core/error.hpp"

namespace footing::platform {

inline constexpr std::size_t kMaxConfigYamlBytes = std::size_t{256} << 10;  // 256 KiB
inline constexpr std::size_t kMaxSceneYamlBytes = std::size_t{512} << 10;   // 512 KiB

struct YamlError {
  Error code = Error::parse_error;  // capacity_exceeded: too large; io_error: unreadable
  int line = 0;                     // 1-based; 0: the error has no position (size, unreadable file)
  int column = 0;                   // 1-based
  std::string message;
};

// "file:line:column: message" (or "file: message" without a position).
std::string format_yaml_error(std::string_view file, const YamlError& e);

// Parses `text` as exactly one YAML document (see above). An empty text or a document
// with no content gives a Null node; callers decide whether that is an error.
std::expected<YAML::Node, YamlError> parse_yaml_document(std::string_view text,
                                                         std::size_t max_bytes = kMaxConfigYamlBytes);

// read_file (read_file.hpp, with the cap) + parse_yaml_document.
std::expected<YAML::Node, YamlError> load_yaml_file(const std::filesystem::path& file,
                                                    std::size_t max_bytes = kMaxConfigYamlBytes);

}  // namespace footing::platform
