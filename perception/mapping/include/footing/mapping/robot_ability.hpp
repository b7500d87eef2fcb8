// What the robot can walk over: the critical values the negotiability layer compares the
// map's shape against. These describe the robot (a ~10 kg quadruped, docs/can-contract.md's
// gait table), not a data set: change them when the robot changes, never to make a score.
#pragma once

#include <numbers>

namespace footing::mapping {

struct RobotAbility {
  // The highest step (up or down) the high-step gait climbs: the swing foot clears about
  // 0.16 m on this robot's legs (the simulator's ground truth, sim/world truth.hpp, and the
  // gait selector's stop limits use the same value). A step at or above it is an obstacle.
  float max_step_m = 0.16F;
  // The steepest slope the high-step gait walks (the ground truth's and the selector's
  // 20 deg; rubber feet on dry concrete would hold ~31 deg, friction ~0.6: the margin is
  // for wet grass and the legs' reach, not the friction alone).
  float max_slope_rad = 20.0F * std::numbers::pi_v<float> / 180.0F;
  // Ground whose residuals to a local plane have this standard deviation is an obstacle:
  // a foot (3 cm across) would land on a point half a step height off the plane.
  float max_roughness_m = 0.05F;
  // The widest hole the robot steps across without a foot falling in (the ground truth's
  // 0.25 m: a narrower deep gully is rough, not a gap).
  float max_gap_m = 0.25F;
  // A cell this much below its neighbour is part of a hole (the gap check's depth,
  // traversability_estimation's negative-obstacle threshold).
  float gap_depth_m = 0.12F;
  // How far the gap check looks for the other side of a hole. Must exceed max_gap_m, else
  // no hole is ever a gap. Not larger: the check takes a closed run in any of 8 directions,
  // so a narrow slot's long axis would close within a larger radius and read as a gap
  // (docs/terrain-map.md, "One robot").
  float gap_close_radius_m = 0.30F;
  // Score s = 1 - x / x_crit for each of slope, step and roughness: s <= 0 is an obstacle,
  // s < free_min_score is rough, else free. At 0.5 the free limits are 8 cm of step, 10 deg
  // of slope (the ground truth's free slope) and 2.5 cm of roughness; the ground truth's free
  // step is 5 cm, which one score for all three criteria cannot also give: the gait
  // selector applies the 5 cm to the step height it is sent (high_step_min_mm).
  float free_min_score = 0.5F;
};

}  // namespace footing::mapping
