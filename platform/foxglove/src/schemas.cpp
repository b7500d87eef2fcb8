// The JSON Schemas of Foxglove's well-known types as @foxglove/schemas defines them
// (same titles, properties, types and required lists; descriptions shortened). The
// test tests/js/mcap validates every message we write against both these and the
// package's own schemas, so a drift is a test failure.
#include "footing/foxglove/schemas.hpp"

namespace footing::foxglove {
namespace {

#define FG_TIME \
  R"({"type":"object","title":"time","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})"
#define FG_VECTOR3 \
  R"({"title":"foxglove.Vector3","type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}},"required":["x","y","z"]})"
#define FG_QUATERNION \
  R"({"title":"foxglove.Quaternion","type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}},"required":["x","y","z","w"]})"
#define FG_POSE                                                                      \
  R"({"title":"foxglove.Pose","type":"object","properties":{"position":)" FG_VECTOR3 \
  R"(,"orientation":)" FG_QUATERNION R"(},"required":["position","orientation"]})"
#define FG_NUMERIC_TYPE \
  R"({"title":"foxglove.NumericType","oneOf":[{"title":"UNKNOWN","const":0},{"title":"UINT8","const":1},{"title":"INT8","const":2},{"title":"UINT16","const":3},{"title":"INT16","const":4},{"title":"UINT32","const":5},{"title":"INT32","const":6},{"title":"FLOAT32","const":7},{"title":"FLOAT64","const":8}]})"
#define FG_FIELDS                                                                                                                                                                            \
  R"({"type":"array","items":{"title":"foxglove.PackedElementField","type":"object","properties":{"name":{"type":"string"},"offset":{"type":"integer","minimum":0},"type":)" FG_NUMERIC_TYPE \
  R"(},"required":["name","offset","type"]}})"

constexpr Schema kCompressedImage{
    "foxglove.CompressedImage", kJsonSchemaEncoding,
    R"({"title":"foxglove.CompressedImage","description":"A compressed image","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"frame_id":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"},"format":{"type":"string"}},"required":["timestamp","frame_id","data","format"]})"};

constexpr Schema kLaserScan{
    "foxglove.LaserScan", kJsonSchemaEncoding,
    R"({"title":"foxglove.LaserScan","description":"A single scan from a planar laser range-finder","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"frame_id":{"type":"string"},"pose":)" FG_POSE
    R"(,"start_angle":{"type":"number"},"end_angle":{"type":"number"},"ranges":{"type":"array","items":{"type":"number"}},"intensities":{"type":"array","items":{"type":"number"}}},"required":["timestamp","frame_id","pose","start_angle","end_angle","ranges","intensities"]})"};

constexpr Schema kPointCloud{
    "foxglove.PointCloud", kJsonSchemaEncoding,
    R"({"title":"foxglove.PointCloud","description":"A collection of N-dimensional points","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"frame_id":{"type":"string"},"pose":)" FG_POSE
    R"(,"point_stride":{"type":"integer","minimum":0},"fields":)" FG_FIELDS
    R"(,"data":{"type":"string","contentEncoding":"base64"}},"required":["timestamp","frame_id","pose","point_stride","fields","data"]})"};

constexpr Schema kGrid{
    "foxglove.Grid", kJsonSchemaEncoding,
    R"({"title":"foxglove.Grid","description":"A 2D grid of data","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"frame_id":{"type":"string"},"pose":)" FG_POSE
    R"(,"column_count":{"type":"integer","minimum":0},"cell_size":{"title":"foxglove.Vector2","type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"}},"required":["x","y"]},"row_stride":{"type":"integer","minimum":0},"cell_stride":{"type":"integer","minimum":0},"fields":)" FG_FIELDS
    R"(,"data":{"type":"string","contentEncoding":"base64"}},"required":["timestamp","frame_id","pose","column_count","cell_size","row_stride","cell_stride","fields","data"]})"};

constexpr Schema kFrameTransforms{
    "foxglove.FrameTransforms", kJsonSchemaEncoding,
    R"({"title":"foxglove.FrameTransforms","description":"An array of FrameTransform messages","type":"object","properties":{"transforms":{"type":"array","items":{"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" FG_VECTOR3
    R"(,"rotation":)" FG_QUATERNION
    R"(},"required":["timestamp","parent_frame_id","child_frame_id","translation","rotation"]}}},"required":["transforms"]})"};

constexpr Schema kLog{
    "foxglove.Log", kJsonSchemaEncoding,
    R"({"title":"foxglove.Log","description":"A log message","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"level":{"title":"foxglove.LogLevel","oneOf":[{"title":"UNKNOWN","const":0},{"title":"DEBUG","const":1},{"title":"INFO","const":2},{"title":"WARNING","const":3},{"title":"ERROR","const":4},{"title":"FATAL","const":5}]},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer","minimum":0}},"required":["timestamp","level","message","name","file","line"]})"};

// Footing's own: a frame of the terrain CAN contract (locomotion_if/footing.dbc) with its
// signals decoded; `decode` says whether the E2E check and the value ranges passed.
constexpr Schema kCanFrame{
    "footing.CanFrame", kJsonSchemaEncoding,
    R"({"title":"footing.CanFrame","description":"A CAN frame of the terrain contract (footing.dbc), decoded","type":"object","properties":{"timestamp":)" FG_TIME
    R"(,"id":{"type":"integer","minimum":0},"data":{"type":"string","description":"payload, hex"},"message":{"type":"string","description":"DBC message name, or unknown"},"decode":{"type":"string","description":"ok, wrong_length, bad_crc, invalid_value, not_ours"},"counter":{"type":"integer","minimum":0},"sent":{"type":"boolean","description":"the CAN backend took the frame"},"signals":{"type":"object","description":"signal name to value; classes and states as their DBC names; null where the contract sends its unknown value"}},"required":["timestamp","id","data","message","decode","signals"]})"};

#undef FG_TIME
#undef FG_VECTOR3
#undef FG_QUATERNION
#undef FG_POSE
#undef FG_NUMERIC_TYPE
#undef FG_FIELDS

constexpr std::array<ChannelSpec, kChannelCount> kChannels{{
    {"/camera/image", kCompressedImage},
    {"/camera/overlay", kCompressedImage},
    {"/laser/scan", kLaserScan},
    {"/points/labelled", kPointCloud},
    {"/map/terrain", kGrid},
    {"/tf", kFrameTransforms},
    {"/log", kLog},
    {"/can", kCanFrame},
}};

}  // namespace

const ChannelSpec& channel_spec(Channel c) noexcept {
  const auto i = static_cast<std::size_t>(c);
  return kChannels[i < kChannels.size() ? i : 0];
}

const Schema& compressed_image_schema() noexcept {
  return kCompressedImage;
}
const Schema& laser_scan_schema() noexcept {
  return kLaserScan;
}
const Schema& point_cloud_schema() noexcept {
  return kPointCloud;
}
const Schema& grid_schema() noexcept {
  return kGrid;
}
const Schema& frame_transforms_schema() noexcept {
  return kFrameTransforms;
}
const Schema& log_schema() noexcept {
  return kLog;
}
const Schema& can_frame_schema() noexcept {
  return kCanFrame;
}

}  // namespace footing::foxglove
