#include "footing/obstacles/point_features.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace footing::obstacles {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::uint32_t hash_cell(std::int32_t ix, std::int32_t iy, std::int32_t iz) noexcept {
  // Teschner et al. 2003, "Optimized spatial hashing for collision detection".
  return (static_cast<std::uint32_t>(ix) * 73856093U) ^ (static_cast<std::uint32_t>(iy) * 19349663U) ^
         (static_cast<std::uint32_t>(iz) * 83492791U);
}

std::int32_t cell_coord(float v, float inv_side) noexcept {
  return static_cast<std::int32_t>(std::floor(v * inv_side));
}

// Eq. 10: the search window in cells for holes up to d at mean range l and resolution r.
std::int32_t window_cells(float hole_m, float range_m, float resolution_rad) noexcept {
  const float ratio = std::min(1.0F, hole_m / (2.0F * std::max(range_m, 1e-3F)));
  const float w = std::floor(2.0F * std::asin(ratio) / resolution_rad + 2.0F);
  return static_cast<std::int32_t>(std::min(w, 1000.0F));
}

}  // namespace

PointFeatures::PointFeatures(const FeatureConfig& config)
    : config_(config),
      features_(kFeatureCount * config.max_points, kNaN),
      cell_(config.grid.rows * config.grid.columns, -1),
      cell_of_point_(config.max_points, -1),
      row_tilt_sum_(config.grid.rows),
      row_range_sum_(config.grid.rows),
      row_points_(config.grid.rows),
      row_obstacles_(config.grid.rows),
      w_hor_(config.grid.rows),
      w_vert_(config.grid.rows),
      hole_hor_(config.grid.rows * config.grid.columns),
      hole_vert_(config.grid.rows * config.grid.columns),
      integral_hor_((config.grid.rows + 1) * (config.grid.columns + 1)),
      integral_vert_((config.grid.rows + 1) * (config.grid.columns + 1)),
      last_seen_(std::max(config.grid.rows, config.grid.columns)),
      bucket_start_(config.hash_buckets + 1),
      bucket_of_point_(config.max_points),
      order_(config.max_points) {}

float* PointFeatures::column(Feature f) noexcept {
  return features_.data() + feature_index(f) * config_.max_points;
}

std::span<const float> PointFeatures::feature(Feature f) const noexcept {
  return {features_.data() + feature_index(f) * config_.max_points, points_};
}

void PointFeatures::vector_of(std::size_t point, std::span<const Feature> selection,
                              std::span<float> out) const noexcept {
  const std::size_t n = std::min(selection.size(), out.size());
  for (std::size_t k = 0; k < n; ++k)
    out[k] = point < points_ ? features_[feature_index(selection[k]) * config_.max_points + point] : kNaN;
}

bool PointFeatures::config_valid() const noexcept {
  const FeatureConfig& c = config_;
  const bool power_of_two = c.hash_buckets > 0 && (c.hash_buckets & (c.hash_buckets - 1)) == 0;
  return c.box_m > 0.0F && c.max_box_points > 0 && power_of_two && c.hole_diameter_m > 0.0F &&
         c.horizontal_resolution_rad > 0.0F && !std::isnan(c.vertical_resolution_rad) && c.grid.rows > 0 &&
         c.grid.columns > 0;
}

bool PointFeatures::featured(const FeatureInput& in, std::size_t i) const noexcept {
  return config_.all_points || in.ground[i] == GroundLabel::obstacle;
}

void PointFeatures::build_grid(const FeatureInput& in, FeatureSummary& summary) noexcept {
  const PointCloud& cloud = *in.cloud;
  const std::size_t cols = config_.grid.columns;
  std::uint32_t first = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < points_; ++i) first = std::min(first, cloud.scan_index[i]);
  std::fill(row_tilt_sum_.begin(), row_tilt_sum_.end(), 0.0F);
  std::fill(row_range_sum_.begin(), row_range_sum_.end(), 0.0F);
  std::fill(row_points_.begin(), row_points_.end(), 0U);
  std::fill(row_obstacles_.begin(), row_obstacles_.end(), 0U);
  rows_used_ = 0;
  column_min_ = cols;
  column_max_ = 0;
  for (std::size_t i = 0; i < points_; ++i) {
    const std::size_t row = cloud.scan_index[i] - first;
    const std::size_t col = cloud.step_index[i];
    cell_of_point_[i] = -1;
    if (row >= config_.grid.rows || col >= cols) {
      ++summary.off_grid;
      continue;
    }
    const std::size_t c = row * cols + col;
    if (cell_[c] >= 0) {
      ++summary.duplicate_cells;
      cell_of_point_[static_cast<std::size_t>(cell_[c])] = -1;
    }
    cell_[c] = static_cast<std::int32_t>(i);
    cell_of_point_[i] = static_cast<std::int32_t>(c);
    rows_used_ = std::max(rows_used_, row + 1);
    column_min_ = std::min(column_min_, col);
    column_max_ = std::max(column_max_, col);
    row_tilt_sum_[row] += cloud.tilt_rad[i];
    ++row_points_[row];
    if (in.ground[i] == GroundLabel::obstacle) {
      row_range_sum_[row] += cloud.range_m[i];
      ++row_obstacles_[row];
    }
  }
  summary.scan_lines = rows_used_;
}

