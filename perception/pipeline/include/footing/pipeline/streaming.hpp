// Algorithm 1 in streaming form (beyond paper 002, which waits for a whole sweep).
//
// on_image(): a new camera image is segmented (Felzenszwalb colour regions, the paper's
// best segmenter) and the evidence of the previous image is forgotten.
// on_scan_line(): the points of one new scan line are projected into the latest segmented
// image (occlusion tested against every point since on_image); each visible point adds
// its (range, intensity) to its colour segment; every segment that received points is
// classified again from its newest max_evidence_per_segment points. Labels therefore
// update at scan rate (40 Hz for the UTM-30LX): a point's label is available within one
// on_scan_line() call of the line's arrival, instead of after the whole sweep.
//
// A segment stays unknown until it has min_points points. Points that find no room in the
// evidence pool (max_points_per_image) are counted and not used.
//
// Real-time contract: all buffers are allocated by the constructor; on_image and
// on_scan_line allocate nothing and throw nothing. on_image is O(pixels); on_scan_line is
// O(points of the line + touched segments x max_evidence_per_segment) plus the classifier.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "footing/core/counters.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/geometry/camera_model.hpp"
#include "footing/geometry/projection.hpp"
#include "footing/pipeline/segment_classifier.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace footing::pipeline {

struct StreamingConfig {
  std::size_t max_points_per_image = 32768;  // evidence pool between two images
  std::size_t max_points_per_line = kUtm30lxStepCount;  // a full UTM-30LX scan line
  std::size_t max_evidence_per_segment = 256;  // a segment is classified from its newest points
  std::size_t min_points = 10;
  segmentation::FelzenszwalbParams felzenszwalb{0.8F, 300.0F, 50};
  // false: images arrive segmented (on_segmented_image) and the ~17 MB (640x480) of Felzenszwalb
  // work buffers are not allocated; on_image() then refuses (invalid_argument).
  bool segment_images = true;
  geometry::OcclusionMargin occlusion{};
};

struct LineUpdate {
  bool have_image = false;         // false: no image yet, the line was not used (not an error)
  std::size_t points = 0;
  geometry::ProjectionCounts projection{};
  std::uint32_t segments_updated = 0;  // segments classified again
  std::size_t pool_full = 0;           // visible points dropped: evidence pool full
};

struct StreamingCounters {
  Counter lines_without_image;  // scan lines before the first image
  Counter points_pool_full;     // evidence dropped because the pool was full
};

class StreamingTerrainClassifier {
 public:
  StreamingTerrainClassifier(const geometry::CameraModel& camera, const StreamingConfig& config);

  // invalid_argument when the image size is not the camera's (the previous image and its
  // evidence are kept then).
  Status on_image(const ImageRgb8& image) noexcept;
  // The same for an image already segmented elsewhere (footingd segments on the camera
  // thread, so the scan loop never waits for Felzenszwalb). `segments` is copied;
  // invalid_argument when its size is not the camera's.
  Status on_segmented_image(const ImageRgb8& image, const segmentation::SegmentLabels& segments) noexcept;

  // `line`: the new scan line's points in the robot frame (e.g. from scan_to_points);
  // camera_from_robot: laser-to-camera extrinsics. capacity_exceeded when the line has
  // more than max_points_per_line points.
  Result<LineUpdate> on_scan_line(const PointCloud& line, const Eigen::Isometry3f& camera_from_robot,
                                  SegmentClassifier& classifier) noexcept;

  // Labels of the last line's points (parallel to its cloud), after its update.
  [[nodiscard]] std::span<const TerrainClass> line_labels() const noexcept;
  // The class at a pixel of the latest image now (unknown without an image).
  [[nodiscard]] TerrainClass terrain_at(int x, int y) const noexcept;
  // The dense label image now (out: width*height entries). O(pixels).
  void render(std::span<TerrainClass> out) const noexcept;
  [[nodiscard]] const StreamingCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const segmentation::SegmentLabels& image_segments() const noexcept { return labels_; }

 private:
  void begin_image(std::size_t old_segments) noexcept;

  StreamingConfig config_;
  int width_, height_;
  bool have_image_ = false;
  segmentation::FelzenszwalbSegmenter felzenszwalb_;
  segmentation::SegmentLabels labels_;
  geometry::PointProjector projector_;
  // Evidence pool: singly linked lists per segment, newest first.
  std::vector<float> pool_range_, pool_intensity_;
  std::vector<std::int32_t> pool_next_;
  std::size_t pool_used_ = 0;
  std::vector<std::int32_t> head_;        // per segment: newest pool entry, or -1
  std::vector<std::uint32_t> count_;      // per segment: points received
  std::vector<std::uint64_t> touched_;    // per segment: the line that last touched it
  std::vector<std::uint32_t> dirty_;      // segments touched by this line
  std::vector<SegmentVerdict> verdict_;   // per segment
  std::vector<std::int32_t> line_pixel_;
  std::vector<TerrainClass> line_label_;
  std::vector<float> range_scratch_, intensity_scratch_;
  std::size_t line_points_ = 0;
  std::uint64_t line_seq_ = 0;
  StreamingCounters counters_;
};

}  // namespace footing::pipeline
