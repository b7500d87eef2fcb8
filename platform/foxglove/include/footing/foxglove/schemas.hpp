// Foxglove's well-known message schemas (the `foxglove.*` names of @foxglove/schemas)
// and Footing's channels, as JSON Schema text for the JSON message encoding. One place
// for both consumers: footing-export's MCAP files and a live Foxglove WebSocket server
// register the same ChannelSpec and send the same encoded bytes (messages.hpp).
//
// Why JSON: Foxglove reads it without generated code on our side, a person reads it,
// and the binary parts (JPEG, packed points and cells) are base64 strings, as
// Foxglove's JSON encoding defines `bytes` fields (docs/visualisation.md).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace footing::foxglove {

inline constexpr std::string_view kJsonSchemaEncoding = "jsonschema";
inline constexpr std::string_view kJsonMessageEncoding = "json";

struct Schema {
  std::string_view name;      // e.g. "foxglove.LaserScan"
  std::string_view encoding;  // kJsonSchemaEncoding
  std::string_view data;      // the JSON Schema text
};

// What a writer (MCAP) or a server (WebSocket advertise) needs to declare a channel.
struct ChannelSpec {
  std::string_view topic;
  Schema schema;
  std::string_view message_encoding = kJsonMessageEncoding;
};

// Footing's channels. Wire order for tools that list them; append, never renumber.
enum class Channel : std::size_t {
  camera,       // /camera/image      foxglove.CompressedImage (JPEG of each camera frame)
  overlay,      // /camera/overlay    foxglove.CompressedImage (terrain labels tinted over it)
  laser_scan,   // /laser/scan        foxglove.LaserScan (frame "laser")
  points,       // /points/labelled   foxglove.PointCloud (x y z intensity class red green blue)
  terrain_map,  // /map/terrain       foxglove.Grid (class, confidence_pct, red green blue alpha)
  transforms,   // /tf                foxglove.FrameTransforms (odom -> base_link -> laser, camera)
  log,          // /log               foxglove.Log
  can,          // /can               footing.CanFrame (the contract's frames, decoded)
};
inline constexpr std::size_t kChannelCount = 8;

[[nodiscard]] const ChannelSpec& channel_spec(Channel c) noexcept;

// Frame ids the messages use (the /tf tree).
inline constexpr std::string_view kOdomFrame = "odom";
inline constexpr std::string_view kRobotFrame = "base_link";
inline constexpr std::string_view kLaserFrame = "laser";
inline constexpr std::string_view kCameraFrame = "camera";

// The schemas by themselves.
[[nodiscard]] const Schema& compressed_image_schema() noexcept;
[[nodiscard]] const Schema& laser_scan_schema() noexcept;
[[nodiscard]] const Schema& point_cloud_schema() noexcept;
[[nodiscard]] const Schema& grid_schema() noexcept;
[[nodiscard]] const Schema& frame_transforms_schema() noexcept;
[[nodiscard]] const Schema& log_schema() noexcept;
[[nodiscard]] const Schema& can_frame_schema() noexcept;

}  // namespace footing::foxglove
