// The terrain map: shape and material of the ground around the robot, in the odometry
// frame, for a legged robot's gait selector (issue 14; papers 000 and 003).
//
// A square window of cells x cells (cell_m each) follows the robot. Storage is toroidal:
// cell (cx, cy) = floor(x / cell_m), floor(y / cell_m) lives at (cx mod n, cy mod n), so
// moving the window shifts its origin and clears only the rows and columns that enter it;
// nothing is copied. Layers, one array each (grid_map style):
//   elevation + variance   per-cell 1D Kalman fusion of laser points (height_noise.hpp),
//                          Mahalanobis-gated; the variance grows with distance walked
//   observations, stamp    how many points were fused, when the last one was taken
//   class evidence         Dirichlet counts for grass/sand/concrete/metal from labelled
//                          points or segments, weighted by confidence, fading with a
//                          half-life (unknown adds nothing: it is no evidence)
//   slope, roughness, step from a local plane fit and a max-min in a small circle
//   negotiability          unknown/free/rough/obstacle/gap from those and RobotAbility
//   terrain                the CRF's label over the window (after spatial_step); paper
//                          003's recomputed class probabilities are computed on read
// See docs/terrain-map.md for every rule and its reason.
//
// Capacity is fixed at construction (the only allocation); every other call allocates
// nothing and throws nothing. Deterministic: the same calls give bit-identical layers
// (fingerprint()). Not thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/clock.hpp"
#include "footing/core/negotiability.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/mapping/height_noise.hpp"
#include "footing/mapping/potts_crf.hpp"
#include "footing/mapping/robot_ability.hpp"

namespace footing::mapping {

struct TerrainMapConfig {
  // 4 cm: a quarter of the smallest gap the map must report (15 cm) and about a foot's
  // width, so a kerb edge is sharp to one cell; the laser's points are 1..4 cm apart along a
  // scan line at 0.4..2.5 m. 200 x 200 cells = an 8 m window, the robot in its middle: it
  // holds the laser's 2.5 m look-ahead with room to walk 1.5 m back out of it.
  float cell_m = 0.04F;
  int cells = 200;  // per side, >= 16

  LaserNoiseModel noise;
  float gate_mahalanobis = 2.5F;           // elevation_mapping's threshold
  float rejected_noise_m2 = 0.0004F;       // (2 cm)^2 added to a cell per rejected point
  float motion_variance_m2_per_m = 1e-4F;  // (1 cm)^2 per metre walked: legged odometry's vertical drift
  float min_variance_m2 = 1e-6F;           // (1 mm)^2 floor: the fusion never becomes certain
  float max_sigma_m = 0.03F;               // more uncertain cells count as unknown

  // Class evidence (Dirichlet counts).
  float evidence_half_life_s = 10.0F;
  float evidence_prior = 0.5F;  // per class, added when a probability is read
  float min_evidence = 0.5F;    // a cell with less (after fading) is not a CRF node

  // Shape features.
  // Half-width of the square neighbourhood of the local plane (slope, roughness) and of
  // the step (max - min height): 0.10 m = 5 x 5 cells at 4 cm, a foot's landing area with
  // a cell of margin. A square, not a circle, so the sums are separable.
  float shape_radius_m = 0.10F;
  int min_plane_cells = 6;

