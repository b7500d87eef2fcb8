#include "footing/pipeline/streaming.hpp"

#include <algorithm>

namespace footing::pipeline {

namespace {

std::size_t pixel_count(const geometry::CameraModel& c) {
  return static_cast<std::size_t>(c.width_px()) * static_cast<std::size_t>(c.height_px());
}

}  // namespace

StreamingTerrainClassifier::StreamingTerrainClassifier(const geometry::CameraModel& camera,
                                                       const StreamingConfig& config)
    : config_(config),
      width_(camera.width_px()),
      height_(camera.height_px()),
      felzenszwalb_(config.segment_images ? camera.width_px() : 1, config.segment_images ? camera.height_px() : 1),
      labels_(felzenszwalb_.make_labels()),
      projector_(camera, config.max_points_per_line),
      pool_range_(config.max_points_per_image),
      pool_intensity_(config.max_points_per_image),
      pool_next_(config.max_points_per_image),
      head_(pixel_count(camera), -1),
      count_(pixel_count(camera), 0),
      touched_(pixel_count(camera), 0),
      dirty_(config.max_points_per_line),
      verdict_(pixel_count(camera)),
      line_pixel_(config.max_points_per_line),
      line_label_(config.max_points_per_line),
      range_scratch_(config.max_evidence_per_segment),
      intensity_scratch_(config.max_evidence_per_segment) {
  // Segments made elsewhere are copied in: room for a whole image either way.
  labels_.label.reserve(pixel_count(camera));
}

Status StreamingTerrainClassifier::on_image(const ImageRgb8& image) noexcept {
  if (image.width != width_ || image.height != height_) return fail(Error::invalid_argument);
  // Forget the previous image's evidence (only its segments' entries are dirty).
  const std::size_t old_segments = have_image_ ? labels_.segment_count : 0;
  if (auto s = felzenszwalb_.segment(image, config_.felzenszwalb, labels_); !s) {
    have_image_ = false;
    return s;
  }
  begin_image(old_segments);
  return ok();
}

Status StreamingTerrainClassifier::on_segmented_image(const ImageRgb8& image,
                                                      const segmentation::SegmentLabels& segments) noexcept {
  const auto pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (image.width != width_ || image.height != height_ || segments.width != width_ || segments.height != height_ ||
      segments.label.size() < pixels || labels_.label.capacity() < pixels || segments.segment_count > head_.size()) {
    return fail(Error::invalid_argument);
  }
  const std::size_t old_segments = have_image_ ? labels_.segment_count : 0;
  labels_.label.resize(pixels);  // within the capacity reserved at construction: no allocation
  std::copy_n(segments.label.begin(), pixels, labels_.label.begin());
  labels_.width = width_;
  labels_.height = height_;
  labels_.segment_count = segments.segment_count;
  begin_image(old_segments);
  return ok();
}

void StreamingTerrainClassifier::begin_image(std::size_t old_segments) noexcept {
  // Forget the previous image's evidence (only its segments' entries are dirty).
  const std::size_t reset = std::max<std::size_t>(old_segments, labels_.segment_count);
  std::fill(head_.begin(), head_.begin() + static_cast<std::ptrdiff_t>(reset), -1);
  std::fill(count_.begin(), count_.begin() + static_cast<std::ptrdiff_t>(reset), 0U);
  std::fill(verdict_.begin(), verdict_.begin() + static_cast<std::ptrdiff_t>(reset), SegmentVerdict{});
  pool_used_ = 0;
  projector_.begin_frame();
  have_image_ = true;
}

Result<LineUpdate> StreamingTerrainClassifier::on_scan_line(const PointCloud& line,
                                                            const Eigen::Isometry3f& camera_from_robot,
                                                            SegmentClassifier& classifier) noexcept {
  if (line.size() > config_.max_points_per_line) return fail(Error::capacity_exceeded);
  LineUpdate update;
  update.points = line.size();
  line_points_ = line.size();
  std::fill(line_label_.begin(), line_label_.begin() + static_cast<std::ptrdiff_t>(line.size()),
            TerrainClass::unknown);
  if (!have_image_) {
    counters_.lines_without_image.increment();
    return update;
  }
  update.have_image = true;
  const auto projected = projector_.project(line, 0, line.size(), camera_from_robot, line_pixel_, config_.occlusion);
  if (!projected) return fail(projected.error());
  update.projection = *projected;

  // Add each visible point to its colour segment, newest first.
  ++line_seq_;
  std::size_t dirty = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const std::int32_t px = line_pixel_[i];
    if (px < 0) continue;
    const std::uint32_t s = labels_.label[static_cast<std::size_t>(px)];
    if (pool_used_ >= pool_range_.size()) {
      ++update.pool_full;
      continue;
    }
    const auto e = static_cast<std::int32_t>(pool_used_++);
    pool_range_[static_cast<std::size_t>(e)] = line.range_m[i];
    pool_intensity_[static_cast<std::size_t>(e)] = line.intensity[i];
    pool_next_[static_cast<std::size_t>(e)] = head_[s];
    head_[s] = e;
    ++count_[s];
    if (touched_[s] != line_seq_) {
      touched_[s] = line_seq_;
      dirty_[dirty++] = s;
    }
  }
  if (update.pool_full > 0) counters_.points_pool_full.increment(update.pool_full);

  // Classify the touched segments again from their newest points.
  for (std::size_t d = 0; d < dirty; ++d) {
    const std::uint32_t s = dirty_[d];
    if (count_[s] < config_.min_points) continue;
    std::size_t k = 0;
    for (std::int32_t e = head_[s]; e >= 0 && k < range_scratch_.size(); e = pool_next_[static_cast<std::size_t>(e)]) {
      range_scratch_[k] = pool_range_[static_cast<std::size_t>(e)];
      intensity_scratch_[k] = pool_intensity_[static_cast<std::size_t>(e)];
      ++k;
    }
    verdict_[s] = classifier.classify({range_scratch_.data(), k}, {intensity_scratch_.data(), k});
    ++update.segments_updated;
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    const std::int32_t px = line_pixel_[i];
    if (px >= 0) line_label_[i] = verdict_[labels_.label[static_cast<std::size_t>(px)]].terrain;
  }
  return update;
}

std::span<const TerrainClass> StreamingTerrainClassifier::line_labels() const noexcept {
  return {line_label_.data(), line_points_};
}

TerrainClass StreamingTerrainClassifier::terrain_at(int x, int y) const noexcept {
  if (!have_image_ || x < 0 || y < 0 || x >= width_ || y >= height_) return TerrainClass::unknown;
  return verdict_[labels_.at(x, y)].terrain;
}

void StreamingTerrainClassifier::render(std::span<TerrainClass> out) const noexcept {
  const std::size_t n = std::min(out.size(), labels_.label.size());
  for (std::size_t p = 0; p < n; ++p) {
    out[p] = have_image_ ? verdict_[labels_.label[p]].terrain : TerrainClass::unknown;
  }
}

}  // namespace footing::pipeline
