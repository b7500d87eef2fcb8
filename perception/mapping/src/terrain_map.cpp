#include "footing/mapping/terrain_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace footing::mapping {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

int radius_cells(float radius_m, float cell_m) noexcept {
  return std::max(1, static_cast<int>(std::floor(radius_m / cell_m + 1e-4F)));
}

template <typename T>
std::size_t bytes_of(const std::vector<T>& v) noexcept {
  return v.capacity() * sizeof(T);
}

template <typename T>
void fnv(std::uint64_t& h, const T* data, std::size_t n) noexcept {
  const auto* b = reinterpret_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n * sizeof(T); ++i) {
    h ^= b[i];
    h *= 0x100000001B3ULL;
  }
}

}  // namespace

TerrainMap::TerrainMap(const TerrainMapConfig& config)
    : config_(config),
      n_(std::max(config.cells, 16)),
      pad_(std::min(radius_cells(config.shape_radius_m, std::max(config.cell_m, 0.005F)), kMaxShapeRadius)),
      crf_(std::max(config.cells, 16), std::max(config.cells, 16)) {
  config_.cells = n_;
  config_.cell_m = std::max(config_.cell_m, 0.005F);
  const auto cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  elevation_m_.resize(cells);
  variance_m2_.resize(cells);
  motion_ref_m2_.resize(cells);
  observations_.resize(cells);
  scan_id_.resize(cells);
  stamp_ns_.resize(cells);
  evidence_stamp_ns_.resize(cells);
  evidence_.resize(cells * 4);
  slope_rad_.resize(cells);
  roughness_m_.resize(cells);
  step_m_.resize(cells);
  score_.resize(cells);
  negotiability_.resize(cells);
  terrain_.resize(cells);
  const auto side = static_cast<std::size_t>(n_ + 2 * pad_);
  window_h_.resize(side * side);
  hz_.assign(side * side, 0.0F);
  mask_.assign(side * side, 0.0F);
  shape_acc_.resize(12 * static_cast<std::size_t>(n_));
  hole_edge_.assign(cells, 0);
  shape_rows_.resize(static_cast<std::size_t>(2 * pad_ + 1) * kShapeSums * static_cast<std::size_t>(n_));
  clear();
}

void TerrainMap::clear() noexcept {
  for (std::size_t i = 0; i < elevation_m_.size(); ++i) clear_cell(i);
  std::fill(window_h_.begin(), window_h_.end(), kNaN);
  placed_ = false;
  stepped_ = false;
  motion_m2_ = 0.0;
  scan_ = 0;
}

void TerrainMap::clear_cell(std::size_t i) noexcept {
  elevation_m_[i] = 0.0F;
  variance_m2_[i] = 0.0F;
  motion_ref_m2_[i] = 0.0;
  observations_[i] = 0;
  scan_id_[i] = 0;
  stamp_ns_[i] = 0;
  evidence_stamp_ns_[i] = 0;
  for (std::size_t k = 0; k < 4; ++k) evidence_[i * 4 + k] = 0.0F;
  slope_rad_[i] = kNaN;
  roughness_m_[i] = kNaN;
  step_m_[i] = kNaN;
  score_[i] = 0.0F;
  negotiability_[i] = Negotiability::unknown;
  terrain_[i] = TerrainClass::unknown;
}

std::size_t TerrainMap::memory_bytes() const noexcept {
  return sizeof(*this) + bytes_of(elevation_m_) + bytes_of(variance_m2_) + bytes_of(motion_ref_m2_) +
         bytes_of(observations_) + bytes_of(scan_id_) + bytes_of(stamp_ns_) + bytes_of(evidence_stamp_ns_) +
         bytes_of(evidence_) + bytes_of(slope_rad_) + bytes_of(roughness_m_) + bytes_of(step_m_) +
         bytes_of(score_) + bytes_of(negotiability_) + bytes_of(terrain_) + bytes_of(window_h_) +
         bytes_of(hz_) + bytes_of(mask_) + bytes_of(shape_rows_) + bytes_of(shape_acc_) +
         bytes_of(hole_edge_) + crf_.memory_bytes() - sizeof(crf_);
}