  RobotAbility ability;
  CrfParams crf;
};

// What one scan gives the map. Points are in the robot frame of odom_from_robot (a
// footing::PointCloud from geometry::scan_to_points); labels and confidences are optional
// (empty spans) or one per point.
struct ScanInput {
  const PointCloud* cloud = nullptr;
  Eigen::Isometry3f odom_from_robot = Eigen::Isometry3f::Identity();
  Eigen::Vector3f sensor_origin_robot_m = Eigen::Vector3f::Zero();  // the beams start here
  Eigen::Vector3f tilt_axis_robot = Eigen::Vector3f::UnitY();
  Eigen::Vector3f tilt_pivot_robot_m = Eigen::Vector3f::Zero();
  // The pose's uncertainty (e.g. from geometry::PoseSource::pose_covariance, reduced).
  PoseHeightCovariance pose_covariance;
  const TerrainClass* labels = nullptr;  // null or cloud->size() entries
  const float* confidence = nullptr;     // null or cloud->size() entries, 0..1
};

// What the map did with the points it was given (cumulative; every case counted).
struct TerrainMapCounts {
  std::uint64_t points = 0;
  std::uint64_t initialised = 0;     // first point of an empty cell
  std::uint64_t fused = 0;           // inside the gate: Kalman update
  std::uint64_t replaced_above = 0;  // far above a cell already hit in the same scan: top surface wins
  std::uint64_t ignored_below = 0;   // far below a cell already hit in the same scan: under the top
  std::uint64_t rejected_above = 0;  // far above an older estimate: outlier, cell variance inflated
  std::uint64_t rejected_below = 0;  // far below an older estimate: outlier, cell variance inflated
  std::uint64_t out_of_window = 0;
  std::uint64_t invalid = 0;         // non-finite coordinates
  std::uint64_t class_evidence = 0;  // labelled observations added
  std::uint64_t invalid_label = 0;   // a point's label outside TerrainClass: its height is kept
  std::uint64_t window_moves = 0;
};

// One cell's layers, read at a time.
struct CellView {
  bool in_window = false;
  bool observed = false;  // at least one fused point
  float elevation_m = 0.0F;
  float variance_m2 = 0.0F;  // including the growth since the last update
  std::uint32_t observations = 0;
  Nanoseconds stamp_ns = 0;
  std::array<float, 4> evidence{};                            // faded to now, grass/sand/concrete/metal
  float slope_rad = 0.0F, roughness_m = 0.0F, step_m = 0.0F;  // NaN when not computable
  float score = 0.0F;  // min of the three 1 - x / x_crit, clamped to [0, 1]; 0 when unknown
  Negotiability negotiability = Negotiability::unknown;
  TerrainClass terrain = TerrainClass::unknown;  // the CRF's label
  std::array<float, 4> probability{};            // recomputed after the CRF (zeros if unlabelled)
};

class TerrainMap {
 public:
  // Allocates every layer. Not real-time.
  explicit TerrainMap(const TerrainMapConfig& config = {});

  // Centres the window on the robot (odometry frame) and adds the variance for the
  // distance walked since the last call. O(cells x rows entering). The first call places
  // the window.
  void move_to(const Eigen::Vector3f& robot_position_m) noexcept;

  // Fuses one scan's points (and their labels, if given). O(points).
  void add_scan(const ScanInput& scan) noexcept;

  // Adds class evidence at a position (e.g. a segment's label over its cells): counts +=
  // weight * p. p over grass/sand/concrete/metal; weight 0..1 (a confidence).
  void add_class_evidence(float x_m, float y_m, const std::array<float, 4>& p, float weight,
                          Nanoseconds stamp_ns) noexcept;

  // Recomputes slope, roughness, step and negotiability over the window. O(cells).
  void update_geometry() noexcept;

  // The spatial step: builds the CRF from the faded class evidence of every cell, solves
  // it with config.crf (or the given params) and writes the labels; a cell's recomputed
  // probabilities are computed when it is read (at()). Returns the solver's sweeps.
  // O(cells x sweeps).
  int spatial_step(Nanoseconds now_ns) noexcept;
  int spatial_step(Nanoseconds now_ns, const CrfParams& params) noexcept;
  // The CRF energy of the last spatial step's labels (0 before the first). O(cells).
  [[nodiscard]] double spatial_energy() const noexcept;

  [[nodiscard]] CellView at(float x_m, float y_m, Nanoseconds now_ns) const noexcept;
  [[nodiscard]] Negotiability negotiability_at(float x_m, float y_m) const noexcept;

