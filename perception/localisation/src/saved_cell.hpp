// One terrain-map cell as a saved map keeps it (saved_map_from_terrain_map and the route
// map's paste_terrain_window read the window the same way).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "footing/localisation/saved_map.hpp"
#include "footing/mapping/terrain_map.hpp"

namespace footing::localisation::detail {

struct SavedCell {
  std::uint8_t flags = 0;  // kCellObserved | kCellLabelled
  float elevation_m = 0.0F, variance_m2 = 0.0F;
  std::array<float, 4> probability{};
};

// The elevation and variance of an observed cell as TerrainMap::at reads them (with the
// growth for the distance walked); the class probabilities after the CRF where the map has
// them, else the faded Dirichlet evidence plus its prior, normalised, where there is any.
inline SavedCell saved_cell_from_view(const mapping::CellView& c, float evidence_prior) noexcept {
  SavedCell s;
  if (!c.in_window) return s;
  if (c.observed && std::isfinite(c.elevation_m) && std::isfinite(c.variance_m2)) {
    s.flags |= kCellObserved;
    s.elevation_m = c.elevation_m;
    s.variance_m2 = c.variance_m2;
  }
  float sum = 0.0F;
  for (const float p : c.probability) sum += p;
  if (sum > 0.0F) {
    for (std::size_t k = 0; k < 4; ++k) s.probability[k] = c.probability[k] / sum;
    s.flags |= kCellLabelled;
  } else {
    float evidence = 0.0F;
    for (const float e : c.evidence) evidence += e;
    if (evidence > 0.0F) {
      const float total = evidence + 4.0F * evidence_prior;
      for (std::size_t k = 0; k < 4; ++k) s.probability[k] = (c.evidence[k] + evidence_prior) / total;
      s.flags |= kCellLabelled;
    }
  }
  return s;
}

}  // namespace footing::localisation::detail
