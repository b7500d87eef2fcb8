// Paper 001's per-point features (f1..f23) for the soft/hard obstacle classifier, on the
// scan matrix of one tilt sweep. docs/obstacles.md gives each feature's definition, unit
// and where it departs from the paper.
//
// Scan matrix: row = scan_index - (smallest scan_index of the sweep), column = step_index,
// the convention of segmentation::PointSegmenter's scan grid (ScanGridSize). A cell is
// empty when the step gave no point (no return, error code, out of range); a point outside
// the grid's fixed size is counted (off_grid) and gets the features that need no grid.
// A_obst (eq. 9) is 1 where the ground estimator labelled the point obstacle.
//
// Which points get features: the ground estimator's obstacle points (the paper classifies
// only those), or every point when FeatureConfig::all_points. The others hold NaN. A box
// neighbourhood (f8..f12, f19) is made of every point of the sweep, ground included.
//
// Colour (f1..f6) needs the camera image and each point's pixel (row-major index into the
// image, negative for none: geometry::PointProjector's output, as the pipeline uses it);
// without them, or for a point without a pixel, f1..f6 are NaN.
//
// Real-time contract: the constructor allocates every buffer (max_points, the grid, the
// hash table); compute() allocates nothing and throws nothing. Cost: O(points) for the
// grid, runs and coordinates, O(rows x columns used) for porosity, and per featured point
// 8 voxel look-ups (voxel_block) or 27 hash buckets and their points, at most
// max_box_points (exact). Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/obstacles/ground_plane.hpp"
#include "footing/segmentation/point_segmenters.hpp"

namespace footing::obstacles {

inline constexpr std::size_t kFeatureCount = 23;

// The paper's feature numbers (Feature::eigen_max is f10).
enum class Feature : std::uint8_t {
  red = 1, green = 2, blue = 3,                    // f1..f3   camera RGB, 0..255
  hue = 4, saturation = 5, hsi_intensity = 6,      // f4..f6   HSI: rad, 0..1, 0..1
  remission = 7,                                   // f7       laser intensity, raw sensor units
  density = 8,                                     // f8       box points / l^3, 1/m^3
  compactness = 9,                                 // f9       RMS distance to the box centroid / l
  eigen_max = 10, eigen_mid = 11, eigen_min = 12,  // f10..f12 box covariance eigenvalues, m^2
  porosity_horizontal = 13, porosity_vertical = 14,  // f13, f14 eq. 10-14, fraction 0..1
  connected_width = 15, connected_height = 16,     // f15, f16 m
  projected_width = 17, projected_height = 18,     // f17, f18 m
  incidence = 19,                                  // f19      rad, 0..pi/2
  ground_x = 20, ground_y = 21, ground_z = 22,     // f20..f22 m, in the ground plane's frame
  distance = 23,                                   // f23      range from the sensor, m
};

[[nodiscard]] constexpr std::size_t feature_index(Feature f) noexcept {
  return static_cast<std::size_t>(f) - 1U;
}

// How a point's box (f8..f12, f19) is found.
//   voxel_block: the sweep's points are summed into voxels of side l/2 (count, sum, sum
//     of outer products); a point's box is the 2 x 2 x 2 block of voxels (side l) whose
//     centre is nearest to it, within l/4 of it on each axis. 8 look-ups per point.
//   exact: the paper's box, every point within l/2 of the point on each axis, found
//     through a spatial hash of cells of side l/2 (27 cells); at most max_box_points.
//     Near the sensor a box holds thousands of ground returns: 6-10 times the cost.
enum class BoxSearch : std::uint8_t { voxel_block, exact };

struct FeatureConfig {
  std::size_t max_points = 32768;
  segmentation::ScanGridSize grid{};
  float box_m = 0.2F;               // l, side of the local box (f8..f12, f19)
  BoxSearch box_search = BoxSearch::voxel_block;
  std::size_t max_box_points = 512;  // exact: a box stops collecting here (box_truncated)
  // Power of two; exact: buckets of the spatial hash; voxel_block: slots of the voxel table
  // (open addressing: keep it above twice the voxels a sweep fills; a point that finds no
  // slot is counted, voxel_table_full, and left out of every box).
  std::size_t hash_buckets = 1U << 16U;
  float hole_diameter_m = 0.1F;     // d of eq. 10: the largest hole porosity looks for
  // Angular resolutions of eq. 10: between steps (UTM-30LX: 0.25 deg) and between scan
  // lines; vertical_resolution_rad <= 0 takes it from the sweep (points' tilt_rad: the
  // mean tilt difference between consecutive lines).
  float horizontal_resolution_rad = 0.25F * 3.14159265F / 180.0F;
  float vertical_resolution_rad = 0.0F;
  Eigen::Vector3f sensor_origin_m{0.0F, 0.0F, 0.38F};  // where beams start, robot frame (f19)
  bool all_points = false;          // features for ground points too
};

struct FeatureInput {
  const PointCloud* cloud = nullptr;
  std::span<const GroundLabel> ground;   // GroundEstimator::labels()
  std::span<const float> height_m;       // GroundEstimator::height_m()
  Plane plane{};                          // the sweep's ground plane (f17, f18, f20, f21)
  const ImageRgb8* image = nullptr;       // optional: f1..f6
  std::span<const std::int32_t> pixel_of_point{};
};

struct FeatureSummary {
  std::size_t points = 0;
  std::size_t featured = 0;        // points that got features
  std::size_t scan_lines = 0;      // rows of the scan matrix in use
  std::size_t off_grid = 0;        // points outside the grid (no f13..f16 run or porosity)
  std::size_t duplicate_cells = 0; // a second point in an occupied cell (the later is used)
  std::size_t box_truncated = 0;   // exact: boxes that reached max_box_points
  std::size_t voxels = 0;          // voxel_block: voxels filled
  std::size_t voxel_table_full = 0;  // voxel_block: points left out (table full)
  std::size_t coloured = 0;        // featured points with a pixel
  float vertical_resolution_rad = 0.0F;  // used by eq. 10
};

class PointFeatures {
 public:
  // Allocates every buffer (start-up only). Parameters are checked by compute().
  explicit PointFeatures(const FeatureConfig& config);

