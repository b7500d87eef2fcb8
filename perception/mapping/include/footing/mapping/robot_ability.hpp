// What the robot can walk over: the critical values the negotiability layer compares the
// map's shape against. These describe the robot (a ~10 kg quadruped, docs/can-contract.md's
// gait table), not a data set: change them when the robot changes, never to make a score.
#pragma once

#include <numbers>

namespace footing::mapping {

struct RobotAbility {
  // The highest step (up or down) the high-step gait climbs: the swing foot clears about
  // 0.16 m on this robot's legs, less a margin. A step at or above it is an obstacle.
  float max_step_m = 0.15F;
  // The steepest slope the feet hold on (friction cone of rubber feet on dry concrete
  // ~0.6 -> 31 deg, less a margin).
  float max_slope_rad = 25.0F * std::numbers::pi_v<float> / 180.0F;
  // Ground whose residuals to a local plane have this standard deviation is an obstacle:
  // a foot (3 cm across) would land on a point half a step height off the plane.
  float max_roughness_m = 0.05F;
  // The widest hole the gait steps over without a foot falling in (a quarter of the
  // ~0.25 m stride of the slowest gait with a foot's width of margin).
  float max_gap_m = 0.10F;
  // A cell this much below its neighbour is part of a hole (the gap check's depth,
  // traversability_estimation's negative-obstacle threshold).
  float gap_depth_m = 0.12F;
  // How far the gap check looks for the other side of a hole.
  float gap_close_radius_m = 0.30F;
  // Score s = 1 - x / x_crit for each of slope, step and roughness: s <= 0 is an obstacle,
  // s < free_min_score is rough (a step above half the climbable one needs the high-step
  // gait), else free.
  float free_min_score = 0.5F;
};

}  // namespace footing::mapping
