// The route map (route_map.hpp): the terrain map's windows pasted into one grid.
#include "footing/localisation/route_map.hpp"

#include <cmath>
#include <string>

#include "footing/mapping/terrain_map.hpp"
#include "saved_cell.hpp"

namespace footing::localisation {

Detailed<SavedMap> make_route_map(const RouteMapBounds& b) {
  const auto bad = [](std::string m) { return fail(Error::invalid_argument, std::move(m)); };
  if (!(b.cell_m >= kMinSavedMapCellM && b.cell_m <= kMaxSavedMapCellM)) return bad("cell_m: out of range");
  for (const double v : {b.x_min_m, b.y_min_m, b.x_max_m, b.y_max_m}) {
    if (!(std::abs(v) <= kMaxSavedMapOriginM)) return bad("bounds: not finite or beyond 1e6 m");
  }
  if (!(b.x_max_m > b.x_min_m)) return bad("x_max_m: not above x_min_m");
  if (!(b.y_max_m > b.y_min_m)) return bad("y_max_m: not above y_min_m");
  const double cell = double(b.cell_m);
  // The terrain map's cell arithmetic is floor(v / cell_m) in float: whole cells either side.
  const double ix0 = std::floor(b.x_min_m / cell), iy0 = std::floor(b.y_min_m / cell);
  const double ix1 = std::floor(b.x_max_m / cell), iy1 = std::floor(b.y_max_m / cell);
  const double w = ix1 - ix0 + 1.0, h = iy1 - iy0 + 1.0;
  if (w * h > double(kMaxSavedMapCells) || w > double(kMaxSavedMapSide) || h > double(kMaxSavedMapSide)) {
    return fail(Error::capacity_exceeded, "bounds: " + std::to_string(static_cast<long long>(w)) + " x " +
                                              std::to_string(static_cast<long long>(h)) + " cells, at most " +
                                              std::to_string(kMaxSavedMapCells));
  }
  SavedMap m;
  m.cell_m = b.cell_m;
  m.origin_x_m = ix0 * cell;
  m.origin_y_m = iy0 * cell;
  m.resize(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h));
  return m;
}

PasteCounts paste_terrain_window(const mapping::TerrainMap& map, Nanoseconds now_ns, SavedMap& route) {
  PasteCounts counts;
  if (!map.placed()) return counts;
  const int n = map.config().cells;
  const float cell_m = map.config().cell_m;
  const auto origin = map.origin_cell();
  const bool same_cells = cell_m == route.cell_m;
  // The route's lowest cell in the terrain map's integer cell coordinates.
  const auto rx0 = static_cast<std::int64_t>(std::llround(route.origin_x_m / double(route.cell_m)));
  const auto ry0 = static_cast<std::int64_t>(std::llround(route.origin_y_m / double(route.cell_m)));
  const float prior = map.config().evidence_prior;
  for (int wy = 0; wy < n; ++wy) {
    for (int wx = 0; wx < n; ++wx) {
      const std::int64_t cx = std::int64_t{origin[0]} + wx, cy = std::int64_t{origin[1]} + wy;
      const float x = (float(cx) + 0.5F) * cell_m, y = (float(cy) + 0.5F) * cell_m;
      const detail::SavedCell c = detail::saved_cell_from_view(map.at(x, y, now_ns), prior);
      if (c.flags == 0) continue;
      const std::int64_t ix = cx - rx0, iy = cy - ry0;
      if (!same_cells || ix < 0 || iy < 0 || ix >= std::int64_t{route.width} ||
          iy >= std::int64_t{route.height}) {
        ++counts.outside;
        continue;
      }
      const std::size_t i = route.index(static_cast<std::uint32_t>(ix), static_cast<std::uint32_t>(iy));
      if ((c.flags & kCellObserved) != 0) {
        route.elevation_m[i] = c.elevation_m;
        route.variance_m2[i] = c.variance_m2;
        ++counts.observed;
      }
      if ((c.flags & kCellLabelled) != 0) {
        route.probability[i] = c.probability;
        ++counts.labelled;
      }
      route.flags[i] |= c.flags;
    }
  }
  return counts;
}

}  // namespace footing::localisation
