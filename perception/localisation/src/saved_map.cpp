// SavedMap's layers and checks (saved_map.hpp). The copy of the terrain map's window is in
// saved_map_from_terrain.cpp, so the codec and the checks build without the map (the fuzzer).
#include "footing/localisation/saved_map.hpp"

#include <string>

namespace footing::localisation {
namespace {

std::unexpected<DetailedError> invalid(std::string message) {
  return fail(Error::invalid_argument, std::move(message));
}

std::string cell_name(const SavedMap& m, std::size_t i) {
  return "cell (" + std::to_string(i % m.width) + ", " + std::to_string(i / m.width) + ")";
}

}  // namespace

void SavedMap::resize(std::uint32_t w, std::uint32_t h) {
  width = w;
  height = h;
  const std::size_t n = cells();
  elevation_m.assign(n, 0.0F);
  variance_m2.assign(n, 0.0F);
  probability.assign(n, std::array<float, 4>{});
  flags.assign(n, 0);
}

Detailed<void> check_saved_map(const SavedMap& m) {
  if (m.width == 0 || m.height == 0 || m.width > kMaxSavedMapSide || m.height > kMaxSavedMapSide) {
    return invalid("grid " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                   " cells: each side must be 1.." + std::to_string(kMaxSavedMapSide));
  }
  if (std::uint64_t{m.width} * m.height > kMaxSavedMapCells) {
    return invalid("grid " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                   " cells, more than " + std::to_string(kMaxSavedMapCells));
  }
  if (!(std::isfinite(m.cell_m) && m.cell_m >= kMinSavedMapCellM && m.cell_m <= kMaxSavedMapCellM)) {
    return invalid("cell size " + std::to_string(m.cell_m) + " m outside [0.005, 10]");
  }
  if (!(std::isfinite(m.origin_x_m) && std::isfinite(m.origin_y_m) &&
        std::abs(m.origin_x_m) <= kMaxSavedMapOriginM && std::abs(m.origin_y_m) <= kMaxSavedMapOriginM)) {
    return invalid("origin (" + std::to_string(m.origin_x_m) + ", " + std::to_string(m.origin_y_m) +
                   ") m is not finite within 1e6 m");
  }
  const std::size_t n = m.cells();
  if (m.elevation_m.size() != n || m.variance_m2.size() != n || m.probability.size() != n ||
      m.flags.size() != n) {
    return invalid("layers do not have one entry per cell (" + std::to_string(n) + ")");
  }
  if (m.note.size() > kMaxSavedMapNoteBytes) {
    return invalid("note of " + std::to_string(m.note.size()) + " bytes, more than " +
                   std::to_string(kMaxSavedMapNoteBytes));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t f = m.flags[i];
    if ((f & ~kCellFlagMask) != 0) return invalid(cell_name(m, i) + ": unknown flags " + std::to_string(f));
    if ((f & kCellObserved) != 0) {
      if (!(std::isfinite(m.elevation_m[i]) && std::abs(m.elevation_m[i]) <= kMaxSavedMapElevationM)) {
        return invalid(cell_name(m, i) + ": elevation " + std::to_string(m.elevation_m[i]) +
                       " m is not finite within 1e4 m");
      }
      if (!(std::isfinite(m.variance_m2[i]) && m.variance_m2[i] >= 0.0F)) {
        return invalid(cell_name(m, i) + ": variance " + std::to_string(m.variance_m2[i]) +
                       " m^2 is not finite and >= 0");
      }
    } else if (m.elevation_m[i] != 0.0F || m.variance_m2[i] != 0.0F) {
      return invalid(cell_name(m, i) + ": not observed but elevation or variance is not 0");
    }
    if ((f & kCellLabelled) != 0) {
      float sum = 0.0F;
      for (const float p : m.probability[i]) {
        if (!(p >= 0.0F && p <= 1.0F))
          return invalid(cell_name(m, i) + ": probability " + std::to_string(p) + " outside [0, 1]");
        sum += p;
      }
      if (std::abs(sum - 1.0F) > 1e-3F)
        return invalid(cell_name(m, i) + ": probabilities sum to " + std::to_string(sum) + ", not 1");
    } else {
      for (const float p : m.probability[i]) {
        if (p != 0.0F) return invalid(cell_name(m, i) + ": not labelled but a probability is not 0");
      }
    }
  }
  return {};
}

}  // namespace footing::localisation
