#include "footing/segmentation/point_segmenters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace footing::segmentation {

namespace {

std::int32_t find_root(std::int32_t* parent, std::int32_t x) noexcept {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// Smaller index becomes the root, so roots are deterministic.
void unite(std::int32_t* parent, std::int32_t a, std::int32_t b) noexcept {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

}  // namespace

PointSegmenter::PointSegmenter(std::size_t max_points, ScanGridSize grid, std::size_t max_image_pixels)
    : max_points_(max_points),
      grid_(grid),
      cell_(grid.rows * grid.columns, -1),
      parent_(max_points),
      renumber_(std::max({max_points, grid.rows * grid.columns, max_image_pixels}), kNoSegment) {}

void PointSegmenter::build_grid(const PointCloud& cloud) noexcept {
  if (cloud.empty()) return;
  const std::uint32_t first = *std::min_element(cloud.scan_index.begin(), cloud.scan_index.end());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (row >= grid_.rows || col >= grid_.columns) continue;
    // Two points in one cell (a repeated scan index): the later one keeps the cell, the
    // earlier one still joins through its own neighbours.
    cell_[row * grid_.columns + col] = static_cast<std::int32_t>(i);
  }
}

void PointSegmenter::clear_grid(const PointCloud& cloud) noexcept {
  if (cloud.empty()) return;
  const std::uint32_t first = *std::min_element(cloud.scan_index.begin(), cloud.scan_index.end());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (row < grid_.rows && col < grid_.columns) cell_[row * grid_.columns + col] = -1;
  }
}

std::uint32_t PointSegmenter::compact(std::span<std::uint32_t> out, std::size_t n,
                                      std::size_t id_space) noexcept {
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t id = out[i];
    if (id == kNoSegment || id >= id_space) continue;
    if (renumber_[id] == kNoSegment) renumber_[id] = next++;
    out[i] = renumber_[id];
  }
  // The caller resets the entries it used, so the map is all kNoSegment between calls.
  return next;
}

template <typename Similar>
PointSegmentation PointSegmenter::grow(const PointCloud& cloud, std::span<std::uint32_t> out,
                                       Similar similar) noexcept {
  const std::size_t n = cloud.size();
  std::int32_t* parent = parent_.data();
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::int32_t>(i);
  PointSegmentation result;
  build_grid(cloud);
  const std::uint32_t first = n ? *std::min_element(cloud.scan_index.begin(), cloud.scan_index.end()) : 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (row >= grid_.rows || col >= grid_.columns) continue;
    const auto a = static_cast<std::int32_t>(i);
    // Right and lower neighbours: every grid edge once.
    if (col + 1 < grid_.columns) {
      const std::int32_t b = cell_[row * grid_.columns + col + 1];
      if (b >= 0 && similar(static_cast<std::size_t>(a), static_cast<std::size_t>(b))) unite(parent, a, b);
    }
    if (row + 1 < grid_.rows) {
      const std::int32_t b = cell_[(row + 1) * grid_.columns + col];
      if (b >= 0 && similar(static_cast<std::size_t>(a), static_cast<std::size_t>(b))) unite(parent, a, b);
    }
  }
  clear_grid(cloud);
  std::size_t unassigned = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    if (row >= grid_.rows || cloud.step_index[i] >= grid_.columns || !similar(i, i)) {
      out[i] = kNoSegment;
      ++unassigned;
    } else {
      out[i] = static_cast<std::uint32_t>(find_root(parent, static_cast<std::int32_t>(i)));
    }
  }
  result.segment_count = compact(out, n, n);
  for (std::size_t i = 0; i < n; ++i) renumber_[i] = kNoSegment;
  result.unassigned = unassigned;
  return result;
}

