// Scores the on-board terrain map against the scene's ground truth during a run
// (issue 14; docs/bench.md, "The terrain map's scores"): terrain per observed cell in
// four layers as paper 003's Table 6.1, negotiability TPR/FPR as paper 000, elevation RMSE,
// step heights and the distance ahead at which each step and gap was first reported,
// false obstacles on free ground, and the gait selector's decisions against the features.
// Bench code: allocates as it goes (the truth cache, the mosaic), not real-time.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "footing/bench/hil/map_metrics.hpp"
#include "footing/core/clock.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/locomotion_if/gait_selector.hpp"
#include "footing/mapping/potts_crf.hpp"
#include "footing/mapping/terrain_grid.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "footing/sim/world/truth.hpp"

namespace footing::bench::hil {

namespace world = sim::world;

inline constexpr double kReachedM = 0.05;      // the hips this close to a feature: it is reached
inline constexpr double kGaitWindowM = 1.0;    // a stop or high-step must come within this before
inline constexpr double kFlatClearM = 1.5;     // no feature this close to the hips: flat ground
inline constexpr double kNearFeatureM = 0.08;  // map cells this close to a feature report it
inline constexpr double kStepProbeM = 0.12;    // heights compared this far either side of an edge
inline constexpr float kStripCellM = 0.04F;    // the flat-ground test samples the strip this finely

// The cell-wise input (paper 003's "cell-wise": the current observation alone): per map
// cell, the labels of the newest scan that labelled it, one count per point. Keyed by the
// map's cell coordinates (floor(x / cell_m), floor(y / cell_m)).
class CellwiseLayer {
 public:
  explicit CellwiseLayer(float cell_m) : cell_m_(cell_m) {}
  // One scan's labelled points (robot frame) at the pose they are expressed in.
  void add_scan(const PointCloud& points, std::span<const TerrainClass> labels,
                const Eigen::Isometry3f& odom_from_robot);
  // The newest labelling scan's counts (grass, sand, concrete, metal), or null.
  [[nodiscard]] const std::array<float, 4>* counts(std::int32_t cx, std::int32_t cy) const;

 private:
  struct Cell {
    std::uint32_t scan = 0;
    std::array<float, 4> counts{};
  };
  float cell_m_;
  std::uint32_t scan_ = 0;
  std::unordered_map<std::uint64_t, Cell> cells_;
};

class MapScorer {
 public:
  // truth must outlive the scorer; layout: where the front hips are and the walking strip.
  MapScorer(const world::GroundTruth& truth, const mapping::ZoneLayout& layout, int window_cells);

  // Every observed cell of the map's window at now_ns: the four terrain layers, the
  // negotiability, the elevation, false obstacles; updates the mosaic.
  void score_cells(const mapping::TerrainMap& map, const CellwiseLayer& cellwise, Nanoseconds now_ns);
  // The features near the walking strip: first reports, step heights, reached.
  void check_features(const mapping::TerrainMap& map, const Eigen::Isometry3d& world_from_robot, double t_s);
  // One gait decision with the robot's pose at its time.
  void gait_decision(const loco::GaitDecision& d, const Eigen::Isometry3d& world_from_robot);

  [[nodiscard]] const MapMetrics& metrics() const noexcept { return m_; }
  // The mosaic's cells in cell order (y, then x).
  [[nodiscard]] std::vector<MapMosaicCell> mosaic() const;

 private:
  using TruthCache = std::unordered_map<std::uint64_t, world::CellTruth>;
  // The truth of cell (cx, cy) of side cell_m, cached (one cache per cell size).
  const world::CellTruth& truth_at(TruthCache& cache, std::int32_t cx, std::int32_t cy, float cell_m);
  [[nodiscard]] Eigen::Vector2d hips(const Eigen::Isometry3d& world_from_robot) const;

  const world::GroundTruth& truth_;
  mapping::ZoneLayout layout_;
  mapping::PottsCrf spatial_;
  MapMetrics m_;
  TruthCache truth_cache_;  // at the map's cell size
  TruthCache strip_cache_;  // at kStripCellM, for the flat-ground test
  std::unordered_map<std::uint64_t, MapMosaicCell> mosaic_;
};

}  // namespace footing::bench::hil
