// The /tf tree of a scan (docs/visualisation.md), as foxglove::Transform values, for
// both consumers: footing-export's MCAP files and footingd's live view. One place, so
// the two send the same frames:
//
//   odom -> base_link     where the robot was at the scan (and at the image time the
//                         labelled points are expressed at, when that differs)
//   base_link -> laser    the nodding scanner at the tilt of the line's middle point
//   base_link -> camera   fixed (camera_transform)
//
// Pure and real-time safe: no allocation (the frame ids are the static names of
// footing/foxglove/schemas.hpp, so the values can be copied between threads).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "footing/core/laser_scan.hpp"
#include "footing/foxglove/messages.hpp"
#include "footing/onboard_core/terrain_pipeline.hpp"

namespace footing::daemon {

inline constexpr std::size_t kMaxScanTransforms = 3;

// The moving transforms of one scan into `out`; returns how many (1 when the line has no
// points: only odom -> base_link at the scan's time).
std::size_t scan_transforms(const onboard_core::TerrainPipeline& pipeline, const LaserScan& scan,
                            const onboard_core::LineResult& line,
                            std::array<foxglove::Transform, kMaxScanTransforms>& out) noexcept;

// base_link -> camera (the camera's fixed mount), stamped t.
foxglove::Transform camera_transform(const onboard_core::TerrainPipelineConfig& config,
                                     Nanoseconds t) noexcept;

// The terrain map window both consumers send as foxglove.Grid: the whole window the
// grid holds, centred on the robot's cell at t, cells of the grid's size.
struct MapWindow {
  Nanoseconds stamp_ns = 0;
  double origin_x_m = 0.0, origin_y_m = 0.0;  // the corner, odom frame
  double cell_m = 0.05;
  std::size_t side = 0;  // cells per side
};
MapWindow map_window(const onboard_core::TerrainPipeline& pipeline, Nanoseconds t) noexcept;
// Rows [row_begin, row_end) of the window, read cell by cell (labels older than the
// grid's max age read as unknown) into `terrain` and `confidence_pct` (side x side,
// row-major). The live view reads a few rows a cycle so no cycle pays for the whole map.
void read_map_rows(const onboard_core::TerrainPipeline& pipeline, const MapWindow& window,
                   std::size_t row_begin, std::size_t row_end, std::span<TerrainClass> terrain,
                   std::span<std::uint8_t> confidence_pct) noexcept;

}  // namespace footing::daemon
