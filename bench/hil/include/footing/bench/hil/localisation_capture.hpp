// Issue 19's route protocol, the run's side: while a scenario runs, the terrain map's
// windows pasted into a map of the whole route, and the particle filter's observations
// (the live terrain map around the robot, terrain_observation.hpp) with the true pose at
// each. footing-localise (bench/localisation) builds a map from one run and localises
// another run's observations on it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/localisation/particle_filter.hpp"
#include "footing/localisation/route_map.hpp"
#include "footing/localisation/saved_map.hpp"
#include "footing/localisation/terrain_observation.hpp"

namespace footing::bench::hil {

struct CapturedObservation {
  double t_s = 0.0;                    // simulated seconds from the start of the run
  Eigen::Isometry3f world_from_robot;  // the true pose (the world frame = the map frame)
  std::vector<localisation::ObservedCell> cells;
};

struct LocalisationCapture {
  // Set by the caller before the run.
  localisation::ObservationGrid grid;
  double observation_period_s = 1.0;  // one observation per sweep (tilt period 2 s)
  double paste_period_s = 1.0;        // the window into the route map (the robot walks < 1 m)
  localisation::SavedMap route_map;   // sized by the caller (make_route_map), filled by the run

  // Filled by the run.
  std::vector<CapturedObservation> observations;
  std::uint64_t cells_outside_route = 0;  // window cells that fell off the route map (summed over pastes)
  std::uint64_t empty_observations = 0;   // observations without a cell (not kept)
  std::uint64_t truncated_cells = 0;
};

}  // namespace footing::bench::hil
