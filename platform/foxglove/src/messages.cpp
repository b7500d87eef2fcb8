#include "footing/foxglove/messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "footing/core/terrain_palette.hpp"
#include "footing/foxglove/json_out.hpp"
#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"

namespace footing::foxglove {
namespace {

// foxglove.NumericType values.
constexpr int kUint8 = 1;
constexpr int kFloat32 = 7;

// A pose on the ground plane, no rotation (the frame's own axes).
void pose_at(JsonOut& j, double x_m, double y_m) {
  j.key("pose").begin_object();
  j.key("position").begin_object().key("x").number(x_m).key("y").number(y_m).key("z").number(0).end_object();
  j.key("orientation")
      .begin_object()
      .key("x")
      .number(0)
      .key("y")
      .number(0)
      .key("z")
      .number(0)
      .key("w")
      .number(1);
  j.end_object();
  j.end_object();
}

void identity_pose(JsonOut& j) {
  pose_at(j, 0, 0);
}

void field(JsonOut& j, std::string_view name, int offset, int type) {
  j.begin_object()
      .key("name")
      .string(name)
      .key("offset")
      .integer(offset)
      .key("type")
      .integer(type)
      .end_object();
}

void put_f32(std::byte* p, float v) {
  std::memcpy(p, &v, 4);
}  // little-endian hosts only (all Footing targets)

}  // namespace

void encode_compressed_image(std::string& out, Nanoseconds stamp_ns, std::string_view frame_id,
                             std::span<const std::byte> data, std::string_view format) {
  JsonOut j(out);
  j.begin_object();
  j.key("timestamp").time(stamp_ns);
  j.key("frame_id").string(frame_id);
  j.key("data").base64(data);
  j.key("format").string(format);
  j.end_object();
}

std::size_t encode_laser_scan(std::string& out, const LaserScan& scan, std::string_view frame_id) {
  JsonOut j(out);
  std::size_t errors = 0;
  j.begin_object();
  j.key("timestamp").time(scan.host_stamp_ns);
  j.key("frame_id").string(frame_id);
  identity_pose(j);
  j.key("start_angle").number(scan.steps.empty() ? 0.0 : static_cast<double>(scan.steps.front().angle_rad));
  j.key("end_angle").number(scan.steps.empty() ? 0.0 : static_cast<double>(scan.steps.back().angle_rad));
  j.key("ranges").begin_array();
  for (const LaserStep& s : scan.steps) {
    const bool ok = s.error_code == 0 && std::isfinite(s.range_m);
    if (!ok) ++errors;
    j.number(ok ? s.range_m : 0.0F);
  }
  j.end_array();
  j.key("intensities").begin_array();
  for (const LaserStep& s : scan.steps)
    j.number(std::isfinite(s.intensity) && s.error_code == 0 ? s.intensity : 0.0F);
  j.end_array();
  j.end_object();
  return errors;
}

void encode_point_cloud(std::string& out, Nanoseconds stamp_ns, std::string_view frame_id,
                        const PointCloud& points, std::span<const TerrainClass> labels,
                        std::vector<std::byte>& scratch) {
  constexpr std::size_t kStride = 20;
  const std::size_t n = std::min(points.size(), labels.size());
  scratch.resize(n * kStride);
  for (std::size_t i = 0; i < n; ++i) {
    std::byte* p = scratch.data() + i * kStride;
    put_f32(p + 0, points.x_m[i]);
    put_f32(p + 4, points.y_m[i]);
    put_f32(p + 8, points.z_m[i]);
    put_f32(p + 12, points.intensity[i]);
    const Rgb8 c = terrain_colour(labels[i]);
    p[16] = static_cast<std::byte>(labels[i]);
    p[17] = static_cast<std::byte>(c.r);
    p[18] = static_cast<std::byte>(c.g);
    p[19] = static_cast<std::byte>(c.b);
  }
  JsonOut j(out);
  j.begin_object();
  j.key("timestamp").time(stamp_ns);
  j.key("frame_id").string(frame_id);
  identity_pose(j);
  j.key("point_stride").integer(kStride);
  j.key("fields").begin_array();
  field(j, "x", 0, kFloat32);
  field(j, "y", 4, kFloat32);
  field(j, "z", 8, kFloat32);
  field(j, "intensity", 12, kFloat32);
  field(j, "class", 16, kUint8);
  field(j, "red", 17, kUint8);
  field(j, "green", 18, kUint8);
  field(j, "blue", 19, kUint8);
  j.end_array();
  j.key("data").base64(scratch);
  j.end_object();
}

void encode_grid(std::string& out, std::string_view frame_id, const GridWindow& grid,
                 std::vector<std::byte>& scratch) {
  constexpr std::size_t kCellStride = 6;
  const std::size_t cells =
      std::min({grid.columns * grid.rows, grid.terrain.size(), grid.confidence_pct.size()});
  scratch.assign(grid.columns * grid.rows * kCellStride, std::byte{0});
  for (std::size_t i = 0; i < cells; ++i) {
    std::byte* p = scratch.data() + i * kCellStride;
    const TerrainClass t = grid.terrain[i];
    const Rgb8 c = terrain_colour(t);
    p[0] = static_cast<std::byte>(t);
    p[1] = static_cast<std::byte>(grid.confidence_pct[i]);
    p[2] = static_cast<std::byte>(c.r);
    p[3] = static_cast<std::byte>(c.g);
    p[4] = static_cast<std::byte>(c.b);
    p[5] = static_cast<std::byte>(t == TerrainClass::unknown ? 0 : 255);
  }
  JsonOut j(out);
  j.begin_object();
  j.key("timestamp").time(grid.stamp_ns);
  j.key("frame_id").string(frame_id);
  pose_at(j, grid.origin_x_m, grid.origin_y_m);
  j.key("column_count").unsigned_integer(grid.columns);
  j.key("cell_size").begin_object().key("x").number(grid.cell_m).key("y").number(grid.cell_m).end_object();
  j.key("row_stride").unsigned_integer(grid.columns * kCellStride);
  j.key("cell_stride").integer(kCellStride);
  j.key("fields").begin_array();
  field(j, "class", 0, kUint8);
  field(j, "confidence_pct", 1, kUint8);
  field(j, "red", 2, kUint8);
  field(j, "green", 3, kUint8);
  field(j, "blue", 4, kUint8);
  field(j, "alpha", 5, kUint8);
  j.end_array();
  j.key("data").base64(scratch);
  j.end_object();
}

void encode_frame_transforms(std::string& out, std::span<const Transform> transforms) {
  JsonOut j(out);
  j.begin_object();
  j.key("transforms").begin_array();
  for (const Transform& t : transforms) {
    j.begin_object();
    j.key("timestamp").time(t.stamp_ns);
    j.key("parent_frame_id").string(t.parent_frame_id);
    j.key("child_frame_id").string(t.child_frame_id);
    j.key("translation")
        .begin_object()
        .key("x")
        .number(t.tx_m)
        .key("y")
        .number(t.ty_m)
        .key("z")
        .number(t.tz_m);
    j.end_object();
    j.key("rotation").begin_object().key("x").number(t.qx).key("y").number(t.qy).key("z").number(t.qz);
    j.key("w").number(t.qw).end_object();
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

void encode_log(std::string& out, Nanoseconds stamp_ns, LogLevel level, std::string_view message,
                std::string_view name) {
  JsonOut j(out);
  j.begin_object();
  j.key("timestamp").time(stamp_ns);
  j.key("level").integer(static_cast<int>(level));
  j.key("message").string(message);
  j.key("name").string(name);
  j.key("file").string("");
  j.key("line").integer(0);
  j.end_object();
}

namespace {

void zone_signals(JsonOut& j, const loco::TerrainZones& z) {
  static constexpr const char* kBand[] = {"near", "mid", "far"};
  static constexpr const char* kSide[] = {"left", "right"};
  std::string name;
  for (std::size_t b = 0; b < loco::kBandCount; ++b) {
    for (std::size_t s = 0; s < loco::kSideCount; ++s) {
      name = std::string(kBand[b]) + "_" + kSide[s];
      j.key(name + "_class").string(loco::to_string(z.zone[b][s].terrain_class));
      j.key(name + "_confidence_pct").integer(z.zone[b][s].confidence_pct);
    }
  }
}

void change_signals(JsonOut& j, const loco::TerrainChange& c) {
  const bool none = c.distance_mm == loco::kNoChange_mm;
  j.key("change_distance_m").number(none ? -1.0 : c.distance_mm / 1000.0);
  j.key("no_change").boolean(none);
  j.key("change_distance_sigma_m").number(c.distance_sigma_mm / 1000.0);
  j.key("current_class").string(loco::to_string(c.current_class));
  j.key("current_confidence_pct").integer(c.current_confidence_pct);
  j.key("next_class").string(loco::to_string(c.next_class));
  j.key("next_confidence_pct").integer(c.next_confidence_pct);
}

void status_signals(JsonOut& j, const loco::PerceptionStatus& s) {
  j.key("perception_state").string(loco::to_string(s.state));
  j.key("laser_health").string(loco::to_string(s.laser));
  j.key("tilt_health").string(loco::to_string(s.tilt));
  j.key("camera_health").string(loco::to_string(s.camera));
  j.key("can_health").string(loco::to_string(s.can));
  j.key("processing_latency_ms").integer(s.processing_latency_ms);
  j.key("dropped_laser_scans_total").integer(s.dropped_laser_scans_total);
  j.key("dropped_camera_frames_total").integer(s.dropped_camera_frames_total);
}

// Unknown wire values come out as JSON null, so a viewer never plots them as 0.
void step_signal(JsonOut& j, const char* name, std::uint16_t mm) {
  j.key(name);
  if (mm == loco::kStepUnknown_mm) {
    j.null();
  } else {
    j.integer(mm);
  }
}

void shape_signals(JsonOut& j, const loco::TerrainShape& s) {
  struct Keys {
    const char* negotiability;
    const char* step_up;
    const char* step_down;
    const char* slope;
  };
  static constexpr Keys kKeys[loco::kSideCount] = {
      {"left_negotiability", "left_step_up_mm", "left_step_down_mm", "left_slope_deg"},
      {"right_negotiability", "right_step_up_mm", "right_step_down_mm", "right_slope_deg"}};
  for (std::uint8_t side = 0; side < loco::kSideCount; ++side) {
    const loco::ZoneShape& z = s.zone[side];
    j.key(kKeys[side].negotiability).string(loco::to_string(z.negotiability));
    step_signal(j, kKeys[side].step_up, z.step_up_mm);
    step_signal(j, kKeys[side].step_down, z.step_down_mm);
    j.key(kKeys[side].slope);
    if (z.slope_deg == loco::kSlopeUnknown_deg) {
      j.null();
    } else {
      j.integer(z.slope_deg);
    }
  }
}

void hazard_signals(JsonOut& j, const loco::TerrainHazard& h) {
  j.key("hazard_kind").string(loco::to_string(h.kind));
  j.key("hazard_distance_mm");
  if (h.distance_mm == loco::kHazardNoDistance_mm) {
    j.null();
  } else {
    j.integer(h.distance_mm);
  }
  j.key("search_range_mm").integer(h.search_range_mm);
  step_signal(j, "hazard_height_mm", h.height_mm);
}

}  // namespace

bool encode_can_frame(std::string& out, Nanoseconds stamp_ns, std::uint32_t id,
                      std::span<const std::uint8_t> data, std::uint16_t base_id, bool sent) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (const std::uint8_t b : data) {
    hex.push_back(kHex[b >> 4]);
    hex.push_back(kHex[b & 0xF]);
  }
  const bool ours = id >= base_id && id < static_cast<std::uint32_t>(base_id) + loco::kMessageCount;
  const auto kind = static_cast<std::uint8_t>(ours ? id - base_id : 0);
  loco::TerrainZones zones{};
  loco::TerrainChange change{};
  loco::PerceptionStatus status{};
  loco::TerrainShape shape{};
  loco::TerrainHazard hazard{};
  loco::DecodeStatus st = loco::DecodeStatus::ok;
  const auto k = static_cast<loco::MessageKind>(kind);
  if (ours) {
    switch (k) {
      case loco::MessageKind::terrain_zones: st = loco::decode(data.data(), data.size(), zones); break;
      case loco::MessageKind::terrain_change: st = loco::decode(data.data(), data.size(), change); break;
      case loco::MessageKind::perception_status: st = loco::decode(data.data(), data.size(), status); break;
      case loco::MessageKind::terrain_shape_near:
      case loco::MessageKind::terrain_shape_mid:
      case loco::MessageKind::terrain_shape_far:
        st = loco::decode(
            data.data(), data.size(),
            static_cast<loco::Band>(kind - static_cast<std::uint8_t>(loco::MessageKind::terrain_shape_near)),
            shape);
        break;
      case loco::MessageKind::terrain_hazard: st = loco::decode(data.data(), data.size(), hazard); break;
    }
  }
  JsonOut j(out);
  j.begin_object();
  j.key("timestamp").time(stamp_ns);
  j.key("id").unsigned_integer(id);
  j.key("data").string(hex);
  j.key("message").string(ours ? loco::kMessages[kind].name : "unknown");
  j.key("decode").string(ours ? loco::to_string(st) : "not_ours");
  if (ours && data.size() >= 2) j.key("counter").integer(loco::alive_counter(data.data()));
  j.key("sent").boolean(sent);
  j.key("signals").begin_object();
  if (ours && st == loco::DecodeStatus::ok) {
    switch (k) {
      case loco::MessageKind::terrain_zones: zone_signals(j, zones); break;
      case loco::MessageKind::terrain_change: change_signals(j, change); break;
      case loco::MessageKind::perception_status: status_signals(j, status); break;
      case loco::MessageKind::terrain_shape_near:
      case loco::MessageKind::terrain_shape_mid:
      case loco::MessageKind::terrain_shape_far: shape_signals(j, shape); break;
      case loco::MessageKind::terrain_hazard: hazard_signals(j, hazard); break;
    }
  }
  j.end_object();
  j.end_object();
  return !ours || st == loco::DecodeStatus::ok;
}

}  // namespace footing::foxglove