std::uint64_t TerrainMap::fingerprint() const noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  fnv(h, &ox_, 1);
  fnv(h, &oy_, 1);
  fnv(h, &motion_m2_, 1);
  fnv(h, elevation_m_.data(), elevation_m_.size());
  fnv(h, variance_m2_.data(), variance_m2_.size());
  fnv(h, motion_ref_m2_.data(), motion_ref_m2_.size());
  fnv(h, observations_.data(), observations_.size());
  fnv(h, stamp_ns_.data(), stamp_ns_.size());
  fnv(h, evidence_.data(), evidence_.size());
  fnv(h, evidence_stamp_ns_.data(), evidence_stamp_ns_.size());
  fnv(h, slope_rad_.data(), slope_rad_.size());
  fnv(h, roughness_m_.data(), roughness_m_.size());
  fnv(h, step_m_.data(), step_m_.size());
  fnv(h, score_.data(), score_.size());
  fnv(h, negotiability_.data(), negotiability_.size());
  fnv(h, terrain_.data(), terrain_.size());
  return h;
}

std::int32_t TerrainMap::cell_of(float v_m) const noexcept {
  const float c = std::floor(v_m / config_.cell_m);
  // Far outside any window: clamp so the cast is defined (in_window then refuses it).
  return static_cast<std::int32_t>(std::clamp(c, -1.0e9F, 1.0e9F));
}

bool TerrainMap::in_window(std::int32_t cx, std::int32_t cy) const noexcept {
  return placed_ && cx >= ox_ && cx < ox_ + n_ && cy >= oy_ && cy < oy_ + n_;
}

std::size_t TerrainMap::index(std::int32_t cx, std::int32_t cy) const noexcept {
  const auto mx = static_cast<std::size_t>(((cx % n_) + n_) % n_);
  const auto my = static_cast<std::size_t>(((cy % n_) + n_) % n_);
  return my * static_cast<std::size_t>(n_) + mx;
}

float TerrainMap::effective_variance(std::size_t i) const noexcept {
  return variance_m2_[i] + static_cast<float>(motion_m2_ - motion_ref_m2_[i]);
}

bool TerrainMap::known(std::size_t i) const noexcept {
  return observations_[i] > 0 && effective_variance(i) <= config_.max_sigma_m * config_.max_sigma_m;
}

float TerrainMap::fade(Nanoseconds from_ns, Nanoseconds to_ns) const noexcept {
  if (to_ns <= from_ns || config_.evidence_half_life_s <= 0.0F) return 1.0F;
  const double dt_s = static_cast<double>(to_ns - from_ns) * 1e-9;
  return static_cast<float>(std::exp2(-dt_s / static_cast<double>(config_.evidence_half_life_s)));
}

