// The report's bird's-eye view at the end of a run: the terrain map the on-board
// pipeline built and the world's ground truth, 5 m x 5 m around the robot, as two
// layers of class values (BirdseyeLayers, bench_run.hpp; drawn by report.cpp and
// bench/hil/tools/report_figures.py).
#pragma once

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/clock.hpp"
#include "footing/mapping/terrain_grid.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::bench::hil {

// now_ns: the rig's clock; world time is now_ns - t0_ns.
BirdseyeLayers birdseye(const sim::world::World& world, const mapping::TerrainGrid& grid, Nanoseconds now_ns,
                        Nanoseconds t0_ns);

}  // namespace footing::bench::hil
