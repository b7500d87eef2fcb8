// The four point-cloud segmenters of paper 002 (III-A). Each gives every point of a cloud
// a segment id (0..segment_count-1, numbered in the order of the points' first appearance)
// or kNoSegment:
//   Laser      square patches of the scan grid (default 7x7: 7 scan lines by 7 steps);
//   Intensity  region growing over scan-grid neighbours whose intensities differ by at
//              most delta (raw sensor units, see below);
//   Cloud      region growing over scan-grid neighbours on the RGB of the pixels the
//              points project to (Euclidean RGB distance, grey levels);
//   Color      the Felzenszwalb segment of each point's pixel.
//
// Scan grid: row = scan_index - (smallest scan_index in the cloud), column = step_index;
// neighbours are the 4 adjacent cells. Points outside the grid's fixed size get kNoSegment
// and are counted.
//
// Intensity units: LaserStep::intensity as the sensor reports it (UTM-30LX: raw 0..~16000).
// The paper's delta of 1.0 is kept as the default; the paper does not give its unit, and in
// raw units 1.0 is below the sensor's noise, so Intensity segments are small unless delta
// is raised (docs/segmentation.md).
//
// Real-time contract: buffers are allocated at construction for max_points and the grid
// size; every segment call allocates nothing, throws nothing and is O(points).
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

struct ScanGridSize {
  std::size_t rows = 256;      // scan lines per cloud
  std::size_t columns = kUtm30lxStepCount;  // steps per scan line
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
  // invalid_argument also for delta < 0 or NaN.
  Result<PointSegmentation> intensity(const PointCloud& cloud, float delta,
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
};

}  // namespace footing::segmentation