void TerrainMap::move_to(const Eigen::Vector3f& robot_position_m) noexcept {
  if (!robot_position_m.allFinite()) return;
  const std::int32_t nx = cell_of(robot_position_m.x()) - n_ / 2;
  const std::int32_t ny = cell_of(robot_position_m.y()) - n_ / 2;
  if (!placed_) {
    set_origin(nx, ny);
    placed_ = true;
    last_position_m_ = robot_position_m;
    return;
  }
  // Old estimates count less the farther the robot has walked since (odometry drifts):
  // a random walk in height, variance linear in distance.
  motion_m2_ += static_cast<double>(config_.motion_variance_m2_per_m) *
                static_cast<double>((robot_position_m - last_position_m_).norm());
  last_position_m_ = robot_position_m;
  if (nx == ox_ && ny == oy_) return;
  ++counts_.window_moves;
  const std::int64_t dx = std::int64_t{nx} - ox_, dy = std::int64_t{ny} - oy_;
  if (std::abs(dx) >= n_ || std::abs(dy) >= n_) {
    for (std::size_t i = 0; i < elevation_m_.size(); ++i) clear_cell(i);
  } else {
    // The columns and rows that enter the window reuse the storage of those that leave:
    // clear them, and nothing else moves.
    const std::int32_t c0 = dx > 0 ? ox_ + n_ : nx, c1 = dx > 0 ? nx + n_ : ox_;
    for (std::int32_t cx = c0; cx < c1; ++cx)
      for (int r = 0; r < n_; ++r) clear_cell(index(cx, r));
    const std::int32_t r0 = dy > 0 ? oy_ + n_ : ny, r1 = dy > 0 ? ny + n_ : oy_;
    for (std::int32_t cy = r0; cy < r1; ++cy)
      for (int c = 0; c < n_; ++c) clear_cell(index(c, cy));
  }
  set_origin(nx, ny);
}

void TerrainMap::set_origin(std::int32_t ox, std::int32_t oy) noexcept {
  ox_ = ox;
  oy_ = oy;
  bx_ = ((ox % n_) + n_) % n_;
  by_ = ((oy % n_) + n_) % n_;
}

bool TerrainMap::fuse_point(std::size_t i, float z_m, float var_m2, Nanoseconds stamp_ns) noexcept {
  const float floor_m2 = config_.min_variance_m2;
  auto take = [&](float h, float v) {
    elevation_m_[i] = h;
    variance_m2_[i] = std::max(v, floor_m2);
    motion_ref_m2_[i] = motion_m2_;
    ++observations_[i];
    stamp_ns_[i] = std::max(stamp_ns_[i], stamp_ns);
    scan_id_[i] = scan_;
  };
  if (observations_[i] == 0) {
    take(z_m, var_m2);
    ++counts_.initialised;
    return true;
  }
  const float h = elevation_m_[i];
  const float v = effective_variance(i);
  const float d = std::abs(z_m - h) / std::sqrt(v + var_m2);
  if (d <= config_.gate_mahalanobis) {
    // The 1D Kalman update: the gain is the cell's share of the total variance.
    const float k = v / (v + var_m2);
    take(h + k * (z_m - h), v * var_m2 / (v + var_m2));
    ++counts_.fused;
    return true;
  }
  const bool same_scan = scan_id_[i] == scan_;
  if (z_m > h) {
    if (same_scan) {
      // One scan sees two heights in a cell: a kerb's face or a rock's flank. The top
      // surface is what a foot lands on, so it wins (as in elevation_mapping).
      take(z_m, var_m2);
      ++counts_.replaced_above;
      return true;
    }
    ++counts_.rejected_above;
  } else {
    if (same_scan) {
      ++counts_.ignored_below;  // under the top this scan already saw: not the surface
      return false;
    }
    ++counts_.rejected_below;
  }
  // Far from an older estimate: an outlier, or the world changed. Reject the point but
  // make the cell less certain, so a change that persists opens the gate within a point
  // or two while a lone outlier only widens it once.
  variance_m2_[i] = v + config_.rejected_noise_m2;
  motion_ref_m2_[i] = motion_m2_;
  return false;
}