  // Features of one sweep. invalid_argument: no cloud, labels or heights not parallel to
  // it, pixel_of_point given but not parallel, bad parameters (box_m <= 0, hash_buckets not
  // a power of two, hole_diameter_m <= 0, a resolution that is NaN); capacity_exceeded:
  // more than max_points points.
  Result<FeatureSummary> compute(const FeatureInput& input) noexcept;

  // Feature f of every point of the last sweep (NaN where not computed); valid until the
  // next compute().
  [[nodiscard]] std::span<const float> feature(Feature f) const noexcept;
  // The selected features of one point into out (out.size() >= selection.size()).
  void vector_of(std::size_t point, std::span<const Feature> selection, std::span<float> out) const noexcept;
  [[nodiscard]] const FeatureConfig& config() const noexcept { return config_; }

 private:
  [[nodiscard]] bool config_valid() const noexcept;
  void build_grid(const FeatureInput& in, FeatureSummary& summary) noexcept;
  void porosity(const FeatureInput& in, FeatureSummary& summary) noexcept;
  void connected(const FeatureInput& in) noexcept;
  void boxes(const FeatureInput& in, FeatureSummary& summary) noexcept;
  void voxel_boxes(const FeatureInput& in, FeatureSummary& summary) noexcept;
  // Box features of point i from its box's count and covariance; returns the box's normal
  // (the smallest eigenvalue's direction).
  Eigen::Vector3f box_features(std::size_t i, float n, const Eigen::Matrix3f& cov, const Eigen::Vector3f& p) noexcept;
  void incidence(std::size_t i, const Eigen::Vector3f& normal, const Eigen::Vector3f& p) noexcept;
  void point_wise(const FeatureInput& in, FeatureSummary& summary) noexcept;
  [[nodiscard]] bool featured(const FeatureInput& in, std::size_t i) const noexcept;
  [[nodiscard]] float* column(Feature f) noexcept;

  FeatureConfig config_;
  std::size_t points_ = 0;
  std::vector<float> features_;             // kFeatureCount columns of max_points
  // Scan matrix.
  std::vector<std::int32_t> cell_;          // rows x columns: point index or -1
  std::vector<std::int32_t> cell_of_point_; // per point: its cell or -1
  std::size_t rows_used_ = 0, column_min_ = 0, column_max_ = 0;
  std::vector<float> row_tilt_sum_, row_range_sum_;
  std::vector<std::uint32_t> row_points_, row_obstacles_;
  std::vector<std::int32_t> w_hor_, w_vert_;  // eq. 10 per row, cells
  std::vector<std::uint8_t> hole_hor_, hole_vert_;  // A_hor, A_vert over the used block
  std::vector<std::int32_t> integral_hor_, integral_vert_;
  std::vector<std::int32_t> last_seen_;     // scratch: distance to the last obstacle cell
  // Spatial hash for the boxes (counting sort of the points by bucket).
  std::vector<std::uint32_t> bucket_start_;  // hash_buckets + 1
  std::vector<std::uint32_t> bucket_of_point_;
  std::vector<std::uint32_t> order_;
  // Voxel table (voxel_block): per slot its key (all ones when free) and 10 moments about
  // the voxel's corner (count, sums, sums of products: values below l/2, so float holds
  // them); one slot is 48 bytes, one cache line per probe. Plus the slots in use.
  struct Voxel {
    std::uint64_t key;
    float m[10];
  };
  std::vector<Voxel> voxel_;
  std::vector<std::uint32_t> voxel_used_;
  std::size_t voxels_used_ = 0;
  // Every feature of every point is NaN except those of the points listed here (the last
  // sweep's featured points): compute() resets only these.
  std::vector<std::uint32_t> featured_list_;
  std::size_t featured_count_ = 0;
};

}  // namespace footing::obstacles
