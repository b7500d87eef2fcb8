// What the gait selector needs from the terrain map about shape, read around the robot's
// pose: per zone (three distance bands ahead of the front hips x left/right, the same
// ZoneLayout as TerrainGrid::zones) the largest step up and down, the slope, the worst
// negotiability and the terrain class; and the distance ahead to the nearest obstacle or
// gap. Plain structs; reading allocates nothing and does not change the map.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/negotiability.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/mapping/terrain_grid.hpp"
#include "footing/mapping/terrain_map.hpp"

namespace footing::mapping {

struct MapReadoutConfig {
  // A zone is rough/obstacle/gap when at least this many of its cells are (one noisy cell
  // does not stop the robot); the same count confirms a hazard ahead.
  int min_hazard_cells = 2;
  // A zone without a hazard is free only when this share of its cells is known; else
  // unknown (never free).
  float min_known_fraction = 0.7F;
};

struct ShapeZone {
  Negotiability negotiability = Negotiability::unknown;
  TerrainClass terrain = TerrainClass::unknown;  // majority of the CRF's labels
  float terrain_confidence = 0.0F;               // agreement x mean recomputed probability
  float step_up_m = 0.0F;                        // highest known cell above the reference (>= 0)
  float step_down_m = 0.0F;                      // lowest known cell below the reference (>= 0)
  float slope_rad = 0.0F;                        // of a plane fitted to the zone's known cells
  std::uint32_t cells = 0;                       // cells sampled
  std::uint32_t known_cells = 0;
};

struct ShapeZones {
  std::array<std::array<ShapeZone, 2>, 3> zone{};  // [band][side], side 0 = left
  // Steps are measured from the mean height of the known cells between the robot origin
  // and the front hips (the ground the robot stands on), or from the robot origin's z
  // (on the ground by convention) when none is known.
  float reference_m = 0.0F;
  bool reference_from_map = false;
};

struct HazardAhead {
  bool found = false;
  float distance_m = 0.0F;                      // ahead of the front hips
  Negotiability kind = Negotiability::unknown;  // obstacle or gap when found
};

[[nodiscard]] ShapeZones shape_zones(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot,
                                     const ZoneLayout& layout, const MapReadoutConfig& config,
                                     Nanoseconds now_ns) noexcept;

// Marches slices of layout.change_step_m along the robot's x axis from the front hips to
// layout.change_lookahead_m, over the walking strip |y| <= layout.half_width_m; the first
// slice with min_hazard_cells gap or obstacle cells is reported (gap wins a tie).
[[nodiscard]] HazardAhead nearest_hazard(const TerrainMap& map, const Eigen::Isometry3f& odom_from_robot,
                                         const ZoneLayout& layout, const MapReadoutConfig& config) noexcept;

}  // namespace footing::mapping
