// The report's bird's-eye view at the end of a run: the terrain map the on-board
// pipeline built (left) and the world's ground truth (right), 5 m x 5 m around the robot.
#pragma once

#include "footing/core/clock.hpp"
#include "footing/core/image.hpp"
#include "footing/mapping/terrain_grid.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::bench::hil {

// now_ns: the rig's clock; world time is now_ns - t0_ns.
ImageRgb8 birdseye(const sim::world::World& world, const mapping::TerrainGrid& grid, Nanoseconds now_ns,
                   Nanoseconds t0_ns);

}  // namespace footing::bench::hil