  [[nodiscard]] const TerrainMapConfig& config() const noexcept { return config_; }
  [[nodiscard]] const TerrainMapCounts& counts() const noexcept { return counts_; }
  [[nodiscard]] const PottsCrf& crf() const noexcept { return crf_; }
  // The window's lowest cell coordinates (cells cover [origin, origin + cells)).
  [[nodiscard]] std::array<std::int32_t, 2> origin_cell() const noexcept { return {ox_, oy_}; }
  [[nodiscard]] bool placed() const noexcept { return placed_; }
  // Bytes held by the map, its layers and its scratch (fixed after construction).
  [[nodiscard]] std::size_t memory_bytes() const noexcept;
  // FNV-1a over every layer and the window origin: equal fingerprints <=> equal maps.
  [[nodiscard]] std::uint64_t fingerprint() const noexcept;

  void clear() noexcept;

 private:
  [[nodiscard]] std::int32_t cell_of(float v_m) const noexcept;
  [[nodiscard]] bool in_window(std::int32_t cx, std::int32_t cy) const noexcept;
  [[nodiscard]] std::size_t index(std::int32_t cx, std::int32_t cy) const noexcept;
  // Storage index of window cell (wx, wy), 0 <= w < n: the window's origin sits at
  // storage (bx_, by_), the rest wraps around.
  [[nodiscard]] std::size_t window_index(int wx, int wy) const noexcept {
    int sx = bx_ + wx, sy = by_ + wy;
    if (sx >= n_) sx -= n_;
    if (sy >= n_) sy -= n_;
    return static_cast<std::size_t>(sy) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(sx);
  }
  void clear_cell(std::size_t i) noexcept;
  void set_origin(std::int32_t ox, std::int32_t oy) noexcept;
  [[nodiscard]] float effective_variance(std::size_t i) const noexcept;
  [[nodiscard]] bool known(std::size_t i) const noexcept;  // observed and certain enough
  [[nodiscard]] float fade(Nanoseconds from_ns, Nanoseconds to_ns) const noexcept;
  void add_evidence(std::size_t i, const float* p, float weight, Nanoseconds stamp_ns) noexcept;
  // True when the point was taken into the cell (its label may then add evidence).
  bool fuse_point(std::size_t i, float z_m, float var_m2, Nanoseconds stamp_ns) noexcept;
  void derive_shape() noexcept;
  void classify_cells() noexcept;
  void check_gaps() noexcept;

  TerrainMapConfig config_;
  int n_;
  std::int32_t ox_ = 0, oy_ = 0;
  int bx_ = 0, by_ = 0;  // ox_, oy_ mod n_
  bool placed_ = false;
  Eigen::Vector3f last_position_m_ = Eigen::Vector3f::Zero();
  double motion_m2_ = 0.0;  // variance added so far for distance walked
  std::uint32_t scan_ = 0;  // scans fused so far; a cell remembers the last that hit it
  TerrainMapCounts counts_;

  // Layers, storage order (index(cx, cy)).
  std::vector<float> elevation_m_, variance_m2_;
  std::vector<double> motion_ref_m2_;  // motion_m2_ when the cell's variance was set
  std::vector<std::uint32_t> observations_, scan_id_;
  std::vector<Nanoseconds> stamp_ns_, evidence_stamp_ns_;
  std::vector<float> evidence_;  // 4 per cell
  std::vector<float> slope_rad_, roughness_m_, step_m_, score_;
  std::vector<Negotiability> negotiability_;
  std::vector<TerrainClass> terrain_;

  // Scratch for update_geometry: heights in window order with a border of pad_ cells of
  // NaN, and a ring of 2 pad_ + 1 rows of horizontal sums (kShapeSums per cell).
  static constexpr std::size_t kShapeSums = 8;
  static constexpr int kMaxShapeRadius = 8;  // cells: shape_radius_m is clamped to it
  int pad_;
  std::vector<float> window_h_, hz_, mask_;
  std::vector<float> shape_rows_;
  std::vector<float> shape_acc_;         // 12 vertical sums of one output row
  std::vector<std::uint8_t> hole_edge_;  // window order: a hole may start here
  PottsCrf crf_;
  std::int32_t step_ox_ = 0, step_oy_ = 0;  // the window origin of the last spatial step
  CrfParams step_params_;
  bool stepped_ = false;
};

}  // namespace footing::mapping
