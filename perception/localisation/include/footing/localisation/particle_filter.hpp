// Monte-Carlo localisation on a saved map (issue 19; seed 003, chapter 6.5): particles
// (x, y, yaw) in the saved map's frame, moved by odometry increments with the
// omnidirectional odometry motion model's noise, weighted by paper 003's
//   w = kappa w_terrain + (1 - kappa) w_height                                 (6.8-6.10)
// from a local observation (cells of the current run in the robot frame: terrain-class
// probabilities and heights), and resampled (low-variance / systematic) when the effective
// sample size falls below a share of the particles. docs/localisation.md has every rule
// and where it differs from the paper.
//
// Capacities (particles, observation cells) are fixed at construction, which also
// precomputes the map's lookup tables (class probabilities, occupancy); predict, update,
// resample, the resets and report allocate nothing and throw nothing. Deterministic: the
// same seed and calls give bit-identical particles. Not thread-safe.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Geometry>
#include <boost/random/mersenne_twister.hpp>

#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/localisation/saved_map.hpp"

namespace footing::localisation {

struct Pose2 {
  float x_m = 0.0F, y_m = 0.0F, yaw_rad = 0.0F;
};

// The yaw of a pose's rotated x axis: its heading on the ground plane (a legged robot's
// body roll and pitch do not leak into it).
[[nodiscard]] inline float yaw_of(const Eigen::Isometry3f& pose) noexcept {
  const Eigen::Vector3f ax = pose.linear().col(0);
  return std::atan2(ax.y(), ax.x());
}

// A pose on the ground plane: its x, y and yaw_of.
[[nodiscard]] inline Pose2 pose2_of(const Eigen::Isometry3f& pose) noexcept {
  return {pose.translation().x(), pose.translation().y(), yaw_of(pose)};
}

// The motion between two poses in the first pose's robot frame, on the ground plane.
struct OdometryIncrement {
  float dx_m = 0.0F, dy_m = 0.0F, dyaw_rad = 0.0F;
  // From two world_from_robot poses of a geometry::PoseSource (the odometry): the relative
  // transform from^-1 * to, its translation's x and y and its rotation about z (yaw of the
  // rotated x axis: roll and pitch of a legged robot's body do not leak into yaw).
  [[nodiscard]] static OdometryIncrement between(const Eigen::Isometry3f& from,
                                                 const Eigen::Isometry3f& to) noexcept;
};

// The omnidirectional odometry motion model (as ROS amcl's "omni" model; a legged robot
// steps sideways as well as forward): each particle moves by the increment plus Gaussian
// noise, independent per component, with standard deviations proportional to the motion
//   sigma(dx) = sigma(dy) = trans_per_m |d| + trans_per_rad |dyaw|     (|d| = |(dx, dy)|)
//   sigma(dyaw)           = rot_per_rad |dyaw| + rot_per_m |d|
// applied in the particle's own frame. No motion, no noise. The defaults (10 % of the
// distance, 10 % of the turn plus 0.05 rad per metre) are a legged robot's slip on grass
// and sand; PoseSource::pose_covariance is an absolute uncertainty, not a per-step one,
// and is not used (docs/localisation.md).
struct OdometryNoise {
  float trans_per_m = 0.10F;    // m per m
  float trans_per_rad = 0.02F;  // m per rad
  float rot_per_rad = 0.10F;    // rad per rad
  float rot_per_m = 0.05F;      // rad per m
};

// One cell of the local observation, in the robot frame.
struct ObservedCell {
  float x_m = 0.0F, y_m = 0.0F;
  // Height above the ground the robot stands on (the robot frame's z with the robot origin
  // on the ground); NaN: no height.
  float height_m = std::numeric_limits<float>::quiet_NaN();
  // grass/sand/concrete/metal (normalised on intake); all zeros: not labelled. A one-hot
  // vector is paper 003's label y_j.
  std::array<float, 4> probability{};
};

struct ParticleFilterConfig {
  std::size_t particles = 2000;              // 003's count
  std::size_t max_observation_cells = 2048;  // per update
  float kappa = 0.5F;                        // 003's: w = kappa w_terrain + (1 - kappa) w_height
  // tau of (6.9): a cell is occupied when its height above the ground exceeds it. 0.15 m:
  // the smallest obstacle the gait selector must report (docs/terrain-map.md).
  float occupied_height_m = 0.15F;
  // The saved map's ground under a cell is the lowest observed elevation in a square of
  // this side around it (a wall or box is narrower than it; on a slope of s the ground is
  // s x side / 2 low, so keep tau above that).
  float ground_window_m = 1.0F;
  // Map cells whose elevation variance exceeds this are treated as unobserved (the
  // terrain map's own limit: sigma 3 cm).
  float max_variance_m2 = 0.03F * 0.03F;
  // Resample when the effective sample size falls below this share of the particles.
  float resample_ess_fraction = 0.5F;
  // Each update multiplies a particle's weight by w^weight_exponent. 1: 003's weight as it
  // is. w is a mean over the observed cells, so one update moves weights by little (at
  // most ~10x); an exponent k treats the observation as k independent looks at the mean,
  // which sharpens the filter where the map is uniform along the route (docs/localisation.md,
  // "The route protocol", for the sweep that measured it). 0.01..1000.
  float weight_exponent = 1.0F;
  OdometryNoise noise;
  std::uint32_t seed = 1;
};

// The weight of one pose for one observation, as update() computes it.
struct WeightTerms {
  float terrain = 0.0F;  // w_terrain (6.8): mean over labelled cells of sum_c q_j(c) p_map(c)
  float height = 0.0F;   // w_height (6.10): share of occupied cells whose map cell is occupied
  // kappa w_terrain + (1 - kappa) w_height; a term without cells is left out and the
  // other's factor renormalised (w_terrain alone when nothing occupied was seen, for kappa
  // > 0); -1 when no term with a non-zero factor has cells (the observation says nothing).
  float weight = 0.0F;
  std::uint32_t terrain_cells = 0, occupied_cells = 0;
};

// How sure the filter is.
struct LocalisationReport {
  Pose2 mean;                                                // weighted mean (yaw: circular mean)
  float std_x_m = 0.0F, std_y_m = 0.0F, std_yaw_rad = 0.0F;  // weighted spread about it
  float ess = 0.0F;           // effective sample size 1 / sum w_i^2 (normalised weights)
  float ess_fraction = 0.0F;  // ess / particles, 0..1
  float max_weight = 0.0F;    // the largest normalised weight
};

struct ParticleFilterCounts {
  std::uint64_t predicts = 0;
  std::uint64_t updates = 0;         // observations weighed in
  std::uint64_t no_information = 0;  // observations without a labelled or occupied cell: weights kept
  std::uint64_t degenerate = 0;      // every weight became 0: weights reset to uniform
  std::uint64_t resamples = 0;
  std::uint64_t too_large = 0;      // observations refused: more cells than max_observation_cells
  std::uint64_t invalid_cells = 0;  // cells with non-finite coordinates, skipped
};

class ParticleFilter {
 public:
  // Checks the map and the configuration (invalid_argument naming the field), allocates
  // the particles and the observation buffers and precomputes the map's lookup tables.
  // Particles start at the map's centre with uniform weights (call a reset). Not real-time.
  [[nodiscard]] static Detailed<ParticleFilter> create(const SavedMap& map,
                                                       const ParticleFilterConfig& config = {});

