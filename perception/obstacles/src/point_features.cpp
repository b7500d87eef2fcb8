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
constexpr std::uint64_t kEmptyVoxel = ~std::uint64_t{0};

// A voxel's key: its three integer coordinates, 21 bits each (+-1e6 voxels: +-100 km at 0.1 m).
std::uint64_t voxel_key(std::int32_t ix, std::int32_t iy, std::int32_t iz) noexcept {
  constexpr std::int64_t kBias = 1 << 20;
  const auto u = [](std::int32_t v) noexcept {
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(v + kBias, 0, (kBias << 1) - 1));
  };
  return (u(ix) << 42U) | (u(iy) << 21U) | u(iz);
}

std::size_t voxel_slot(std::uint64_t key, std::size_t mask) noexcept {
  key ^= key >> 33U;
  key *= 0xFF51AFD7ED558CCDULL;  // MurmurHash3's finaliser
  key ^= key >> 33U;
  return static_cast<std::size_t>(key) & mask;
}

std::uint32_t hash_cell(std::int32_t ix, std::int32_t iy, std::int32_t iz) noexcept {
  // Teschner et al. 2003, "Optimized spatial hashing for collision detection".
  return (static_cast<std::uint32_t>(ix) * 73856093U) ^ (static_cast<std::uint32_t>(iy) * 19349663U) ^
         (static_cast<std::uint32_t>(iz) * 83492791U);
}

// The cell of a coordinate; clamped to +-1e6 cells so that no float-to-int conversion
// overflows (NaN goes to -1e6).
std::int32_t cell_coord(float v, float inv_side) noexcept {
  const float f = std::floor(v * inv_side);
  if (f >= -1e6F && f <= 1e6F) return static_cast<std::int32_t>(f);
  return f > 0.0F ? 1000000 : -1000000;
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
      bucket_start_(config.box_search == BoxSearch::exact ? config.hash_buckets + 1 : 0),
      bucket_of_point_(config.box_search == BoxSearch::exact ? config.max_points : 0),
      order_(config.box_search == BoxSearch::exact ? config.max_points : 0),
      voxel_(config.box_search == BoxSearch::voxel_block ? config.hash_buckets : 0, Voxel{kEmptyVoxel, {}}),
      voxel_used_(config.box_search == BoxSearch::voxel_block ? std::min(config.max_points, config.hash_buckets) : 0),
      featured_list_(config.max_points) {}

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
    const double dn = static_cast<double>(n);
    const Eigen::Vector3d mean(static_cast<double>(sx) / dn, static_cast<double>(sy) / dn, static_cast<double>(sz) / dn);
    Eigen::Matrix3d second;
    second << static_cast<double>(sxx), static_cast<double>(sxy), static_cast<double>(sxz), static_cast<double>(sxy),
        static_cast<double>(syy), static_cast<double>(syz), static_cast<double>(sxz), static_cast<double>(syz),
        static_cast<double>(szz);
    const Eigen::Matrix3d cov = second / dn - mean * mean.transpose();
    box_features(i, static_cast<float>(n), cov.cast<float>(), Eigen::Vector3f(px, py, pz));
  }
}

Eigen::Vector3f PointFeatures::box_features(std::size_t i, float n, const Eigen::Matrix3f& cov,
                                            const Eigen::Vector3f& p) noexcept {
  const float l = config_.box_m;
  column(Feature::density)[i] = n / (l * l * l);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
  eig.computeDirect(cov);  // fixed size: no allocation
  const Eigen::Vector3f ev = eig.eigenvalues().cwiseMax(0.0F);  // ascending
  column(Feature::eigen_max)[i] = ev(2);
  column(Feature::eigen_mid)[i] = ev(1);
  column(Feature::eigen_min)[i] = ev(0);
  column(Feature::compactness)[i] = std::sqrt(ev.sum()) / l;
  if (!(n >= 3.0F && ev(1) > 0.0F)) return Eigen::Vector3f::Zero();  // no surface: no incidence
  const Eigen::Vector3f normal = eig.eigenvectors().col(0);
  incidence(i, normal, p);
  return normal;
}

void PointFeatures::incidence(std::size_t i, const Eigen::Vector3f& normal, const Eigen::Vector3f& p) noexcept {
  const Eigen::Vector3f ray = p - config_.sensor_origin_m;
  const float len = ray.norm();
  if (len > 0.0F && normal.squaredNorm() > 0.0F)
    column(Feature::incidence)[i] = std::acos(std::min(1.0F, std::fabs(normal.dot(ray)) / len));
}

