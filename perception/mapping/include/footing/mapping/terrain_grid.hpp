// A terrain map: the latest label seen in each 2D cell of the ground, in the odometry
// frame (x, y in metres; z ignored). A walking robot's laser sees the ground 0.4..2.5 m
// ahead; by the time the feet get there the points are seconds old, so labels are kept
// in a map that the robot walks through (cf. paper 003's spatio-temporal terrain map),
// and the zones the gait selector gets are read out of it around the robot's pose.
//
// The map is toroidal: cells are addressed by their integer coordinates modulo the grid
// size, and each cell remembers which coordinates it holds, so the window follows the
// robot forever without copying. Capacity is fixed at construction; every call after it
// allocates nothing and throws nothing. Not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/terrain_class.hpp"

namespace footing::mapping {

struct TerrainGridConfig {
  float cell_m = 0.05F;
  int cells = 256;                    // per side: a 12.8 m window at 5 cm
  Nanoseconds max_age_ns = 10 * kNsPerS;  // older labels are ignored
};

// Where the gait selector's zones are, in the robot frame (x forward from the robot's
// origin, y left): three distance bands ahead of the front hips, left and right.
struct ZoneLayout {
  float hip_x_m = 0.15F;                          // front hips ahead of the robot origin
  std::array<float, 4> band_edges_m = {0.0F, 0.3F, 0.6F, 1.0F};  // ahead of the hips
  float half_width_m = 0.25F;                     // each side's lateral extent
  float change_lookahead_m = 4.0F;                // how far to look for the next change
  float change_step_m = 0.05F;
  int change_confirm_cells = 3;                   // a change must hold this many steps
};

struct ZoneEstimate {
  TerrainClass terrain = TerrainClass::unknown;
  float confidence = 0.0F;   // 0..1: share of the zone's fresh cells that agree x their mean confidence
  std::uint32_t cells = 0;   // fresh labelled cells in the zone
};

struct ZoneEstimates {
  std::array<std::array<ZoneEstimate, 2>, 3> zone{};  // [band][side], side 0 = left
};

struct ChangeEstimate {
  bool found = false;
  float distance_m = 0.0F;   // ahead of the front hips
  TerrainClass current = TerrainClass::unknown;
  TerrainClass next = TerrainClass::unknown;
  float current_confidence = 0.0F;
  float next_confidence = 0.0F;
};

class TerrainGrid {
 public:
  explicit TerrainGrid(const TerrainGridConfig& config = {});

  // Writes a label at an odometry-frame position. Unknown labels do not overwrite.
  void write(float x_m, float y_m, TerrainClass terrain, float confidence, Nanoseconds stamp_ns) noexcept;
  // The label at a position, unknown if none is fresh at now_ns.
  [[nodiscard]] TerrainClass read(float x_m, float y_m, Nanoseconds now_ns, float* confidence = nullptr) const noexcept;

  // Zones around the robot (odom_from_robot: the robot's pose now).
  [[nodiscard]] ZoneEstimates zones(const Eigen::Isometry3f& odom_from_robot, const ZoneLayout& layout,
                                    Nanoseconds now_ns) const noexcept;
  // The next terrain change straight ahead along the robot's x axis.
  [[nodiscard]] ChangeEstimate next_change(const Eigen::Isometry3f& odom_from_robot, const ZoneLayout& layout,
                                           Nanoseconds now_ns) const noexcept;

  void clear() noexcept;
  [[nodiscard]] std::uint64_t writes() const noexcept { return writes_; }
  [[nodiscard]] const TerrainGridConfig& config() const noexcept { return config_; }

 private:
  struct Cell {
    std::int32_t cx = INT32_MIN, cy = INT32_MIN;
    Nanoseconds stamp_ns = 0;
    float confidence = 0.0F;
    TerrainClass terrain = TerrainClass::unknown;
  };
  [[nodiscard]] const Cell* find(std::int32_t cx, std::int32_t cy, Nanoseconds now_ns) const noexcept;
  [[nodiscard]] std::size_t index(std::int32_t cx, std::int32_t cy) const noexcept;
  // Majority over the cells of a robot-frame rectangle.
  [[nodiscard]] ZoneEstimate vote(const Eigen::Isometry3f& odom_from_robot, float x0, float x1, float y0, float y1,
                                  Nanoseconds now_ns) const noexcept;

  TerrainGridConfig config_;
  std::vector<Cell> cells_;
  std::uint64_t writes_ = 0;
};

}  // namespace footing::mapping