void PointFeatures::porosity(const FeatureInput& in, FeatureSummary& summary) noexcept {
  const PointCloud& cloud = *in.cloud;
  if (rows_used_ == 0 || column_min_ > column_max_) return;
  // The vertical resolution: configured, or the mean tilt step between the lines.
  float res_v = config_.vertical_resolution_rad;
  if (!(res_v > 0.0F)) {
    std::size_t a = rows_used_, b = 0;
    for (std::size_t r = 0; r < rows_used_; ++r)
      if (row_points_[r] > 0) {
        a = std::min(a, r);
        b = r;
      }
    if (a < b) {
      const float ta = row_tilt_sum_[a] / static_cast<float>(row_points_[a]);
      const float tb = row_tilt_sum_[b] / static_cast<float>(row_points_[b]);
      res_v = std::fabs(tb - ta) / static_cast<float>(b - a);
    }
    if (!(res_v > 1e-6F)) res_v = config_.horizontal_resolution_rad;  // no tilt in the points
  }
  summary.vertical_resolution_rad = res_v;
  float range_sum = 0.0F;
  std::uint32_t obstacles = 0;
  for (std::size_t r = 0; r < rows_used_; ++r) {
    range_sum += row_range_sum_[r];
    obstacles += row_obstacles_[r];
  }
  if (obstacles == 0) return;
  const float mean_range = range_sum / static_cast<float>(obstacles);
  for (std::size_t r = 0; r < rows_used_; ++r) {
    const float l = row_obstacles_[r] > 0 ? row_range_sum_[r] / static_cast<float>(row_obstacles_[r]) : mean_range;
    w_hor_[r] = window_cells(config_.hole_diameter_m, l, config_.horizontal_resolution_rad);
    w_vert_[r] = window_cells(config_.hole_diameter_m, l, res_v);
  }

  const std::size_t cols = config_.grid.columns;
  const std::size_t c0 = column_min_, width = column_max_ - column_min_ + 1, rows = rows_used_;
  const auto label_at = [&](std::size_t r, std::size_t c) noexcept {
    const std::int32_t p = cell_[r * cols + c];
    return p < 0 ? GroundLabel::unknown : in.ground[static_cast<std::size_t>(p)];
  };
  constexpr std::int32_t kFar = 1 << 20;
  // Horizontal holes: a ground cell with an obstacle cell within w_hor on both sides.
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint8_t* hole = hole_hor_.data() + r * width;
    std::int32_t dist = kFar;
    for (std::size_t k = 0; k < width; ++k) {
      dist = label_at(r, c0 + k) == GroundLabel::obstacle ? 0 : std::min(dist + 1, kFar);
      last_seen_[k] = dist;
    }
    dist = kFar;
    for (std::size_t k = width; k-- > 0;) {
      const GroundLabel l = label_at(r, c0 + k);
      dist = l == GroundLabel::obstacle ? 0 : std::min(dist + 1, kFar);
      hole[k] = (l == GroundLabel::ground && dist <= w_hor_[r] && last_seen_[k] <= w_hor_[r]) ? 1U : 0U;
    }
  }
  // Vertical holes: the same along each column, the window of the hole's own line.
  for (std::size_t k = 0; k < width; ++k) {
    std::int32_t dist = kFar;
    for (std::size_t r = 0; r < rows; ++r) {
      dist = label_at(r, c0 + k) == GroundLabel::obstacle ? 0 : std::min(dist + 1, kFar);
      last_seen_[r] = dist;
    }
    dist = kFar;
    for (std::size_t r = rows; r-- > 0;) {
      const GroundLabel l = label_at(r, c0 + k);
      dist = l == GroundLabel::obstacle ? 0 : std::min(dist + 1, kFar);
      hole_vert_[r * width + k] =
          (l == GroundLabel::ground && dist <= w_vert_[r] && last_seen_[r] <= w_vert_[r]) ? 1U : 0U;
    }
  }
  // Summed-area tables, then the 3 w_vert x 3 w_hor box filter at each obstacle point.
  const std::size_t stride = width + 1;
  for (std::size_t k = 0; k <= width; ++k) integral_hor_[k] = integral_vert_[k] = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    std::int32_t run_h = 0, run_v = 0;
    integral_hor_[(r + 1) * stride] = integral_vert_[(r + 1) * stride] = 0;
    for (std::size_t k = 0; k < width; ++k) {
      run_h += hole_hor_[r * width + k];
      run_v += hole_vert_[r * width + k];
      integral_hor_[(r + 1) * stride + k + 1] = integral_hor_[r * stride + k + 1] + run_h;
      integral_vert_[(r + 1) * stride + k + 1] = integral_vert_[r * stride + k + 1] + run_v;
    }
  }
  const auto box_sum = [stride](const std::vector<std::int32_t>& s, std::size_t r0, std::size_t r1, std::size_t k0,
                                std::size_t k1) noexcept {
    return s[(r1 + 1) * stride + k1 + 1] - s[r0 * stride + k1 + 1] - s[(r1 + 1) * stride + k0] + s[r0 * stride + k0];
  };
  float* f13 = column(Feature::porosity_horizontal);
  float* f14 = column(Feature::porosity_vertical);
  for (std::size_t i = 0; i < points_; ++i) {
    if (in.ground[i] != GroundLabel::obstacle || cell_of_point_[i] < 0) continue;
    const auto cell = static_cast<std::size_t>(cell_of_point_[i]);
    const std::size_t r = cell / cols, k = cell % cols - c0;
    const auto half_h = static_cast<std::size_t>(3 * w_hor_[r] / 2);
    const auto half_v = static_cast<std::size_t>(3 * w_vert_[r] / 2);
    const std::size_t r0 = r > half_v ? r - half_v : 0, r1 = std::min(rows - 1, r + half_v);
    const std::size_t k0 = k > half_h ? k - half_h : 0, k1 = std::min(width - 1, k + half_h);
    const auto area = static_cast<float>((r1 - r0 + 1) * (k1 - k0 + 1));
    f13[i] = static_cast<float>(box_sum(integral_hor_, r0, r1, k0, k1)) / area;
    f14[i] = static_cast<float>(box_sum(integral_vert_, r0, r1, k0, k1)) / area;
  }
  (void)cloud;
}