void TerrainMap::add_scan(const ScanInput& scan) noexcept {
  if (scan.cloud == nullptr) return;
  if (!placed_) move_to(scan.odom_from_robot.translation());
  ++scan_;
  const PointCloud& c = *scan.cloud;
  const Eigen::Isometry3f& t = scan.odom_from_robot;
  PointGeometry g;
  g.sensor_origin_m = t * scan.sensor_origin_robot_m;
  g.tilt_axis = t.linear() * scan.tilt_axis_robot;
  g.tilt_pivot_m = t * scan.tilt_pivot_robot_m;
  g.robot_origin_m = t.translation();
  for (std::size_t k = 0; k < c.size(); ++k) {
    ++counts_.points;
    g.point_m = t * Eigen::Vector3f(c.x_m[k], c.y_m[k], c.z_m[k]);
    if (!g.point_m.allFinite()) {
      ++counts_.invalid;
      continue;
    }
    const std::int32_t cx = cell_of(g.point_m.x()), cy = cell_of(g.point_m.y());
    if (!in_window(cx, cy)) {
      ++counts_.out_of_window;
      continue;
    }
    const std::size_t i = index(cx, cy);
    const float var = point_height_variance(config_.noise, scan.pose_covariance, g);
    if (!fuse_point(i, g.point_m.z(), var, c.stamp_ns[k])) continue;
    if (scan.labels == nullptr) continue;
    const TerrainClass label = scan.labels[k];
    if (label == TerrainClass::unknown) continue;  // no evidence, not a vote
    if (static_cast<std::size_t>(label) >= kTerrainClassCount) {
      ++counts_.invalid_label;
      continue;
    }
    float p[4] = {0.0F, 0.0F, 0.0F, 0.0F};
    p[static_cast<std::size_t>(label) - 1] = 1.0F;
    const float w = scan.confidence != nullptr ? std::clamp(scan.confidence[k], 0.0F, 1.0F) : 1.0F;
    if (std::isfinite(w)) add_evidence(i, p, w, c.stamp_ns[k]);
  }
}

void TerrainMap::update_geometry() noexcept {
  derive_shape();
  classify_cells();
  check_gaps();
}

