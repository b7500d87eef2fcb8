// Algorithm 1 of paper 002 in batch form: one whole tilt sweep and the image taken during
// it -> segments (line 1) -> the points of each segment (line 3) -> the segment classifier
// (line 4) -> a label per point (line 5), plus a dense per-pixel terrain image.
//
// Latency: a sweep's labels exist only after the whole sweep (the paper's ~25,000 points,
// a few seconds of scans) plus one run() (see docs/segmentation.md for measured costs).
// streaming.hpp updates labels at scan rate instead.
//
// Dense image: with the Color segmenter every pixel takes its colour segment's class; with
// the other segmenters only pixels that visible points project to are labelled (the rest
// stay unknown). Segments with fewer than min_points points stay unknown.
//
// Real-time contract: everything is allocated by the constructor; run() allocates nothing,
// throws nothing and is O(pixels + points) plus the classifier's cost.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/projection.hpp"
#include "footing/pipeline/segment_classifier.hpp"
#include "footing/segmentation/felzenszwalb.hpp"
#include "footing/segmentation/point_segmenters.hpp"

namespace footing::pipeline {

enum class SegmenterKind : std::uint8_t { laser, intensity, cloud, color };

struct SegmenterParams {
  SegmenterKind kind = SegmenterKind::color;
  segmentation::FelzenszwalbParams felzenszwalb{0.8F, 300.0F, 50};  // Color
  int patch = 7;              // Laser: patch side in scan lines and steps
  // Intensity: delta in natural-log units of range-normalised intensity, smoothing and
  // min_size (point_segmenters.hpp); the reference curve from the model
  // (intensity_reference.hpp; empty: no range normalisation).
  segmentation::IntensityRegionParams intensity{};
  segmentation::IntensityReference intensity_reference{};
  float rgb_delta = 10.0F;       // Cloud: grey levels
};

struct BatchConfig {
  std::size_t max_points = 32768;
  segmentation::ScanGridSize grid{};
  SegmenterParams segmenter{};
  std::size_t min_points = 10;  // smaller segments stay unknown
  geometry::OcclusionMargin occlusion{};
};

struct BatchSummary {
  std::uint32_t segments = 0;             // segments with at least one point
  std::uint32_t segments_classified = 0;  // of those, with >= min_points points
  std::size_t points = 0;
  std::size_t points_unsegmented = 0;     // no segment (off grid, no pixel for Cloud/Color)
  geometry::ProjectionCounts projection{};
};

class BatchTerrainClassifier {
 public:
  // Allocates every buffer for the camera's image size and config.max_points.
  BatchTerrainClassifier(const geometry::CameraModel& camera, const BatchConfig& config);

  // Runs Algorithm 1 on one sweep. camera_from_robot: the laser-to-camera extrinsics (the
  // cloud is in the robot frame). invalid_argument when the image size differs from the
  // camera's or parameters are bad; capacity_exceeded when the cloud is larger than
  // max_points.
  Result<BatchSummary> run(const ImageRgb8& image, const PointCloud& cloud,
                           const Eigen::Isometry3f& camera_from_robot,
                           SegmentClassifier& classifier) noexcept;

  // Results of the last run(); valid until the next one.
  [[nodiscard]] std::span<const TerrainClass> point_labels() const noexcept;
  [[nodiscard]] std::span<const float> point_confidence() const noexcept;
  [[nodiscard]] std::span<const std::uint32_t> point_segments() const noexcept;
  [[nodiscard]] std::span<const std::int32_t> point_pixels() const noexcept;
  // Row-major, width x height of the camera, TerrainClass values.
  [[nodiscard]] std::span<const TerrainClass> dense_labels() const noexcept { return dense_; }
  [[nodiscard]] const segmentation::SegmentLabels& image_segments() const noexcept { return labels_; }

 private:
  BatchConfig config_;
  int width_, height_;
  std::size_t points_ = 0;
  segmentation::FelzenszwalbSegmenter felzenszwalb_;
  segmentation::SegmentLabels labels_;
  geometry::PointProjector projector_;
  segmentation::PointSegmenter point_segmenter_;
  std::vector<std::int32_t> pixel_of_point_;
  std::vector<std::uint32_t> segment_of_point_;
  std::vector<std::uint32_t> segment_start_;  // counting sort of points by segment
  std::vector<std::uint32_t> order_;          // point indices grouped by segment
  std::vector<float> range_scratch_, intensity_scratch_;
  std::vector<SegmentVerdict> verdict_;       // per segment id
  std::vector<TerrainClass> point_label_;
  std::vector<float> point_confidence_;
  std::vector<TerrainClass> dense_;
};

}  // namespace footing::pipeline
