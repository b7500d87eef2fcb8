// SavedMap from the terrain map's current window (saved_map.hpp): a map of exactly the
// window's cells, filled by the route map's paste (route_map.hpp), so both read a window
// cell the same way.
#include "footing/localisation/route_map.hpp"
#include "footing/localisation/saved_map.hpp"
#include "footing/mapping/terrain_map.hpp"

namespace footing::localisation {

SavedMap saved_map_from_terrain_map(const mapping::TerrainMap& map, Nanoseconds now_ns) {
  SavedMap out;
  const auto n = static_cast<std::uint32_t>(map.config().cells);
  const auto origin = map.origin_cell();
  out.cell_m = map.config().cell_m;
  out.origin_x_m = double(origin[0]) * double(out.cell_m);
  out.origin_y_m = double(origin[1]) * double(out.cell_m);
  out.resize(n, n);
  (void)paste_terrain_window(map, now_ns, out);  // every window cell lands on the map: none outside
  return out;
}

}  // namespace footing::localisation
