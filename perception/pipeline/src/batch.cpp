#include "footing/pipeline/batch.hpp"

#include <algorithm>

namespace footing::pipeline {

namespace {

std::size_t pixel_count(const geometry::CameraModel& c) {
  return static_cast<std::size_t>(c.width_px()) * static_cast<std::size_t>(c.height_px());
}

}  // namespace

BatchTerrainClassifier::BatchTerrainClassifier(const geometry::CameraModel& camera, const BatchConfig& config)
    : config_(config),
      width_(camera.width_px()),
      height_(camera.height_px()),
      felzenszwalb_(camera.width_px(), camera.height_px()),
      labels_(felzenszwalb_.make_labels()),
      projector_(camera, config.max_points),
      point_segmenter_(config.max_points, config.grid, pixel_count(camera)),
      pixel_of_point_(config.max_points),
      segment_of_point_(config.max_points),
      segment_start_(std::max(config.max_points, pixel_count(camera)) + 1),
      order_(config.max_points),
      range_scratch_(config.max_points),
      intensity_scratch_(config.max_points),
      verdict_(std::max(config.max_points, pixel_count(camera))),
      point_label_(config.max_points),
      point_confidence_(config.max_points),
      dense_(pixel_count(camera), TerrainClass::unknown) {}

std::span<const TerrainClass> BatchTerrainClassifier::point_labels() const noexcept {
  return {point_label_.data(), points_};
}
std::span<const float> BatchTerrainClassifier::point_confidence() const noexcept {
  return {point_confidence_.data(), points_};
}
std::span<const std::uint32_t> BatchTerrainClassifier::point_segments() const noexcept {
  return {segment_of_point_.data(), points_};
}
std::span<const std::int32_t> BatchTerrainClassifier::point_pixels() const noexcept {
  return {pixel_of_point_.data(), points_};
}

Result<BatchSummary> BatchTerrainClassifier::run(const ImageRgb8& image, const PointCloud& cloud,
                                                 const Eigen::Isometry3f& camera_from_robot,
                                                 SegmentClassifier& classifier) noexcept {
  if (image.width != width_ || image.height != height_) return fail(Error::invalid_argument);
  if (cloud.size() > config_.max_points) return fail(Error::capacity_exceeded);
  const std::size_t n = cloud.size();
  const SegmenterParams& sp = config_.segmenter;
  points_ = 0;

  // Line 1: segments. Color needs the image segmentation; every kind needs the points'
  // pixels (Cloud and Color to segment, all of them for the dense image).
  if (sp.kind == SegmenterKind::color) {
    if (auto s = felzenszwalb_.segment(image, sp.felzenszwalb, labels_); !s) return fail(s.error());
  }
  projector_.begin_frame();
  const auto projected = projector_.project(cloud, 0, n, camera_from_robot, pixel_of_point_, config_.occlusion);
  if (!projected) return fail(projected.error());

  BatchSummary summary;
  summary.points = n;
  summary.projection = *projected;
  const std::span<std::uint32_t> seg(segment_of_point_.data(), n);
  const std::span<const std::int32_t> px(pixel_of_point_.data(), n);
  std::size_t id_space = 0;
  Result<segmentation::PointSegmentation> ps = segmentation::PointSegmentation{};
  switch (sp.kind) {
    case SegmenterKind::laser: ps = point_segmenter_.laser(cloud, seg, sp.patch); break;
    case SegmenterKind::intensity:
      ps = point_segmenter_.intensity(cloud, sp.intensity, sp.intensity_reference, seg);
      break;
    case SegmenterKind::cloud: ps = point_segmenter_.cloud_colour(cloud, px, image, sp.rgb_delta, seg); break;
    case SegmenterKind::color: {
      // The colour segment ids themselves (not renumbered), so the dense image can map
      // every pixel's segment to its verdict.
      segmentation::PointSegmentation p;
      for (std::size_t i = 0; i < n; ++i) {
        if (px[i] < 0) {
          seg[i] = segmentation::kNoSegment;
          ++p.unassigned;
        } else {
          seg[i] = labels_.label[static_cast<std::size_t>(px[i])];
        }
      }
      p.segment_count = labels_.segment_count;
      ps = p;
      break;
    }
  }
  if (!ps) return fail(ps.error());
  id_space = ps->segment_count;
  summary.points_unsegmented = ps->unassigned;

  // Line 3: the points of each segment, by a counting sort on the segment id.
  std::uint32_t* start = segment_start_.data();
  std::fill(start, start + id_space + 1, 0U);
  for (std::size_t i = 0; i < n; ++i) {
    if (seg[i] != segmentation::kNoSegment) ++start[seg[i] + 1];
  }
  for (std::size_t s = 0; s < id_space; ++s) start[s + 1] += start[s];
  // order_ is filled using start[s] as a cursor; afterwards start[s] is the end of s.
  for (std::size_t i = 0; i < n; ++i) {
    if (seg[i] != segmentation::kNoSegment) order_[start[seg[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Line 4: classify each segment with enough points.
  std::uint32_t begin = 0;
  for (std::size_t s = 0; s < id_space; ++s) {
    const std::uint32_t end = start[s];
    const std::uint32_t count = end - begin;
    verdict_[s] = SegmentVerdict{};
    if (count > 0) ++summary.segments;
    if (count > 0 && count >= config_.min_points) {
      for (std::uint32_t j = 0; j < count; ++j) {
        const std::uint32_t i = order_[begin + j];
        range_scratch_[j] = cloud.range_m[i];
        intensity_scratch_[j] = cloud.intensity[i];
      }
      verdict_[s] = classifier.classify({range_scratch_.data(), count}, {intensity_scratch_.data(), count});
      ++summary.segments_classified;
    }
    begin = end;
  }

  // Line 5: every point takes its segment's class; then the dense image.
  for (std::size_t i = 0; i < n; ++i) {
    const bool has = seg[i] != segmentation::kNoSegment;
    point_label_[i] = has ? verdict_[seg[i]].terrain : TerrainClass::unknown;
    point_confidence_[i] = has ? verdict_[seg[i]].confidence : 0.0F;
  }
  if (sp.kind == SegmenterKind::color) {
    for (std::size_t p = 0; p < dense_.size(); ++p) dense_[p] = verdict_[labels_.label[p]].terrain;
  } else {
    std::fill(dense_.begin(), dense_.end(), TerrainClass::unknown);
    for (std::size_t i = 0; i < n; ++i) {
      if (px[i] >= 0) dense_[static_cast<std::size_t>(px[i])] = point_label_[i];
    }
  }
  points_ = n;
  return summary;
}

}  // namespace footing::pipeline
