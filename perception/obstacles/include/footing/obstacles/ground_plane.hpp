// The ground of one tilt sweep (issue 15; papers 001 and 003): a plane fitted to the
// sweep's points by RANSAC, seeded from the previous sweep's plane (temporal coherence),
// optionally refined into local planes on a grid of patches for uneven ground.
//
// Per point the result is ground (|height above the plane| <= inlier_band_m) or obstacle
// (an obstacle candidate: above the band, or below it: a hole or a drop), with its signed
// height above the ground in metres. Ground points are what the terrain classifier and the
// map see as ground; obstacle points are what the soft/hard classifier looks at.
//
// One sweep:
//   1. Seed (temporal coherence): when the previous sweep gave a plane, every point is
//      tested against it, the plane is refitted by least squares on those inliers and the
//      points are tested again. If the refitted plane explains at least
//      max(min_inlier_fraction, seed_relative_fraction x the previous sweep's fraction) of
//      the points it is kept and step 2 is skipped (GroundCounters::seeded).
//   2. RANSAC: hypotheses from three points drawn from a fixed, evenly spread subset of the
//      sweep (hypothesis_points), scored on that subset, a hypothesis whose normal is more
//      than max_tilt_rad from the robot's up (z) being discarded (a wall is not ground). It
//      stops after max_iterations or once the best hypothesis's inlier fraction w makes
//      another unlikely to be better: k >= log(1 - confidence) / log(1 - w^3). The best is
//      then refined by least squares on its inliers over the whole sweep (refinements
//      times).
//   3. Refusal: when no plane explains min_inlier_fraction of the points (the robot faces a
//      wall, the sweep is mostly obstacles) or the sweep has fewer than min_points points,
//      estimate() returns Error::out_of_range, every label is unknown, the counter says
//      why and the previous plane stays the seed of the next sweep.
//   4. Local planes (optional, LocalPlaneConfig): the points of each patch of a grid over
//      the robot's x-y plane that lie within capture_band_m of the global plane are fitted
//      by least squares; a patch with min_points such points whose plane tilts at most
//      max_tilt_vs_global_rad from the global one takes its own plane, and its points are
//      labelled against it. Other patches keep the global plane.
//
// Random numbers: one SplitMix64 generator seeded from GroundConfig::seed at construction
// and by reset(): the same sweeps in the same order give the same planes.
//
// Real-time contract: the constructor allocates every buffer (max_points, the patch grid);
// estimate() allocates nothing, throws nothing and is O(points x (2 + 2 x refinements)) plus
// O(hypothesis_points x iterations). Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "footing/core/counters.hpp"
#include "footing/core/error.hpp"
#include "footing/core/point_cloud.hpp"

namespace footing::obstacles {

// The plane n . p + offset_m = 0 in the robot frame; n is a unit vector with n.z > 0, so
// height_m(p) is the signed height of p above the plane (metres, positive upwards).
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float offset_m = 0.0F;

  [[nodiscard]] float height_m(float x_m, float y_m, float z_m) const noexcept {
    return normal.x() * x_m + normal.y() * y_m + normal.z() * z_m + offset_m;
  }
  // Angle between the normal and the robot's up axis (radians, 0..pi/2).
  [[nodiscard]] float tilt_rad() const noexcept;
};

enum class GroundLabel : std::uint8_t {
  unknown = 0,   // no plane this sweep (refused) or the point was not looked at
  ground = 1,    // within the inlier band of its plane
  obstacle = 2,  // outside it: an obstacle candidate (above) or a hole/drop (below)
};

struct LocalPlaneConfig {
  bool enabled = false;
  float patch_m = 1.0F;               // side of a square patch
  float x_min_m = -1.0F, x_max_m = 9.0F;  // the grid's extent in the robot frame
  float y_min_m = -5.0F, y_max_m = 5.0F;
  float capture_band_m = 0.15F;       // points this close to the global plane may shape a patch
  std::size_t min_points = 30;        // fewer capture points: the patch keeps the global plane
  float max_tilt_vs_global_rad = 0.2F;
};