void PointFeatures::connected(const FeatureInput& in) noexcept {
  if (rows_used_ == 0 || column_min_ > column_max_) return;
  const PointCloud& cloud = *in.cloud;
  const std::size_t cols = config_.grid.columns;
  const Eigen::Vector3f n = in.plane.normal;
  const auto point = [&](std::int32_t p) noexcept {
    const auto i = static_cast<std::size_t>(p);
    return Eigen::Vector3f(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
  };
  const auto obstacle_at = [&](std::size_t r, std::size_t c) noexcept {
    const std::int32_t p = cell_[r * cols + c];
    return p >= 0 && in.ground[static_cast<std::size_t>(p)] == GroundLabel::obstacle;
  };
  float* f15 = column(Feature::connected_width);
  float* f16 = column(Feature::connected_height);
  float* f17 = column(Feature::projected_width);
  float* f18 = column(Feature::projected_height);
  // Rows: runs of obstacle cells between two non-obstacle (or empty) cells.
  for (std::size_t r = 0; r < rows_used_; ++r) {
    std::size_t c = column_min_;
    while (c <= column_max_) {
      if (!obstacle_at(r, c)) {
        ++c;
        continue;
      }
      const std::size_t a = c;
      while (c + 1 <= column_max_ && obstacle_at(r, c + 1)) ++c;
      const Eigen::Vector3f d = point(cell_[r * cols + c]) - point(cell_[r * cols + a]);
      const float width = d.norm();
      const float horizontal = (d - d.dot(n) * n).norm();
      for (std::size_t k = a; k <= c; ++k) {
        const auto i = static_cast<std::size_t>(cell_[r * cols + k]);
        f15[i] = width;
        f17[i] = horizontal;
      }
      ++c;
    }
  }
  // Columns: the same across the scan lines.
  for (std::size_t c = column_min_; c <= column_max_; ++c) {
    std::size_t r = 0;
    while (r < rows_used_) {
      if (!obstacle_at(r, c)) {
        ++r;
        continue;
      }
      const std::size_t a = r;
      while (r + 1 < rows_used_ && obstacle_at(r + 1, c)) ++r;
      const Eigen::Vector3f d = point(cell_[r * cols + c]) - point(cell_[a * cols + c]);
      const float height = d.norm();
      const float vertical = std::fabs(d.dot(n));
      for (std::size_t k = a; k <= r; ++k) {
        const auto i = static_cast<std::size_t>(cell_[k * cols + c]);
        f16[i] = height;
        f18[i] = vertical;
      }
      ++r;
    }
  }
}

void PointFeatures::boxes(const FeatureInput& in, FeatureSummary& summary) noexcept {
  const PointCloud& cloud = *in.cloud;
  const float half = 0.5F * config_.box_m;
  const float inv = 1.0F / half;  // hash cells of side l/2: a box spans 3 per axis
  const auto mask = static_cast<std::uint32_t>(config_.hash_buckets - 1);
  const float* x = cloud.x_m.data();
  const float* y = cloud.y_m.data();
  const float* z = cloud.z_m.data();
  // Counting sort of the points by bucket: after it, bucket b holds
  // order_[begin(b) .. bucket_start_[b]).
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0U);
  for (std::size_t i = 0; i < points_; ++i) {
    const std::uint32_t b = hash_cell(cell_coord(x[i], inv), cell_coord(y[i], inv), cell_coord(z[i], inv)) & mask;
    bucket_of_point_[i] = b;
    ++bucket_start_[b + 1];
  }
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  for (std::size_t i = 0; i < points_; ++i) order_[bucket_start_[bucket_of_point_[i]]++] = static_cast<std::uint32_t>(i);

  float* f8 = column(Feature::density);
  float* f9 = column(Feature::compactness);
  float* f10 = column(Feature::eigen_max);
  float* f11 = column(Feature::eigen_mid);
  float* f12 = column(Feature::eigen_min);
  float* f19 = column(Feature::incidence);
  const float volume = config_.box_m * config_.box_m * config_.box_m;
  const std::size_t cap = config_.max_box_points;
  for (std::size_t i = 0; i < points_; ++i) {
    if (!featured(in, i)) continue;
    const float px = x[i], py = y[i], pz = z[i];
    const std::int32_t cx = cell_coord(px, inv), cy = cell_coord(py, inv), cz = cell_coord(pz, inv);
    std::array<std::uint32_t, 27> seen{};
    std::size_t n_seen = 0;
    std::size_t n = 0;
    float sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    bool full = false;
    for (std::int32_t dz = -1; dz <= 1 && !full; ++dz)
      for (std::int32_t dy = -1; dy <= 1 && !full; ++dy)
        for (std::int32_t dx = -1; dx <= 1 && !full; ++dx) {
          const std::uint32_t b = hash_cell(cx + dx, cy + dy, cz + dz) & mask;
          if (std::find(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(n_seen), b) !=
              seen.begin() + static_cast<std::ptrdiff_t>(n_seen))
            continue;  // two cells in one bucket: visit it once
          seen[n_seen++] = b;
          const std::uint32_t begin = b == 0 ? 0U : bucket_start_[b - 1];
          for (std::uint32_t k = begin; k < bucket_start_[b]; ++k) {
            const std::uint32_t j = order_[k];
            const float ex = x[j] - px, ey = y[j] - py, ez = z[j] - pz;
            if (std::fabs(ex) >= half || std::fabs(ey) >= half || std::fabs(ez) >= half) continue;
            ++n;
            sx += ex; sy += ey; sz += ez;
            sxx += ex * ex; sxy += ex * ey; sxz += ex * ez; syy += ey * ey; syz += ey * ez; szz += ez * ez;
            if (n >= cap) {
              full = true;
              ++summary.box_truncated;
              break;
            }
          }
        }
    const auto fn = static_cast<float>(n);
    f8[i] = fn / volume;
    const float mx = sx / fn, my = sy / fn, mz = sz / fn;
    Eigen::Matrix3f cov;
    cov(0, 0) = sxx / fn - mx * mx;
    cov(0, 1) = cov(1, 0) = sxy / fn - mx * my;
    cov(0, 2) = cov(2, 0) = sxz / fn - mx * mz;
    cov(1, 1) = syy / fn - my * my;
    cov(1, 2) = cov(2, 1) = syz / fn - my * mz;
    cov(2, 2) = szz / fn - mz * mz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3f ev = eig.eigenvalues().cwiseMax(0.0F);  // ascending
    f10[i] = ev(2);
    f11[i] = ev(1);
    f12[i] = ev(0);
    f9[i] = std::sqrt(ev.sum()) / config_.box_m;
    if (n >= 3 && ev(1) > 0.0F) {
      const Eigen::Vector3f normal = eig.eigenvectors().col(0);
      const Eigen::Vector3f ray = Eigen::Vector3f(px, py, pz) - config_.sensor_origin_m;
      const float len = ray.norm();
      f19[i] = len > 0.0F ? std::acos(std::min(1.0F, std::fabs(normal.dot(ray)) / len)) : kNaN;
    }
  }
}

