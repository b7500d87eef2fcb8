#include "footing/segmentation/point_segmenters.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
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
      renumber_(std::max({max_points, grid.rows * grid.columns, max_image_pixels}), kNoSegment),
      value_(max_points),
      smooth_(max_points),
      size_(max_points),
      sum_(max_points),
      edge_a_(2 * max_points),
      edge_b_(2 * max_points),
      edge_order_(2 * max_points),
      edge_key_(2 * max_points),
      bucket_(kIntensityBuckets + 1) {}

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

Result<PointSegmentation> PointSegmenter::intensity(const PointCloud& cloud, const IntensityRegionParams& params,
                                                    const IntensityReference& reference,
                                                    std::span<std::uint32_t> out) noexcept {
  if (!(params.delta >= 0.0F) || out.size() < cloud.size() || params.smooth_lines < 0 ||
      params.smooth_lines > kMaxIntensitySmoothRadius || params.smooth_steps < 0 || params.smooth_steps > kMaxIntensitySmoothRadius ||
      (!reference.log_mean.empty() && !(reference.bin_m > 0.0F))) {
    return fail(Error::invalid_argument);
  }
  if (cloud.size() > max_points_) return fail(Error::capacity_exceeded);
  const std::size_t n = cloud.size();
  PointSegmentation result;
  if (n == 0) return result;
  const std::uint32_t first = *std::min_element(cloud.scan_index.begin(), cloud.scan_index.end());
  const std::size_t columns = grid_.columns;
  auto on_grid = [&](std::size_t i) noexcept {
    return cloud.scan_index[i] - first < grid_.rows && cloud.step_index[i] < columns;
  };

  // Normalised log intensity: ln(I) - ln(reference at the point's range); NaN = no part.
  const std::size_t bins = reference.log_mean.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float in = cloud.intensity[i];
    const float r = cloud.range_m[i];
    if (!on_grid(i) || !std::isfinite(in) || !(in > 0.0F) || !std::isfinite(r)) {
      value_[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    float ref = 0.0F;
    if (bins > 0) {
      const float f = std::floor((r - reference.range_lo_m) / reference.bin_m);
      const float last = static_cast<float>(bins - 1);
      const float b = f < 0.0F ? 0.0F : (f > last ? last : f);
      ref = reference.log_mean[static_cast<std::size_t>(b)];
    }
    value_[i] = std::log(in) - ref;
  }
  build_grid(cloud);

  // Median of v over the scan-line x step window of grid neighbours (the point itself
  // included): the reading noise falls by about the window's square root, and a median
  // keeps a material edge where it is.
  const auto lines = static_cast<std::ptrdiff_t>(params.smooth_lines);
  const auto steps = static_cast<std::ptrdiff_t>(params.smooth_steps);
  std::array<float, (2 * kMaxIntensitySmoothRadius + 1) * (2 * kMaxIntensitySmoothRadius + 1)> window{};
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(value_[i])) {
      smooth_[i] = value_[i];
      continue;
    }
    const auto row = static_cast<std::ptrdiff_t>(cloud.scan_index[i] - first);
    const auto col = static_cast<std::ptrdiff_t>(cloud.step_index[i]);
    std::size_t m = 0;
    window[m++] = value_[i];
    for (std::ptrdiff_t dr = -lines; dr <= lines; ++dr) {
      const std::ptrdiff_t rr = row + dr;
      if (rr < 0 || rr >= static_cast<std::ptrdiff_t>(grid_.rows)) continue;
      for (std::ptrdiff_t dc = -steps; dc <= steps; ++dc) {
        const std::ptrdiff_t cc = col + dc;
        if ((dr == 0 && dc == 0) || cc < 0 || cc >= static_cast<std::ptrdiff_t>(columns)) continue;
        const std::int32_t j = cell_[static_cast<std::size_t>(rr) * columns + static_cast<std::size_t>(cc)];
        if (j >= 0 && !std::isnan(value_[static_cast<std::size_t>(j)])) window[m++] = value_[static_cast<std::size_t>(j)];
      }
    }
    const auto mid = window.begin() + static_cast<std::ptrdiff_t>(m / 2);
    std::nth_element(window.begin(), mid, window.begin() + static_cast<std::ptrdiff_t>(m));
    float med = *mid;
    if (m % 2 == 0) med = 0.5F * (med + *std::max_element(window.begin(), mid));
    smooth_[i] = med;
  }

  // Grid edges (right and lower neighbour of every point), bucketed by weight |s_a - s_b|:
  // kIntensityBuckets buckets of delta/64 (the last holds everything heavier), so the
  // edges come in ascending weight to 1/64 of delta, in generation order within a bucket.
  const float bucket_width = std::max(params.delta, 1e-3F) / 64.0F;
  std::size_t edges = 0;
  auto add_edge = [&](std::size_t a, std::int32_t b) noexcept {
    if (b < 0 || std::isnan(smooth_[static_cast<std::size_t>(b)])) return;
    const float w = std::fabs(smooth_[a] - smooth_[static_cast<std::size_t>(b)]) / bucket_width;
    const float top = static_cast<float>(kIntensityBuckets - 1);
    edge_a_[edges] = static_cast<std::uint32_t>(a);
    edge_b_[edges] = static_cast<std::uint32_t>(b);
    edge_key_[edges] = static_cast<std::uint16_t>(w < top ? w : top);
    ++edges;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(smooth_[i])) continue;
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    if (col + 1 < columns) add_edge(i, cell_[row * columns + col + 1]);
    if (row + 1 < grid_.rows) add_edge(i, cell_[(row + 1) * columns + col]);
  }
  clear_grid(cloud);
  std::uint32_t* bucket = bucket_.data();
  std::fill(bucket_.begin(), bucket_.end(), 0U);
  for (std::size_t e = 0; e < edges; ++e) ++bucket[edge_key_[e] + 1];
  for (std::size_t k = 0; k < kIntensityBuckets; ++k) bucket[k + 1] += bucket[k];
  for (std::size_t e = 0; e < edges; ++e) edge_order_[bucket[edge_key_[e]]++] = static_cast<std::uint32_t>(e);

  std::int32_t* parent = parent_.data();
  for (std::size_t i = 0; i < n; ++i) {
    parent[i] = static_cast<std::int32_t>(i);
    size_[i] = 1;
    sum_[i] = static_cast<double>(smooth_[i]);
  }
  // Joins two roots; the smaller index stays the root (deterministic ids).
  auto join = [&](std::int32_t ra, std::int32_t rb) noexcept {
    if (rb < ra) std::swap(ra, rb);
    parent[rb] = ra;
    size_[static_cast<std::size_t>(ra)] += size_[static_cast<std::size_t>(rb)];
    sum_[static_cast<std::size_t>(ra)] += sum_[static_cast<std::size_t>(rb)];
  };
  const double delta = static_cast<double>(params.delta);
  for (std::size_t k = 0; k < edges; ++k) {
    const std::uint32_t e = edge_order_[k];
    const std::int32_t ra = find_root(parent, static_cast<std::int32_t>(edge_a_[e]));
    const std::int32_t rb = find_root(parent, static_cast<std::int32_t>(edge_b_[e]));
    if (ra == rb) continue;
    bool similar = false;
    if (params.linkage == IntensityLinkage::points) {
      similar = std::fabs(smooth_[edge_a_[e]] - smooth_[edge_b_[e]]) <= params.delta;
    } else {
      const auto a = static_cast<std::size_t>(ra);
      const auto b = static_cast<std::size_t>(rb);
      similar = std::fabs(sum_[a] / size_[a] - sum_[b] / size_[b]) <= delta;
    }
    if (similar) join(ra, rb);
  }
  if (params.min_size > 0) {
    for (std::size_t k = 0; k < edges; ++k) {
      const std::uint32_t e = edge_order_[k];
      const std::int32_t ra = find_root(parent, static_cast<std::int32_t>(edge_a_[e]));
      const std::int32_t rb = find_root(parent, static_cast<std::int32_t>(edge_b_[e]));
      if (ra != rb && (size_[static_cast<std::size_t>(ra)] < params.min_size ||
                       size_[static_cast<std::size_t>(rb)] < params.min_size)) {
        join(ra, rb);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(smooth_[i])) {
      out[i] = kNoSegment;
      ++result.unassigned;
    } else {
      out[i] = static_cast<std::uint32_t>(find_root(parent, static_cast<std::int32_t>(i)));
    }
  }
  result.segment_count = compact(out, n, n);
  for (std::size_t i = 0; i < n; ++i) renumber_[i] = kNoSegment;
  return result;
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
