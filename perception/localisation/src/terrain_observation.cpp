// The filter's observation from the terrain map (terrain_observation.hpp).
#include "footing/localisation/terrain_observation.hpp"

#include <cmath>
#include <limits>

#include "footing/mapping/terrain_map.hpp"
#include "saved_cell.hpp"

namespace footing::localisation {
namespace {

std::size_t steps(float lo, float hi, float spacing) noexcept {
  if (!(spacing > 0.0F) || !(hi >= lo)) return 0;
  return static_cast<std::size_t>(std::floor((hi - lo) / spacing + 1e-4F)) + 1;
}

}  // namespace

std::size_t ObservationGrid::points() const noexcept {
  return steps(x_min_m, x_max_m, spacing_m) * steps(y_min_m, y_max_m, spacing_m);
}

ObservationCounts observe_terrain_map(const mapping::TerrainMap& map,
                                      const Eigen::Isometry3f& world_from_robot, Nanoseconds now_ns,
                                      const ObservationGrid& grid, std::span<ObservedCell> out) noexcept {
  ObservationCounts counts;
  const std::size_t nx = steps(grid.x_min_m, grid.x_max_m, grid.spacing_m);
  const std::size_t ny = steps(grid.y_min_m, grid.y_max_m, grid.spacing_m);
  // The grid on the ground plane: the robot's position and the yaw of its x axis (a legged
  // body's roll and pitch do not tilt the grid).
  const Eigen::Vector3f t = world_from_robot.translation();
  const float yaw = yaw_of(world_from_robot);
  const float c = std::cos(yaw), s = std::sin(yaw);
  const float prior = map.config().evidence_prior;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      ++counts.points;
      const float x = grid.x_min_m + float(ix) * grid.spacing_m;
      const float y = grid.y_min_m + float(iy) * grid.spacing_m;
      const float wx = t.x() + c * x - s * y, wy = t.y() + s * x + c * y;
      const detail::SavedCell cell = detail::saved_cell_from_view(map.at(wx, wy, now_ns), prior);
      const bool has_height = (cell.flags & kCellObserved) != 0 && cell.variance_m2 <= grid.max_variance_m2;
      const bool has_class = (cell.flags & kCellLabelled) != 0;
      if (!has_height && !has_class) {
        ++counts.unobserved;
        continue;
      }
      if (counts.cells >= out.size()) {
        ++counts.truncated;
        continue;
      }
      ObservedCell& o = out[counts.cells++];
      o.x_m = x;
      o.y_m = y;
      o.height_m = has_height ? cell.elevation_m - t.z() : std::numeric_limits<float>::quiet_NaN();
      o.probability = has_class ? cell.probability : std::array<float, 4>{};
    }
  }
  return counts;
}

}  // namespace footing::localisation
