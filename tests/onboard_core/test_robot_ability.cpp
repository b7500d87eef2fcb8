// One robot, four descriptions: the simulator's ground truth (sim::world::RobotAbility,
// the reference), the terrain map's negotiability limits (mapping::RobotAbility), the gait
// selector's shape limits (loco::SelectorConfig) and footingd's configuration defaults
// (platform::MapConfig). Where they mean the same thing their defaults must agree; this
// fails when one of them drifts (docs/terrain-map.md, "One robot").
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/mapping/robot_ability.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "footing/platform/config.hpp"
#include "footing/sim/world/truth.hpp"

using namespace footing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool near_m(double a, double b) {
  return std::abs(a - b) < 1e-6;
}
bool near_rad(double a, double b) {
  return std::abs(a - b) < 0.5 * kDeg;
}  // the sim states 0.175 for 10 deg

}  // namespace

TEST_CASE("the robot's abilities agree between the ground truth, the map, the selector and the config",
          "[robot_ability]") {
  const sim::world::RobotAbility truth;
  const mapping::RobotAbility map;
  const loco::SelectorConfig selector;
  const platform::MapConfig config;

  // The most the high-step gait climbs, up and down: beyond it an obstacle / a stop.
  CHECK(near_m(map.max_step_m, truth.max_step_m));
  CHECK(near_m(selector.max_step_up_mm / 1000.0, truth.max_step_m));
  CHECK(near_m(selector.max_step_down_mm / 1000.0, truth.max_step_m));
  CHECK(near_m(config.max_step_m, truth.max_step_m));

  // The steepest slope walked.
  CHECK(near_rad(map.max_slope_rad, truth.max_slope_rad));
  CHECK(near_rad(selector.max_slope_deg * kDeg, truth.max_slope_rad));
  CHECK(near_rad(config.max_slope_deg * kDeg, truth.max_slope_rad));

  // The normal gait's clearance: a step from it needs the high step (the selector's own
  // threshold on the step it is sent).
  CHECK(near_m(selector.high_step_min_mm / 1000.0, truth.free_step_m));
  // The map's free/rough boundary is one score for step, slope and roughness: at the
  // default it gives the truth's free slope exactly; its free step (8 cm) lies between the
  // truth's free step and its climb limit (documented, the selector applies the 5 cm).
  const double free_share = 1.0 - static_cast<double>(map.free_min_score);
  CHECK(near_rad(free_share * static_cast<double>(map.max_slope_rad), truth.free_slope_rad));
  CHECK(free_share * static_cast<double>(map.max_step_m) > truth.free_step_m);
  CHECK(free_share * static_cast<double>(map.max_step_m) < truth.max_step_m);
  CHECK(near_m(config.free_min_score, map.free_min_score));

  // Holes: deeper than gap_depth and wider than max_gap are gaps.
  CHECK(near_m(map.gap_depth_m, truth.gap_depth_m));
  CHECK(near_m(map.max_gap_m, truth.max_gap_m));
  CHECK(near_m(config.gap_depth_m, truth.gap_depth_m));
  CHECK(near_m(config.max_gap_m, truth.max_gap_m));
  // The map can only call a hole a gap if it looks for the far side beyond max_gap.
  CHECK(map.gap_close_radius_m > map.max_gap_m);
  CHECK(near_m(config.gap_close_radius_m, map.gap_close_radius_m));
  CHECK(config.gap_close_radius_m > config.max_gap_m);

  // The map-only keys: the configuration's defaults are the map's.
  CHECK(near_m(config.max_roughness_m, map.max_roughness_m));
  const mapping::TerrainMapConfig window;
  CHECK(near_m(config.cell_m, window.cell_m));
  CHECK(config.cells == window.cells);
}