Result<PointSegmentation> PointSegmenter::laser(const PointCloud& cloud, std::span<std::uint32_t> out,
                                                int patch) noexcept {
  if (patch < 1 || out.size() < cloud.size()) return fail(Error::invalid_argument);
  if (cloud.size() > max_points_) return fail(Error::capacity_exceeded);
  const std::size_t n = cloud.size();
  PointSegmentation result;
  if (n == 0) return result;
  const auto p = static_cast<std::size_t>(patch);
  const std::size_t patch_columns = (grid_.columns + p - 1) / p;
  const std::size_t id_space = ((grid_.rows + p - 1) / p) * patch_columns;
  const std::uint32_t first = *std::min_element(cloud.scan_index.begin(), cloud.scan_index.end());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (row >= grid_.rows || col >= grid_.columns) {
      out[i] = kNoSegment;
      ++result.unassigned;
      continue;
    }
    out[i] = static_cast<std::uint32_t>((row / p) * patch_columns + col / p);
  }
  result.segment_count = compact(out, n, id_space);
  // Reset the map entries this call used.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (row < grid_.rows && col < grid_.columns) renumber_[(row / p) * patch_columns + col / p] = kNoSegment;
  }
  return result;
}

Result<PointSegmentation> PointSegmenter::intensity(const PointCloud& cloud, float delta,
                                                    std::span<std::uint32_t> out) noexcept {
  if (!(delta >= 0.0F) || out.size() < cloud.size()) return fail(Error::invalid_argument);
  if (cloud.size() > max_points_) return fail(Error::capacity_exceeded);
  const float* in = cloud.intensity.data();
  // similar(i, i) says whether point i takes part at all: not when its intensity is NaN.
  return grow(cloud, out, [in, delta](std::size_t a, std::size_t b) noexcept {
    return std::fabs(in[a] - in[b]) <= delta;
  });
}

Result<PointSegmentation> PointSegmenter::cloud_colour(const PointCloud& cloud,
                                                       std::span<const std::int32_t> pixel_of_point,
                                                       const ImageRgb8& image, float delta_rgb,
                                                       std::span<std::uint32_t> out) noexcept {
  if (!(delta_rgb >= 0.0F) || out.size() < cloud.size() || pixel_of_point.size() < cloud.size() ||
      image.empty()) {
    return fail(Error::invalid_argument);
  }
  if (cloud.size() > max_points_) return fail(Error::capacity_exceeded);
  const auto pixels = static_cast<std::int64_t>(image.width) * image.height;
  const float delta2 = delta_rgb * delta_rgb;
  auto rgb = [&](std::size_t i) noexcept -> const std::uint8_t* {
    const std::int32_t px = pixel_of_point[i];
    if (px < 0 || px >= pixels) return nullptr;
    return image.pixel(px % image.width, px / image.width);
  };
  return grow(cloud, out, [&](std::size_t a, std::size_t b) noexcept {
    const std::uint8_t* ca = rgb(a);
    const std::uint8_t* cb = rgb(b);
    if (ca == nullptr || cb == nullptr) return false;
    float d2 = 0.0F;
    for (int c = 0; c < 3; ++c) {
      const float d = static_cast<float>(ca[c]) - static_cast<float>(cb[c]);
      d2 += d * d;
    }
    return d2 <= delta2;
  });
}

Result<PointSegmentation> PointSegmenter::colour(std::span<const std::int32_t> pixel_of_point,
                                                 const SegmentLabels& labels,
                                                 std::span<std::uint32_t> out) noexcept {
  const std::size_t n = pixel_of_point.size();
  if (out.size() < n) return fail(Error::invalid_argument);
  if (n > max_points_) return fail(Error::capacity_exceeded);
  PointSegmentation result;
  const auto pixels = static_cast<std::int64_t>(labels.width) * labels.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t px = pixel_of_point[i];
    if (px < 0 || px >= pixels || labels.label[static_cast<std::size_t>(px)] >= renumber_.size()) {
      out[i] = kNoSegment;
      ++result.unassigned;
    } else {
      out[i] = labels.label[static_cast<std::size_t>(px)];
    }
  }
  result.segment_count = compact(out, n, renumber_.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t px = pixel_of_point[i];
    if (px >= 0 && px < pixels) {
      const std::uint32_t id = labels.label[static_cast<std::size_t>(px)];
      if (id < renumber_.size()) renumber_[id] = kNoSegment;
    }
  }
  return result;
}

}  // namespace footing::segmentation