void TerrainMap::derive_shape() noexcept {
  // Gather the known heights into window-ordered arrays with a border of pad_ cells, so the
  // neighbourhood sums need no bounds checks and no modulo: window_h_ (NaN when unknown,
  // for max/min and the gap check), hz_ (0 when unknown) and mask_ (1 when known). Heights
  // are relative to the robot's (small numbers keep the float sums exact enough).
  const int side = n_ + 2 * pad_;
  const float z_ref = last_position_m_.z();
  for (int wy = 0; wy < n_; ++wy) {
    const auto row = static_cast<std::size_t>((wy + pad_) * side + pad_);
    for (int wx = 0; wx < n_; ++wx) {
      const std::size_t i = window_index(wx, wy);
      const bool k = known(i);
      const float h = elevation_m_[i] - z_ref;
      const auto j = row + static_cast<std::size_t>(wx);
      window_h_[j] = k ? h : kNaN;
      hz_[j] = k ? h : 0.0F;
      mask_[j] = k ? 1.0F : 0.0F;
    }
  }
  // Plane fit z = a + b x + c y and max - min over the (2r+1)^2 square around each cell,
  // by separable sums: a horizontal pass per padded row (kept in a ring of 2r+1 rows), then
  // a vertical pass per output row; both are plain loops over x the compiler vectorises.
  // O(cells x r) instead of O(cells x r^2).
  const int r = pad_;
  const int taps = 2 * r + 1;
  const auto nn = static_cast<std::size_t>(n_);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  auto ring = [&](std::size_t q, int padded_row) {
    return &shape_rows_[(static_cast<std::size_t>(padded_row % taps) * kShapeSums + q) * nn];
  };
  auto horizontal = [&](int padded_row) {
    const auto base = static_cast<std::size_t>(padded_row * side + pad_);
    float* __restrict m0 = ring(0, padded_row);
    float* __restrict m1 = ring(1, padded_row);
    float* __restrict m2 = ring(2, padded_row);
    float* __restrict z0 = ring(3, padded_row);
    float* __restrict z1 = ring(4, padded_row);
    float* __restrict zz = ring(5, padded_row);
    float* __restrict hi = ring(6, padded_row);
    float* __restrict lo = ring(7, padded_row);
    std::fill_n(ring(0, padded_row), 6 * nn, 0.0F);  // m0 .. zz are contiguous
    std::fill_n(hi, nn, -kInf);
    std::fill_n(lo, nn, kInf);
    for (int dx = -r; dx <= r; ++dx) {
      const auto fx = static_cast<float>(dx);
      const float* __restrict mk = &mask_[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(base) + dx)];
      const float* __restrict zk = &hz_[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(base) + dx)];
      const float* __restrict hk =
          &window_h_[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(base) + dx)];
      for (std::size_t x = 0; x < nn; ++x) {
        m0[x] += mk[x];
        m1[x] += fx * mk[x];
        m2[x] += fx * fx * mk[x];
        z0[x] += zk[x];
        z1[x] += fx * zk[x];
        zz[x] += zk[x] * zk[x];
        hi[x] = std::max(hi[x], hk[x]);  // NaN (unknown) as the second argument is ignored
        lo[x] = std::min(lo[x], hk[x]);
      }
    }
  };
  enum : std::size_t { kN, kSx, kSy, kSxx, kSxy, kSyy, kSz, kSxz, kSyz, kSzz, kHi, kLo, kAcc };
  auto acc = [&](std::size_t q) { return &shape_acc_[q * nn]; };
  for (int pr = 0; pr < taps - 1; ++pr) horizontal(pr);
  const float cell = config_.cell_m;
  const float full = static_cast<float>(taps * taps);
  const float gap_depth = config_.ability.gap_depth_m;
  for (int wy = 0; wy < n_; ++wy) {
    horizontal(wy + taps - 1);  // the ring now holds padded rows wy .. wy + 2r
    std::fill_n(acc(0), kHi * nn, 0.0F);
    std::fill_n(acc(kHi), nn, -kInf);
    std::fill_n(acc(kLo), nn, kInf);
    for (int dy = -r; dy <= r; ++dy) {
      const int pr = wy + pad_ + dy;
      const auto fy = static_cast<float>(dy);
      // __restrict: the rows never overlap; without it the compiler assumes they might and
      // keeps the loop scalar.
      const float* __restrict m0 = ring(0, pr), * __restrict m1 = ring(1, pr), * __restrict m2 = ring(2, pr), * __restrict z0 = ring(3, pr), * __restrict z1 = ring(4, pr), * __restrict zz = ring(5, pr), * __restrict hi = ring(6, pr), * __restrict lo = ring(7, pr);
      float* __restrict n = acc(kN), * __restrict sx = acc(kSx), * __restrict sy = acc(kSy), * __restrict sxx = acc(kSxx), * __restrict sxy = acc(kSxy), * __restrict syy = acc(kSyy), * __restrict sz = acc(kSz), * __restrict sxz = acc(kSxz), * __restrict syz = acc(kSyz), * __restrict szz = acc(kSzz), * __restrict mx = acc(kHi), * __restrict mn = acc(kLo);
      for (std::size_t x = 0; x < nn; ++x) {
        n[x] += m0[x];
        sx[x] += m1[x];
        sy[x] += fy * m0[x];
        sxx[x] += m2[x];
        sxy[x] += fy * m1[x];
        syy[x] += fy * fy * m0[x];
        sz[x] += z0[x];
        sxz[x] += z1[x];
        syz[x] += fy * z0[x];
        szz[x] += zz[x];
        mx[x] = std::max(mx[x], hi[x]);
        mn[x] = std::min(mn[x], lo[x]);
      }
    }
    const float* hrow = &window_h_[static_cast<std::size_t>((wy + pad_) * side + pad_)];
    std::uint8_t* edge = &hole_edge_[static_cast<std::size_t>(wy) * nn];
    for (int wx = 0; wx < n_; ++wx) {
      const std::size_t i = window_index(wx, wy);
      const auto x = static_cast<std::size_t>(wx);
      const float hc = hrow[wx];
      if (std::isnan(hc)) {
        slope_rad_[i] = roughness_m_[i] = step_m_[i] = kNaN;
        edge[x] = 0;
        continue;
      }
      const float n = acc(kN)[x], sx = acc(kSx)[x], sy = acc(kSy)[x], sz = acc(kSz)[x];
      step_m_[i] = acc(kHi)[x] - acc(kLo)[x];
      // Where a hole may start (an unknown cell or a drop of gap_depth_m within the
      // square): the gap check walks only from these.
      edge[x] = (n < full || step_m_[i] > gap_depth) ? 1 : 0;
      // Heights relative to the centre cell for the fit.
      const float szc = sz - n * hc;
      const float sxzc = acc(kSxz)[x] - hc * sx, syzc = acc(kSyz)[x] - hc * sy;
      const float szzc = acc(kSzz)[x] - 2.0F * hc * sz + n * hc * hc;
      Eigen::Matrix3f a;
      a << n, sx, sy, sx, acc(kSxx)[x], acc(kSxy)[x], sy, acc(kSxy)[x], acc(kSyy)[x];
      const float det = a.determinant();
      if (n < static_cast<float>(config_.min_plane_cells) || det < 1e-3F) {
        slope_rad_[i] = roughness_m_[i] = kNaN;  // too few cells, or all on one line
        continue;
      }
      const Eigen::Vector3f rhs(szc, sxzc, syzc);
      const Eigen::Vector3f coef = a.inverse() * rhs;
      const float gx = coef[1] / cell, gy = coef[2] / cell;  // metres per metre
      // acos(n_z) of the plane's unit normal (-gx, -gy, 1) / |.| = atan(|gradient|).
      slope_rad_[i] = std::atan(std::sqrt(gx * gx + gy * gy));
      // Residual sum of squares of a least-squares fit: z'z - coef' X'z.
      const float rss = std::max(0.0F, szzc - coef.dot(rhs));
      roughness_m_[i] = std::sqrt(rss / n);
    }
  }
}

