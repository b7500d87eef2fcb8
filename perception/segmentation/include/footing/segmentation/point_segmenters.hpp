// The four point-cloud segmenters of paper 002 (III-A). Each gives every point of a cloud
// a segment id (0..segment_count-1, numbered in the order of the points' first appearance)
// or kNoSegment:
//   Laser      square patches of the scan grid (default 7x7: 7 scan lines by 7 steps);
//   Intensity  region growing over scan-grid neighbours on range-normalised, smoothed
//              log intensity: regions whose mean normalised intensities differ by at
//              most delta join (see IntensityRegionParams);
//   Cloud      region growing over scan-grid neighbours on the RGB of the pixels the
//              points project to (Euclidean RGB distance, grey levels);
//   Color      the Felzenszwalb segment of each point's pixel.
//
// Scan grid: row = scan_index - (smallest scan_index in the cloud), column = step_index;
// neighbours are the 4 adjacent cells. Points outside the grid's fixed size get kNoSegment
// and are counted.
//
// Intensity units: each point's value is v = ln(intensity) - ln(reference(range)), the log
// of its intensity relative to a reference mean intensity at its range (the trained
// model's curve: pipeline/intensity_reference.hpp). A difference of d in v is a ratio of
// e^d in remission at the same range, whatever the sensor's gain and range fall-off, so
// delta is a relative contrast: 0.1 = about 10 % (docs/segmentation.md, "The Intensity
// segmenter").
//
// Real-time contract: buffers are allocated at construction for max_points and the grid
// size; every segment call allocates nothing and throws nothing; Laser, Cloud and Color are
// O(points), Intensity O(points x smoothing window).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace footing::segmentation {

inline constexpr std::uint32_t kNoSegment = 0xFFFFFFFFU;
inline constexpr int kMaxIntensitySmoothRadius = 3;  // IntensityRegionParams::smooth_*

struct ScanGridSize {
  std::size_t rows = 256;      // scan lines per cloud
  std::size_t columns = kUtm30lxStepCount;  // steps per scan line
};

// ln of a reference mean intensity per range bin: bin b covers
// [range_lo_m + b * bin_m, range_lo_m + (b + 1) * bin_m); ranges outside the grid take the
// nearest end bin. Empty: no range normalisation (v = ln(intensity)).
struct IntensityReference {
  float range_lo_m = 0.0F;
  float bin_m = 0.01F;
  std::vector<float> log_mean;
};

// How two regions of the Intensity segmenter join, edges taken in ascending |v_a - v_b|:
//   region_mean  when their mean smoothed v differ by at most delta (the default);
//   points       when the two neighbours' smoothed v differ by at most delta (the paper's
//                pairwise rule, transitively closed: chains across material edges).
enum class IntensityLinkage : std::uint8_t { region_mean, points };

struct IntensityRegionParams {
  // Natural-log units of normalised intensity (0.1: regions whose mean remissions differ
  // by about 10 % join). Default chosen by the bench sweep (docs/segmentation.md).
  float delta = 0.2F;
  // v is replaced by the median of v over (2 smooth_lines + 1) scan lines x
  // (2 smooth_steps + 1) steps of grid neighbours (0 and 0: no smoothing); each
  // 0..kMaxIntensitySmoothRadius. Default 3 x 5: steps lie closer on the ground than
  // scan lines (measured against 3 x 3 and 5 x 5: docs/segmentation.md).
  int smooth_lines = 1;
  int smooth_steps = 2;
  // After the delta pass, a region with fewer points joins its neighbour across its
  // weakest remaining edge (Felzenszwalb's min_size pass); 0: none.
  std::uint32_t min_size = 10;
  IntensityLinkage linkage = IntensityLinkage::region_mean;
};

struct PointSegmentation {
  std::uint32_t segment_count = 0;
  std::size_t unassigned = 0;  // points given kNoSegment (off the grid or without a pixel)
};

class PointSegmenter {
 public:
  // Allocates the work buffers (start-up only). max_image_pixels bounds the colour
  // segment ids colour() accepts (ids >= it give kNoSegment).
  PointSegmenter(std::size_t max_points, ScanGridSize grid, std::size_t max_image_pixels = 640 * 480);

  // invalid_argument: out shorter than the cloud, patch < 1; capacity_exceeded: cloud
  // larger than max_points.
  Result<PointSegmentation> laser(const PointCloud& cloud, std::span<std::uint32_t> out,
                                  int patch = 7) noexcept;
  // invalid_argument also for delta < 0 or NaN, a smoothing radius outside 0..3 or a
  // reference with bin_m <= 0. Points with a non-finite or non-positive intensity or a
  // non-finite range get kNoSegment (counted in unassigned).
  Result<PointSegmentation> intensity(const PointCloud& cloud, const IntensityRegionParams& params,
                                      const IntensityReference& reference,
                                      std::span<std::uint32_t> out) noexcept;
  // pixel_of_point: row-major pixel index into `image` per point, negative for none
  // (geometry::PointProjector's output). delta_rgb in grey levels.
  Result<PointSegmentation> cloud_colour(const PointCloud& cloud,
                                         std::span<const std::int32_t> pixel_of_point,
                                         const ImageRgb8& image, float delta_rgb,
                                         std::span<std::uint32_t> out) noexcept;
  // labels: the Felzenszwalb segmentation of the image the points were projected into.
  // Segment ids are renumbered over the points (a colour segment without points has no id).
  Result<PointSegmentation> colour(std::span<const std::int32_t> pixel_of_point,
                                   const SegmentLabels& labels,
                                   std::span<std::uint32_t> out) noexcept;

 private:
  static constexpr std::size_t kIntensityBuckets = 1024;  // edge weight buckets of delta / 64
  // Enters the cloud's on-grid points into cell_; clear_grid() takes them out again.
  void build_grid(const PointCloud& cloud) noexcept;
  void clear_grid(const PointCloud& cloud) noexcept;
  template <typename Similar>
  PointSegmentation grow(const PointCloud& cloud, std::span<std::uint32_t> out, Similar similar) noexcept;
  // Renumbers out[] (arbitrary ids < id_space, or kNoSegment) by first appearance.
  std::uint32_t compact(std::span<std::uint32_t> out, std::size_t n, std::size_t id_space) noexcept;

  std::size_t max_points_;
  ScanGridSize grid_;
  std::vector<std::int32_t> cell_;       // rows*columns: point index, or -1
  std::vector<std::int32_t> parent_;     // per point (union-find)
  std::vector<std::uint32_t> renumber_;  // id -> compact id
  // Intensity: per point normalised and smoothed log intensity, region sizes and sums;
  // per grid edge its ends and weight bucket, and the edges in bucket order.
  std::vector<float> value_, smooth_;
  std::vector<std::uint32_t> size_;
  std::vector<double> sum_;
  std::vector<std::uint32_t> edge_a_, edge_b_, edge_order_;
  std::vector<std::uint16_t> edge_key_;
  std::vector<std::uint32_t> bucket_;
};

}  // namespace footing::segmentation
