// The particle filter's observation from the live terrain map (issue 19): a grid of cells
// over the laser's footprint in the robot frame, each with what the map knows there (its
// height above the ground the robot stands on, its class probabilities). The same code
// serves the bench's route protocol and, later, footingd. Allocation-free.
#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/localisation/particle_filter.hpp"

namespace footing::mapping {
class TerrainMap;
}

namespace footing::localisation {

// A rectangle of the robot frame sampled every spacing_m (x forward, y left). The default
// is the terrain map's 8 m window short of its edges: 3.5 m behind to 4 m ahead, 4 m either
// side, every 0.25 m (31 x 33 = 1,023 points, of which the observed ones, some 570 to 680
// on the bench's routes, become cells). Cells behind the robot were seen moments ago by the
// same run and are as much a part of what it knows as those ahead. On object_park's route
// tests the laser's footprint ahead only (0.4..4 m, +-3 m) localised 3 and 7 of 12 tests
// at weight exponents 4 and 16, this grid 12 of 12 at both (docs/localisation.md).
struct ObservationGrid {
  float x_min_m = -3.5F, x_max_m = 4.0F;
  float y_min_m = -4.0F, y_max_m = 4.0F;
  float spacing_m = 0.25F;
  // Map cells more uncertain than this give no height (the terrain map's own limit).
  float max_variance_m2 = 0.03F * 0.03F;
  [[nodiscard]] std::size_t points() const noexcept;
};

struct ObservationCounts {
  std::size_t points = 0;      // grid points looked up
  std::size_t cells = 0;       // written to the output (with a height or classes)
  std::size_t unobserved = 0;  // grid points where the map had neither
  std::size_t truncated = 0;   // cells that did not fit the output span
};

// Looks the grid up in `map` at now_ns, the grid placed by world_from_robot (odometry
// frame; only its x, y and yaw place the grid: the grid lies on the ground plane). A
// cell's height is its elevation minus the robot origin's z (the robot frame's origin is
// on the ground under it), NaN when the map has no usable elevation there; its
// probabilities as saved_map_from_terrain_map reads them, zeros when unlabelled. Grid
// points with neither are left out. Writes at most out.size() cells, in grid order.
ObservationCounts observe_terrain_map(const mapping::TerrainMap& map,
                                      const Eigen::Isometry3f& world_from_robot, Nanoseconds now_ns,
                                      const ObservationGrid& grid, std::span<ObservedCell> out) noexcept;

}  // namespace footing::localisation