void TerrainMap::classify_cells() noexcept {
  const RobotAbility& ab = config_.ability;
  for (std::size_t i = 0; i < negotiability_.size(); ++i) {
    if (!known(i) || std::isnan(step_m_[i]) || std::isnan(slope_rad_[i])) {
      negotiability_[i] = Negotiability::unknown;  // never free
      score_[i] = 0.0F;
      continue;
    }
    // traversability_estimation's scores, s = 1 - x / x_crit.
    const float s_step = 1.0F - step_m_[i] / ab.max_step_m;
    const float s_slope = 1.0F - slope_rad_[i] / ab.max_slope_rad;
    const float s_rough = 1.0F - roughness_m_[i] / ab.max_roughness_m;
    Negotiability out = Negotiability::free;
    float s = 0.0F;
    if (s_step < ab.free_min_score) {
      // A step: a plane fitted across its edge has a meaningless slope and roughness, so
      // the step alone decides (climbable with the high-step gait, or not).
      s = s_step;
      out = s_step <= 0.0F ? Negotiability::obstacle : Negotiability::rough;
    } else {
      s = std::min({s_step, s_slope, s_rough});
      out = s <= 0.0F               ? Negotiability::obstacle
            : s < ab.free_min_score ? Negotiability::rough
                                    : Negotiability::free;
    }
    negotiability_[i] = out;
    score_[i] = std::clamp(s, 0.0F, 1.0F);
  }
}

