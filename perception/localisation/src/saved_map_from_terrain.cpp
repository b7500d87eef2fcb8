// SavedMap from the terrain map's current window (saved_map.hpp).
#include "footing/localisation/saved_map.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "saved_cell.hpp"

namespace footing::localisation {

SavedMap saved_map_from_terrain_map(const mapping::TerrainMap& map, Nanoseconds now_ns) {
  SavedMap out;
  const auto n = static_cast<std::uint32_t>(map.config().cells);
  const float cell_m = map.config().cell_m;
  const auto origin = map.origin_cell();
  out.cell_m = cell_m;
  out.origin_x_m = double(origin[0]) * double(cell_m);
  out.origin_y_m = double(origin[1]) * double(cell_m);
  out.resize(n, n);
  if (!map.placed()) return out;
  const float prior = map.config().evidence_prior;
  for (std::uint32_t iy = 0; iy < n; ++iy) {
    for (std::uint32_t ix = 0; ix < n; ++ix) {
      // The cell's centre, in the map's own cell arithmetic (cell_of = floor(v / cell_m)).
      const float x = (float(origin[0]) + float(ix) + 0.5F) * cell_m;
      const float y = (float(origin[1]) + float(iy) + 0.5F) * cell_m;
      const detail::SavedCell c = detail::saved_cell_from_view(map.at(x, y, now_ns), prior);
      const std::size_t i = out.index(ix, iy);
      out.flags[i] = c.flags;
      out.elevation_m[i] = c.elevation_m;
      out.variance_m2[i] = c.variance_m2;
      out.probability[i] = c.probability;
    }
  }
  return out;
}

}  // namespace footing::localisation
