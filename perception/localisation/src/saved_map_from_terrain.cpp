// SavedMap from the terrain map's current window (saved_map.hpp).
#include "footing/localisation/saved_map.hpp"
#include "footing/mapping/terrain_map.hpp"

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
      const mapping::CellView c = map.at(x, y, now_ns);
      const std::size_t i = out.index(ix, iy);
      if (!c.in_window) continue;
      std::uint8_t f = 0;
      if (c.observed && std::isfinite(c.elevation_m) && std::isfinite(c.variance_m2)) {
        f |= kCellObserved;
        out.elevation_m[i] = c.elevation_m;
        out.variance_m2[i] = c.variance_m2;
      }
      float sum = 0.0F;
      for (const float p : c.probability) sum += p;
      std::array<float, 4> p{};
      if (sum > 0.0F) {
        for (std::size_t k = 0; k < 4; ++k) p[k] = c.probability[k] / sum;
        f |= kCellLabelled;
      } else {
        float evidence = 0.0F;
        for (const float e : c.evidence) evidence += e;
        if (evidence > 0.0F) {
          const float total = evidence + 4.0F * prior;
          for (std::size_t k = 0; k < 4; ++k) p[k] = (c.evidence[k] + prior) / total;
          f |= kCellLabelled;
        }
      }
      if ((f & kCellLabelled) != 0) out.probability[i] = p;
      out.flags[i] = f;
    }
  }
  return out;
}

}  // namespace footing::localisation