void TerrainMap::check_gaps() noexcept {
  // From each known cell, walk outwards in 8 directions over "hole" cells: unknown, or
  // lower than the start by more than gap_depth_m. The walk ends at
  //  - a cell back near the start's level (within gap_depth_m / 2): the hole is closed;
  //    wider than max_gap_m it cannot be stepped over: a gap;
  //  - a cell in between (lower by gap_depth_m / 2 .. gap_depth_m): a ledge, the ground
  //    steps down and goes on; the step rule judges it, not a gap;
  //  - gap_close_radius_m or the window's edge (open): not a gap. A seen drop deeper than
  //    max_step_m is an obstacle at its edge by the step rule already; a run of unknown
  //    cells that does not close is the edge of what the laser has seen, and stays
  //    unknown (never free).
  // The half-depth band keeps a kerb exactly gap_depth_m high from flickering into a gap
  // with the noise of its lower side.
  const RobotAbility& ab = config_.ability;
  const int side = n_ + 2 * pad_;
  static constexpr std::array<std::array<int, 2>, 8> kDirs = {
      {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}}};
  auto height = [&](int wx, int wy) {
    return window_h_[static_cast<std::size_t>((wy + pad_) * side + wx + pad_)];
  };
  for (int wy = 0; wy < n_; ++wy) {
    for (int wx = 0; wx < n_; ++wx) {
      if (hole_edge_[static_cast<std::size_t>(wy * n_ + wx)] == 0) continue;  // no hole can start here
      const float hc = height(wx, wy);
      if (std::isnan(hc)) continue;
      const float hole_below = hc - ab.gap_depth_m;
      const float level_above = hc - 0.5F * ab.gap_depth_m;
      for (const auto& d : kDirs) {
        const int x1 = wx + d[0], y1 = wy + d[1];
        if (x1 < 0 || y1 < 0 || x1 >= n_ || y1 >= n_) continue;
        const float h1 = height(x1, y1);
        if (!std::isnan(h1) && h1 >= hole_below) continue;  // no hole starts here
        const float len_m = config_.cell_m * ((d[0] != 0 && d[1] != 0) ? std::numbers::sqrt2_v<float> : 1.0F);
        const int steps = std::max(1, static_cast<int>(std::floor(ab.gap_close_radius_m / len_m + 1e-4F)));
        int j = 1;
        enum class End : std::uint8_t { open, closed, ledge } end = End::open;  // open: ran out
        for (; j <= steps; ++j) {
          const int x = wx + j * d[0], y = wy + j * d[1];
          if (x < 0 || y < 0 || x >= n_ || y >= n_) break;
          const float h = height(x, y);
          if (std::isnan(h)) continue;
          if (h >= level_above) {
            end = End::closed;
            break;
          }
          if (h >= hole_below) {
            end = End::ledge;
            break;
          }
        }
        const int hole_cells = j - 1;
        if (end != End::closed || static_cast<float>(hole_cells) * len_m <= ab.max_gap_m) continue;
        for (int k = 1; k <= hole_cells; ++k)
          negotiability_[window_index(wx + k * d[0], wy + k * d[1])] = Negotiability::gap;
      }
    }
  }
}

int TerrainMap::spatial_step(Nanoseconds now_ns) noexcept {
  return spatial_step(now_ns, config_.crf);
}

int TerrainMap::spatial_step(Nanoseconds now_ns, const CrfParams& params) noexcept {
  // The feature term of each cell is -log of its Dirichlet posterior mean, from the
  // evidence faded to now; cells with too little evidence are not nodes.
  const float prior = config_.evidence_prior;
  for (int wy = 0; wy < n_; ++wy) {
    for (int wx = 0; wx < n_; ++wx) {
      const std::size_t i = window_index(wx, wy);
      const int node = wy * n_ + wx;
      const float* ev = &evidence_[i * 4];
      const float total = ev[0] + ev[1] + ev[2] + ev[3];
      const float f = total > 0.0F ? fade(evidence_stamp_ns_[i], now_ns) : 0.0F;
      if (total * f < config_.min_evidence) {
        crf_.set_active(node, false);
        continue;
      }
      crf_.set_active(node, true);
      float* u = crf_.unary(node);
      const float log_den = std::log(total * f + 4.0F * prior);
      for (int k = 0; k < kCrfLabels; ++k) u[k] = log_den - std::log(ev[k] * f + prior);
    }
  }
  crf_.init_from_unary();
  const int sweeps = crf_.solve(params);
  for (int wy = 0; wy < n_; ++wy) {
    for (int wx = 0; wx < n_; ++wx) {
      const std::uint8_t l = crf_.label(wy * n_ + wx);
      terrain_[window_index(wx, wy)] =
          l == kCrfNoLabel ? TerrainClass::unknown : static_cast<TerrainClass>(l + 1);
    }
  }
  // The recomputed probabilities are read from the CRF as it is now (at()), for the
  // cells a reader asks for: the solve's window and parameters are kept for that.
  step_ox_ = ox_;
  step_oy_ = oy_;
  step_params_ = params;
  stepped_ = true;
  return sweeps;
}