struct GroundConfig {
  std::size_t max_points = 32768;   // the largest sweep (capacity_exceeded beyond)
  float inlier_band_m = 0.04F;      // |height| <= band: ground
  float min_inlier_fraction = 0.3F; // a plane must explain this fraction of the points
  float seed_relative_fraction = 0.8F;  // the seed must keep this fraction of the previous one's
  float max_tilt_rad = 0.35F;       // ~20 deg: steeper planes are not ground
  std::uint32_t max_iterations = 100;
  std::size_t hypothesis_points = 1024;  // RANSAC scores hypotheses on this many points
  float confidence = 0.999F;        // early stop of RANSAC
  std::uint32_t refinements = 2;    // least-squares refits after RANSAC (>= 1)
  std::size_t min_points = 50;      // smaller sweeps are refused
  std::uint64_t seed = 0x5EEDU;
  LocalPlaneConfig local{};
};

struct GroundFit {
  Plane plane;                   // the global plane
  std::size_t points = 0;
  std::size_t inliers = 0;       // points labelled ground (after local planes)
  float inlier_fraction = 0.0F;  // inliers / points
  bool from_seed = false;        // the previous sweep's plane was kept (no RANSAC)
  std::uint32_t iterations = 0;  // RANSAC hypotheses drawn (0 when seeded)
  std::uint32_t local_planes = 0;  // patches that took their own plane
};

// Every sweep and every refusal is counted (relaxed atomics: read from other threads).
struct GroundCounters {
  Counter sweeps;               // estimate() calls
  Counter seeded;               // the previous plane explained the sweep
  Counter seed_rejected;        // there was a seed but it explained too few points
  Counter ransac;               // full RANSAC ran
  Counter refused_no_plane;     // no plane explained min_inlier_fraction (facing a wall, ...)
  Counter refused_too_few_points;
  Counter capacity_exceeded;    // sweep larger than max_points
};

class GroundEstimator {
 public:
  // Allocates every buffer. Not real-time. Parameters are not checked here: estimate()
  // returns invalid_argument for a band <= 0, fractions outside (0, 1], zero iterations
  // or refinements, or a local grid with no cells.
  explicit GroundEstimator(const GroundConfig& config);

  // Fits the ground of one sweep (points in the robot frame). Errors: capacity_exceeded
  // (more than max_points points), invalid_argument (bad configuration), out_of_range (the
  // refusal: no plane explains enough points, or fewer than min_points points).
  // Never allocates, never throws.
  Result<GroundFit> estimate(const PointCloud& cloud) noexcept;

  // Results of the last estimate(), parallel to its cloud; valid until the next call.
  [[nodiscard]] std::span<const GroundLabel> labels() const noexcept;
  [[nodiscard]] std::span<const float> height_m() const noexcept;  // NaN when refused
  // Local planes of the last sweep, row-major over the grid (x fastest); a patch without
  // its own plane holds the global one. Empty when local planes are off.
  [[nodiscard]] std::span<const Plane> patch_planes() const noexcept { return patch_plane_; }

  // The seed of the next sweep: the last accepted plane, if any.
  [[nodiscard]] std::optional<Plane> seed_plane() const noexcept;
  // Replaces the seed (e.g. the last plane carried by odometry into the current frame).
  void set_seed(const Plane& plane, float inlier_fraction) noexcept;
  // Forgets the seed and restarts the random generator from config.seed.
  void reset() noexcept;

  [[nodiscard]] const GroundConfig& config() const noexcept { return config_; }
  [[nodiscard]] const GroundCounters& counters() const noexcept { return counters_; }

 private:
  struct Sums;
  std::size_t label_all(const PointCloud& cloud, const Plane& plane) noexcept;
  std::optional<Plane> refit(const PointCloud& cloud) const noexcept;
  std::optional<Plane> ransac(const PointCloud& cloud, std::uint32_t& iterations) noexcept;
  std::uint32_t local_planes(const PointCloud& cloud, const Plane& global) noexcept;
  [[nodiscard]] bool config_valid() const noexcept;
  std::uint64_t next_random() noexcept;

  GroundConfig config_;
  std::size_t points_ = 0;
  std::vector<GroundLabel> label_;
  std::vector<float> height_;
  std::vector<float> sample_x_, sample_y_, sample_z_;  // RANSAC's evenly spread subset
  int patches_x_ = 0, patches_y_ = 0;
  std::vector<std::int32_t> patch_of_point_;
  std::vector<Plane> patch_plane_;
  std::vector<double> patch_sums_;  // 10 sums per patch
  bool have_seed_ = false;
  Plane seed_{};
  float seed_fraction_ = 0.0F;
  std::uint64_t rng_state_ = 0;
  GroundCounters counters_;
};

}  // namespace footing::obstacles
