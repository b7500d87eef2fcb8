// A saved map of a whole route, filled from the terrain map's rolling window as the robot
// walks (issue 19). The terrain map holds 8 m around the robot; 003 localises on a 120 m
// track, so the map a later run localises on is the windows of an earlier run pasted into
// one larger grid of the same cells. Pure computation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/localisation/saved_map.hpp"

namespace footing::mapping {
class TerrainMap;
}

namespace footing::localisation {

// The route's rectangle in the odometry frame (min and max corners) and the terrain map's
// cell size.
struct RouteMapBounds {
  double x_min_m = 0.0, y_min_m = 0.0, x_max_m = 0.0, y_max_m = 0.0;
  float cell_m = 0.04F;
};

// An empty saved map covering the bounds, its origin on the terrain map's cell grid (a
// multiple of cell_m, so a window's cells land on its cells one to one). invalid_argument
// (naming the field) for a cell size or bounds the saved map cannot hold; capacity_exceeded
// for more than kMaxSavedMapCells cells.
[[nodiscard]] Detailed<SavedMap> make_route_map(const RouteMapBounds& bounds);

struct PasteCounts {
  std::size_t observed = 0;  // window cells with an elevation copied
  std::size_t labelled = 0;  // window cells with class probabilities copied
  std::size_t outside = 0;   // window cells with either that fall outside the route map
};

// Copies every window cell with an elevation or class probabilities (as
// saved_map_from_terrain_map reads them at now_ns) into `route`: the latest window wins
// cell by cell, cells without either keep what an earlier window gave them. A map whose
// cell size differs from the route's copies nothing (everything is counted outside).
PasteCounts paste_terrain_window(const mapping::TerrainMap& map, Nanoseconds now_ns, SavedMap& route);

}  // namespace footing::localisation