double TerrainMap::spatial_energy() const noexcept {
  return stepped_ ? crf_.energy(step_params_) : 0.0;
}

CellView TerrainMap::at(float x_m, float y_m, Nanoseconds now_ns) const noexcept {
  CellView v;
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return v;
  const std::int32_t cx = cell_of(x_m), cy = cell_of(y_m);
  if (!in_window(cx, cy)) return v;
  const std::size_t i = index(cx, cy);
  v.in_window = true;
  v.observed = observations_[i] > 0;
  v.elevation_m = elevation_m_[i];
  v.variance_m2 = v.observed ? effective_variance(i) : 0.0F;
  v.observations = observations_[i];
  v.stamp_ns = stamp_ns_[i];
  const float f = fade(evidence_stamp_ns_[i], now_ns);
  for (std::size_t k = 0; k < 4; ++k) {
    v.evidence[k] = evidence_[i * 4 + k] * f;
  }
  v.slope_rad = slope_rad_[i];
  v.roughness_m = roughness_m_[i];
  v.step_m = step_m_[i];
  v.score = score_[i];
  v.negotiability = negotiability_[i];
  v.terrain = terrain_[i];
  if (stepped_ && v.terrain != TerrainClass::unknown) {
    // The cell's place in the CRF of the last spatial step (a labelled cell has not left
    // the window since: leaving clears its label).
    const std::int64_t wx = std::int64_t{cx} - step_ox_, wy = std::int64_t{cy} - step_oy_;
    if (wx >= 0 && wy >= 0 && wx < n_ && wy < n_)
      crf_.conditional(static_cast<int>(wy) * n_ + static_cast<int>(wx), step_params_, v.probability.data());
  }
  return v;
}

Negotiability TerrainMap::negotiability_at(float x_m, float y_m) const noexcept {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return Negotiability::unknown;
  const std::int32_t cx = cell_of(x_m), cy = cell_of(y_m);
  if (!in_window(cx, cy)) return Negotiability::unknown;
  return negotiability_[index(cx, cy)];
}

void TerrainMap::add_evidence(std::size_t i, const float* p, float weight, Nanoseconds stamp_ns) noexcept {
  const float f = fade(evidence_stamp_ns_[i], stamp_ns);
  for (std::size_t k = 0; k < 4; ++k) evidence_[i * 4 + k] = evidence_[i * 4 + k] * f + weight * p[k];
  evidence_stamp_ns_[i] = std::max(evidence_stamp_ns_[i], stamp_ns);
  ++counts_.class_evidence;
}

void TerrainMap::add_class_evidence(float x_m, float y_m, const std::array<float, 4>& p, float weight,
                                    Nanoseconds stamp_ns) noexcept {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(weight)) {
    ++counts_.invalid;
    return;
  }
  const std::int32_t cx = cell_of(x_m), cy = cell_of(y_m);
  if (!in_window(cx, cy)) {
    ++counts_.out_of_window;
    return;
  }
  std::array<float, 4> q{};
  for (std::size_t k = 0; k < 4; ++k) q[k] = std::isfinite(p[k]) ? std::max(p[k], 0.0F) : 0.0F;
  add_evidence(index(cx, cy), q.data(), std::clamp(weight, 0.0F, 1.0F), stamp_ns);
}

}  // namespace footing::mapping