  // Particles drawn around a pose (global localisation from a rough guess) or uniformly
  // over a rectangle of the map frame with any yaw; weights uniform.
  void reset_gaussian(const Pose2& mean, float sigma_xy_m, float sigma_yaw_rad) noexcept;
  void reset_uniform(float x0_m, float y0_m, float x1_m, float y1_m) noexcept;

  void predict(const OdometryIncrement& u) noexcept;
  // Weighs the observation in (weights *= w, normalised) and resamples when the effective
  // sample size falls below the threshold. capacity_exceeded (counted, nothing changed)
  // when it has more cells than max_observation_cells.
  Status update(std::span<const ObservedCell> cells) noexcept;
  // Low-variance (systematic) resampling: one random offset, N evenly spaced pointers
  // into the cumulative weights; weights uniform after.
  void resample() noexcept;

  [[nodiscard]] LocalisationReport report() const noexcept;
  // The weight update() would give a particle at `pose` (a diagnostic; changes nothing).
  [[nodiscard]] WeightTerms weight_at(const Pose2& pose, std::span<const ObservedCell> cells) const noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return x_m_.size(); }
  [[nodiscard]] std::span<const float> x_m() const noexcept { return x_m_; }
  [[nodiscard]] std::span<const float> y_m() const noexcept { return y_m_; }
  [[nodiscard]] std::span<const float> yaw_rad() const noexcept { return yaw_rad_; }
  [[nodiscard]] std::span<const float> weights() const noexcept { return weight_; }
  [[nodiscard]] const ParticleFilterCounts& counts() const noexcept { return counts_; }
  [[nodiscard]] const ParticleFilterConfig& config() const noexcept { return config_; }
  // The map's occupancy as the filter sees it: 1 occupied, 0 free, 0.5 unknown.
  [[nodiscard]] float map_occupancy(std::size_t cell) const noexcept { return occupancy_[table_index(cell)]; }

 private:
  ParticleFilter() = default;
  void build_tables(const SavedMap& map);
  [[nodiscard]] float gaussian() noexcept;
  [[nodiscard]] float uniform01() noexcept;
  // Copies the observation into the scaled structure-of-arrays buffers.
  void intake(std::span<const ObservedCell> cells) noexcept;

  ParticleFilterConfig config_;
  // Map geometry, in cells: a map-frame point p is at cell (p - origin) * inv_cell.
  float origin_x_m_ = 0.0F, origin_y_m_ = 0.0F, inv_cell_ = 1.0F;
  float width_f_ = 0.0F, height_f_ = 0.0F;
  std::uint32_t width_ = 0, padded_width_ = 2;
  // The table index of map cell i (the tables have a border of one cell all round).
  [[nodiscard]] std::size_t table_index(std::size_t i) const noexcept {
    return (i / width_ + 1) * padded_width_ + i % width_ + 1;
  }
  // Per cell of the map plus a border of one cell all round (table_index), where points off
  // the map are looked up: no information.
  std::vector<float> probability_;  // 4 per cell; unlabelled and border cells 0.25 each
  std::vector<float> occupancy_;    // 1 occupied, 0 free, 0.5 unknown (and border)

  std::vector<float> x_m_, y_m_, yaw_rad_, weight_;
  std::vector<float> next_x_m_, next_y_m_, next_yaw_rad_;  // resampling's second buffer

  // The observation being weighed: cell coordinates scaled to map cells.
  std::vector<float> tx_, ty_, tq_;  // labelled cells; tq_ 4 per cell
  std::vector<float> hx_, hy_;       // occupied cells
  std::size_t n_terrain_ = 0, n_occupied_ = 0;
  std::vector<std::int32_t> cell_;  // scratch: the map cell of each observed cell for one particle

  boost::random::mt19937 rng_;
  ParticleFilterCounts counts_;
};

}  // namespace footing::localisation
