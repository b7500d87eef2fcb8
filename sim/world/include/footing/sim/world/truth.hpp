// Ground truth for a terrain map (issue 14): per map cell the true height, terrain class
// and negotiability, and the list of the scene's steps and gaps, from the World's geometry
// and one documented robot-ability model (docs/simulation.md, "Ground truth for maps").
// Built once per scene (allocates the feature list); the queries after construction are
// const, allocate nothing and may run on several threads at once.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "footing/core/negotiability.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/sim/world/world.hpp"

namespace footing::sim::world {

// The map's negotiability classes, with issue 14's values (unknown = 0 is "no evidence";
// the truth itself is never unknown).
// The map's classes (footing/core/negotiability.hpp), so truth and map compare directly.
using footing::kNegotiabilityCount;
using footing::Negotiability;
using footing::to_string;

// What the robot can cross, the one place the truth's thresholds are defined. Defaults: a
// small quadruped of about 0.4 m body length with a high-step gait (issue 14's figures;
// traversability_estimation's 0.12 m gap depth).
struct RobotAbility {
  // A foot placed anywhere on a cell touches the ground within this of the cell: a step
  // that close to the cell is under the foot.
  double foot_radius_m = 0.03;
  // The normal gait's foot clearance and the slope it walks without adapting: below both,
  // a cell is free.
  double free_step_m = 0.05;
  double free_slope_rad = 0.175;  // 10 degrees
  // The most the high-step gait climbs up or down, and the steepest slope it walks: up to
  // these, rough; beyond, an obstacle.
  double max_step_m = 0.16;
  double max_slope_rad = 0.35;  // 20 degrees
  // A ditch or hole deeper than gap_depth_m below its rim and wider (its least width) than
  // max_gap_m, the widest the robot steps across, is a gap: a foot there falls in. Narrower
  // deep ones are stepped across: rough.
  double gap_depth_m = 0.12;
  double max_gap_m = 0.25;
};

struct CellTruth {
  double height_m = 0.0;      // mean surface height over the cell (obstacle tops included)
  double min_height_m = 0.0;  // over the foot region: the cell grown by foot_radius_m
  double max_height_m = 0.0;
  // The largest height change under a foot on the cell: max - min over the foot region, or
  // an obstacle's rise above the ground there if larger (the top of a box is flat but not
  // reachable).
  double step_m = 0.0;
  double slope_rad = 0.0;                         // of the ground at the centre (plane, waves, ramp)
  TerrainClass material = TerrainClass::unknown;  // of the surface at the centre
  Negotiability negotiability = Negotiability::unknown;
  int obstacle = -1;  // the obstacle at the centre, or -1
  int relief = -1;    // the relief polygon at the centre, or -1
};

enum class FeatureKind : std::uint8_t { step, gap };

// A step: a stretch of one relief polygon edge where the ground changes height by more than
// the normal gait's clearance (free_step_m), found in 5 cm pieces, reported once (by the
// later of two polygons sharing it; the rims of gaps belong to the gap). A gap: a ditch or
// hole that is one (RobotAbility).
struct TerrainFeature {
  FeatureKind kind = FeatureKind::step;
  int relief = -1;          // index into Scene::relief
  int edge = -1;            // step: the edge from polygon point `edge` to the next
  Vec2 a_m = {}, b_m = {};  // step: the edge's ends; gap: the polygon's bounding box corners
  // step: the rise crossing the edge from outside the polygon to inside (+ up, - down);
  // gap: its depth below the rim (positive).
  double height_m = 0.0;
  double width_m = 0.0;  // step: the stretch's length; gap: its least width
};

class GroundTruth {
 public:
  // Keeps a reference: the World must outlive it.
  explicit GroundTruth(const World& world, RobotAbility ability = {});

  [[nodiscard]] const RobotAbility& ability() const noexcept { return ability_; }
  [[nodiscard]] std::span<const TerrainFeature> features() const noexcept { return features_; }

  // The cell of side cell_m centred on (x, y). O((relief + obstacles) * 41) surface lookups.
  [[nodiscard]] CellTruth cell(double x_m, double y_m, double cell_m) const noexcept;
  // nx * ny cells of side cell_m, row-major (x fastest), cell (i, j) centred at
  // corner + (i + 0.5, j + 0.5) * cell_m. out.size() must be nx * ny, else invalid_argument.
  Status grid(Vec2 corner_m, double cell_m, std::size_t nx, std::size_t ny,
              std::span<CellTruth> out) const noexcept;

  // From p to the nearest point of a feature (0 inside a gap): for "the distance ahead at
  // which a step was first reported".
  [[nodiscard]] double distance_m(const TerrainFeature& f, Vec2 p_m) const noexcept;

 private:
  const World* world_;
  RobotAbility ability_;
  std::vector<TerrainFeature> features_;
  std::vector<std::uint8_t> relief_gap_;  // per relief: 1 a gap, 2 deep but narrow (rough), 0 else
};

}  // namespace footing::sim::world
