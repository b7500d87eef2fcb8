// Encoders of Footing's data as Foxglove JSON messages (schemas.hpp). Pure: data in,
// bytes out, no clock, no I/O. Each appends one message to `out` (the caller clears it
// first); a caller that reuses `out` and `scratch` allocates only while they grow to the
// largest message. Stamps are the monotonic nanoseconds the data carries, written as
// Foxglove's {sec, nsec}. Binary payloads are base64 (Foxglove's JSON `bytes`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_class.hpp"

namespace footing::foxglove {

// foxglove.CompressedImage: `data` is a whole JPEG (or PNG) file; format "jpeg"/"png".
void encode_compressed_image(std::string& out, Nanoseconds stamp_ns, std::string_view frame_id,
                             std::span<const std::byte> data, std::string_view format);

// foxglove.LaserScan of one scan, in the scanner's own plane (frame `frame_id`): ranges
// in metres at equal angles from the first step's angle to the last's; a step with an
// error code (no distance) is written as range 0, intensity 0. Returns the number of
// such steps. A scan whose steps are not equally spaced cannot be a LaserScan: ranges
// are written as they are and the caller should not mix windows.
std::size_t encode_laser_scan(std::string& out, const LaserScan& scan, std::string_view frame_id);

// foxglove.PointCloud of labelled points (the robot frame `frame_id`), 20 bytes a point:
// x y z intensity (float32, offsets 0 4 8 12), class (uint8, 16: TerrainClass value)
// and red green blue (uint8, 17 18 19: the terrain palette), so a viewer colours by
// class with "RGB" or by the class field with a colour map. labels.size() must equal
// points.size() (the shorter is used). `scratch` holds the packed bytes.
void encode_point_cloud(std::string& out, Nanoseconds stamp_ns, std::string_view frame_id,
                        const PointCloud& points, std::span<const TerrainClass> labels,
                        std::vector<std::byte>& scratch);

// The terrain map as a window of cells, row-major from its corner (x rows, y columns:
// cell (r, c) covers x0 + c*cell_m, y0 + r*cell_m).
struct GridWindow {
  Nanoseconds stamp_ns = 0;
  double origin_x_m = 0.0, origin_y_m = 0.0;  // the window's corner in frame_id
  double cell_m = 0.05;
  std::size_t columns = 0, rows = 0;
  std::span<const TerrainClass> terrain;         // columns * rows, unknown where no label
  std::span<const std::uint8_t> confidence_pct;  // columns * rows, 0..100
};
// foxglove.Grid, 6 bytes a cell: class (uint8 0), confidence_pct (uint8 1), red green
// blue alpha (uint8 2..5: the palette; alpha 0 for unknown cells, so they are clear).
void encode_grid(std::string& out, std::string_view frame_id, const GridWindow& grid,
                 std::vector<std::byte>& scratch);

struct Transform {
  Nanoseconds stamp_ns = 0;
  std::string_view parent_frame_id, child_frame_id;
  double tx_m = 0.0, ty_m = 0.0, tz_m = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;  // the child's orientation in the parent
};
// foxglove.FrameTransforms.
void encode_frame_transforms(std::string& out, std::span<const Transform> transforms);

// foxglove.LogLevel values.
enum class LogLevel : std::uint8_t { unknown = 0, debug = 1, info = 2, warning = 3, error = 4, fatal = 5 };
// foxglove.Log (file "", line 0: the message names its site).
void encode_log(std::string& out, Nanoseconds stamp_ns, LogLevel level, std::string_view message,
                std::string_view name);

// footing.CanFrame: one classic CAN frame, decoded when its id is one of the contract's
// (base_id + 0..6; locomotion_if/footing.dbc, footing-terrain-2: the shape and hazard
// messages' unknown values are written as null); other ids are written with message
// "unknown" and decode "not_ours". Returns false when the frame is the contract's but
// did not decode (wrong length, bad E2E CRC, a value the contract does not define).
// `sent`: whether the CAN backend took the frame.
bool encode_can_frame(std::string& out, Nanoseconds stamp_ns, std::uint32_t id,
                      std::span<const std::uint8_t> data, std::uint16_t base_id, bool sent = true);

}  // namespace footing::foxglove