void PointFeatures::voxel_boxes(const FeatureInput& in, FeatureSummary& summary) noexcept {
  const PointCloud& cloud = *in.cloud;
  const float side = 0.5F * config_.box_m;
  const float inv = 1.0F / side;
  const std::size_t mask = config_.hash_buckets - 1;
  // Empty the previous sweep's voxels.
  for (std::size_t k = 0; k < voxels_used_; ++k) voxel_[voxel_used_[k]].key = kEmptyVoxel;
  std::size_t used = 0;
  const auto find = [&](std::uint64_t key, bool insert) noexcept -> Voxel* {
    std::size_t slot = voxel_slot(key, mask);
    for (std::size_t probe = 0; probe <= mask; ++probe, slot = (slot + 1) & mask) {
      Voxel& v = voxel_[slot];
      if (v.key == key) return &v;
      if (v.key != kEmptyVoxel) continue;
      if (!insert || used >= voxel_used_.size() || used * 2 > mask) return nullptr;  // keep probes short
      v.key = key;
      std::fill(std::begin(v.m), std::end(v.m), 0.0F);
      voxel_used_[used++] = static_cast<std::uint32_t>(slot);
      return &v;
    }
    return nullptr;
  };
  // Moments about each voxel's corner: small numbers, no cancellation. Neighbours in scan
  // order often share a voxel: the last one is remembered.
  std::uint64_t last_key = kEmptyVoxel;
  Voxel* last = nullptr;
  for (std::size_t i = 0; i < points_; ++i) {
    const std::int32_t ix = cell_coord(cloud.x_m[i], inv), iy = cell_coord(cloud.y_m[i], inv),
                       iz = cell_coord(cloud.z_m[i], inv);
    const std::uint64_t key = voxel_key(ix, iy, iz);
    Voxel* v = key == last_key ? last : find(key, true);
    last_key = key;
    last = v;
    if (v == nullptr) {
      ++summary.voxel_table_full;
      continue;
    }
    const float x = cloud.x_m[i] - side * static_cast<float>(ix);
    const float y = cloud.y_m[i] - side * static_cast<float>(iy);
    const float z = cloud.z_m[i] - side * static_cast<float>(iz);
    float* m = v->m;
    m[0] += 1.0F; m[1] += x; m[2] += y; m[3] += z;
    m[4] += x * x; m[5] += x * y; m[6] += x * z; m[7] += y * y; m[8] += y * z; m[9] += z * z;
  }
  summary.voxels = voxels_used_ = used;
  // Consecutive points often have the same block: its features are copied, only the
  // incidence (which depends on the point) is computed again.
  std::int32_t last_base[3] = {0, 0, 0};
  std::size_t last_point = points_;
  Eigen::Vector3f last_normal = Eigen::Vector3f::Zero();
  for (std::size_t i = 0; i < points_; ++i) {
    if (!featured(in, i)) continue;
    const Eigen::Vector3f p(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
    std::int32_t base[3];
    for (int a = 0; a < 3; ++a) {
      const std::int32_t c = cell_coord(p[a], inv);
      base[a] = (p[a] * inv - static_cast<float>(c)) < 0.5F ? c - 1 : c;  // the block nearest the point
    }
    if (last_point < points_ && base[0] == last_base[0] && base[1] == last_base[1] && base[2] == last_base[2]) {
      for (Feature g : {Feature::density, Feature::compactness, Feature::eigen_max, Feature::eigen_mid,
                        Feature::eigen_min})
        column(g)[i] = column(g)[last_point];
      incidence(i, last_normal, p);
      last_point = i;
      continue;
    }
    float n = 0.0F;
    Eigen::Vector3f s1 = Eigen::Vector3f::Zero();
    Eigen::Matrix3f s2 = Eigen::Matrix3f::Zero();
    for (std::int32_t dz = 0; dz < 2; ++dz)
      for (std::int32_t dy = 0; dy < 2; ++dy)
        for (std::int32_t dx = 0; dx < 2; ++dx) {
          const Voxel* v = find(voxel_key(base[0] + dx, base[1] + dy, base[2] + dz), false);
          if (v == nullptr) continue;
          const float* m = v->m;
          // Shift the voxel's moments from its corner to the block's corner (offset d).
          const Eigen::Vector3f d(side * static_cast<float>(dx), side * static_cast<float>(dy),
                                  side * static_cast<float>(dz));
          const Eigen::Vector3f m1(m[1], m[2], m[3]);
          Eigen::Matrix3f m2;
          m2 << m[4], m[5], m[6], m[5], m[7], m[8], m[6], m[8], m[9];
          n += m[0];
          s1 += m1 + m[0] * d;
          s2 += m2 + d * m1.transpose() + m1 * d.transpose() + m[0] * d * d.transpose();
        }
    if (n <= 0.0F) continue;  // its own voxel was left out (table full)
    const Eigen::Vector3f mean = s1 / n;
    last_normal = box_features(i, n, s2 / n - mean * mean.transpose(), p);
    last_point = i;
    std::copy(std::begin(base), std::end(base), std::begin(last_base));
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
    featured_list_[featured_count_++] = static_cast<std::uint32_t>(i);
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
  for (std::size_t k = 0; k < kFeatureCount; ++k) {
    float* col = features_.data() + k * config_.max_points;
    for (std::size_t j = 0; j < featured_count_; ++j) col[featured_list_[j]] = kNaN;
  }
  featured_count_ = 0;
  points_ = n;
  FeatureSummary summary;
  summary.points = n;
  build_grid(in, summary);
  porosity(in, summary);
  connected(in);
  if (config_.box_search == BoxSearch::exact)
    boxes(in, summary);
  else
    voxel_boxes(in, summary);
  point_wise(in, summary);
  return summary;
}

}  // namespace footing::obstacles