void PointFeatures::point_wise(const FeatureInput& in, FeatureSummary& summary) noexcept {
  const PointCloud& cloud = *in.cloud;
  const Eigen::Vector3f n = in.plane.normal;
  // The ground plane's frame: z along its normal, x the robot's x projected onto it.
  Eigen::Vector3f ex = Eigen::Vector3f::UnitX() - n.x() * n;
  ex = ex.norm() > 1e-6F ? ex.normalized() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f ey = n.cross(ex);
  float* f[kFeatureCount];
  for (std::size_t k = 0; k < kFeatureCount; ++k) f[k] = features_.data() + k * config_.max_points;
  const bool colour = in.image != nullptr && !in.image->empty() && !in.pixel_of_point.empty();
  const std::int64_t pixels = colour ? std::int64_t{in.image->width} * in.image->height : 0;
  for (std::size_t i = 0; i < points_; ++i) {
    if (!featured(in, i)) continue;
    ++summary.featured;
    const Eigen::Vector3f p(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
    f[feature_index(Feature::remission)][i] = cloud.intensity[i];
    f[feature_index(Feature::ground_x)][i] = ex.dot(p);
    f[feature_index(Feature::ground_y)][i] = ey.dot(p);
    f[feature_index(Feature::ground_z)][i] = in.height_m[i];
    f[feature_index(Feature::distance)][i] = cloud.range_m[i];
    if (in.ground[i] != GroundLabel::obstacle) {
      // Not in A_obst: no hole window, no connected structure (eq. 13, 14; section IV-C2).
      for (Feature g : {Feature::porosity_horizontal, Feature::porosity_vertical, Feature::connected_width,
                        Feature::connected_height, Feature::projected_width, Feature::projected_height})
        f[feature_index(g)][i] = 0.0F;
    }
    if (!colour) continue;
    const std::int32_t px = in.pixel_of_point[i];
    if (px < 0 || px >= pixels) continue;
    const std::uint8_t* rgb = in.image->pixel(px % in.image->width, px / in.image->width);
    const float r = rgb[0], g = rgb[1], b = rgb[2];
    f[feature_index(Feature::red)][i] = r;
    f[feature_index(Feature::green)][i] = g;
    f[feature_index(Feature::blue)][i] = b;
    // HSI (Gonzalez & Woods): I = mean, S = 1 - min / I, H from the angle to red.
    const float intensity = (r + g + b) / 3.0F;
    const float saturation = intensity > 0.0F ? 1.0F - std::min({r, g, b}) / intensity : 0.0F;
    const float num = 0.5F * ((r - g) + (r - b));
    const float den = std::sqrt((r - g) * (r - g) + (r - b) * (g - b));
    float hue = den > 0.0F ? std::acos(std::clamp(num / den, -1.0F, 1.0F)) : 0.0F;
    if (b > g) hue = 2.0F * std::numbers::pi_v<float> - hue;
    f[feature_index(Feature::hue)][i] = hue;
    f[feature_index(Feature::saturation)][i] = saturation;
    f[feature_index(Feature::hsi_intensity)][i] = intensity / 255.0F;
    ++summary.coloured;
  }
}

Result<FeatureSummary> PointFeatures::compute(const FeatureInput& in) noexcept {
  if (!config_valid() || in.cloud == nullptr) return fail(Error::invalid_argument);
  const std::size_t n = in.cloud->size();
  if (n > config_.max_points) return fail(Error::capacity_exceeded);
  if (in.ground.size() != n || in.height_m.size() != n || (!in.pixel_of_point.empty() && in.pixel_of_point.size() != n))
    return fail(Error::invalid_argument);
  // Empty the previous sweep's cells and features.
  for (std::size_t i = 0; i < points_; ++i)
    if (cell_of_point_[i] >= 0) cell_[static_cast<std::size_t>(cell_of_point_[i])] = -1;
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    std::fill_n(features_.begin() + static_cast<std::ptrdiff_t>(k * config_.max_points), std::max(points_, n), kNaN);
  points_ = n;
  FeatureSummary summary;
  summary.points = n;
  build_grid(in, summary);
  porosity(in, summary);
  connected(in);
  boxes(in, summary);
  point_wise(in, summary);
  return summary;
}

}  // namespace footing::obstacles
