#include "footing/obstacles/ground_plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace footing::obstacles {

float Plane::tilt_rad() const noexcept { return std::acos(std::clamp(normal.z(), -1.0F, 1.0F)); }

// Sums of a least-squares plane fit, in double: a sweep's 25,000 squared coordinates of a
// few metres lose the centimetres of the covariance in float.
struct GroundEstimator::Sums {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;

  void add(float px, float py, float pz) noexcept {
    const auto dx = static_cast<double>(px), dy = static_cast<double>(py), dz = static_cast<double>(pz);
    n += 1.0; x += dx; y += dy; z += dz;
    xx += dx * dx; xy += dx * dy; xz += dx * dz; yy += dy * dy; yz += dy * dz; zz += dz * dz;
  }
  void load(const double* s) noexcept {
    n = s[0]; x = s[1]; y = s[2]; z = s[3]; xx = s[4]; xy = s[5]; xz = s[6]; yy = s[7]; yz = s[8]; zz = s[9];
  }
  void store(double* s) const noexcept {
    s[0] = n; s[1] = x; s[2] = y; s[3] = z; s[4] = xx; s[5] = xy; s[6] = xz; s[7] = yy; s[8] = yz; s[9] = zz;
  }
  // The plane through the centroid normal to the direction of least variance; nullopt
  // with fewer than 3 points or when the points are (nearly) on a line.
  [[nodiscard]] std::optional<Plane> plane() const noexcept {
    if (n < 3.0) return std::nullopt;
    const Eigen::Vector3d c(x / n, y / n, z / n);
    Eigen::Matrix3d cov;
    cov(0, 0) = xx / n - c.x() * c.x();
    cov(0, 1) = cov(1, 0) = xy / n - c.x() * c.y();
    cov(0, 2) = cov(2, 0) = xz / n - c.x() * c.z();
    cov(1, 1) = yy / n - c.y() * c.y();
    cov(1, 2) = cov(2, 1) = yz / n - c.y() * c.z();
    cov(2, 2) = zz / n - c.z() * c.z();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);  // fixed size: no allocation
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    if (!(ev(1) > 1e-12)) return std::nullopt;  // a line or a point, not a plane
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.z() < 0.0) normal = -normal;
    Plane p;
    p.normal = normal.cast<float>().normalized();
    p.offset_m = static_cast<float>(-normal.dot(c));
    return p;
  }
};

GroundEstimator::GroundEstimator(const GroundConfig& config)
    : config_(config),
      label_(config.max_points, GroundLabel::unknown),
      height_(config.max_points, std::numeric_limits<float>::quiet_NaN()),
      sample_x_(config.hypothesis_points),
      sample_y_(config.hypothesis_points),
      sample_z_(config.hypothesis_points),
      rng_state_(config.seed) {
  const LocalPlaneConfig& l = config.local;
  if (l.enabled && l.patch_m > 0.0F && l.x_max_m > l.x_min_m && l.y_max_m > l.y_min_m) {
    patches_x_ = static_cast<int>(std::ceil((l.x_max_m - l.x_min_m) / l.patch_m));
    patches_y_ = static_cast<int>(std::ceil((l.y_max_m - l.y_min_m) / l.patch_m));
    const auto cells = static_cast<std::size_t>(patches_x_) * static_cast<std::size_t>(patches_y_);
    patch_plane_.resize(cells);
    patch_sums_.resize(cells * 10U);
    patch_of_point_.resize(config.max_points, -1);
  }
}

std::span<const GroundLabel> GroundEstimator::labels() const noexcept {
  return {label_.data(), points_};
}

std::span<const float> GroundEstimator::height_m() const noexcept {
  return {height_.data(), points_};
}

std::optional<Plane> GroundEstimator::seed_plane() const noexcept {
  if (!have_seed_) return std::nullopt;
  return seed_;
}

void GroundEstimator::set_seed(const Plane& plane, float inlier_fraction) noexcept {
  seed_ = plane;
  seed_fraction_ = inlier_fraction;
  have_seed_ = true;
}

void GroundEstimator::reset() noexcept {
  have_seed_ = false;
  seed_fraction_ = 0.0F;
  rng_state_ = config_.seed;
}

bool GroundEstimator::config_valid() const noexcept {
  const GroundConfig& c = config_;
  const auto fraction = [](float f) { return f > 0.0F && f <= 1.0F; };
  if (!(c.inlier_band_m > 0.0F) || !fraction(c.min_inlier_fraction) || !(c.seed_relative_fraction >= 0.0F) ||
      c.max_iterations == 0 || c.refinements == 0 || c.hypothesis_points < 3 || !fraction(c.confidence) ||
      !(c.max_tilt_rad > 0.0F))
    return false;
  if (c.local.enabled && (patches_x_ <= 0 || patches_y_ <= 0 || !(c.local.capture_band_m > 0.0F)))
    return false;
  return true;
}

// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast and the same on every platform.
std::uint64_t GroundEstimator::next_random() noexcept {
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

std::size_t GroundEstimator::label_all(const PointCloud& cloud, const Plane& plane) noexcept {
  const float band = config_.inlier_band_m;
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.offset_m;
  const float* x = cloud.x_m.data();
  const float* y = cloud.y_m.data();
  const float* z = cloud.z_m.data();
  float* h = height_.data();
  GroundLabel* label = label_.data();
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < points_; ++i) {
    const float hi = nx * x[i] + ny * y[i] + nz * z[i] + d;
    h[i] = hi;
    const bool in = std::fabs(hi) <= band;
    label[i] = in ? GroundLabel::ground : GroundLabel::obstacle;
    inliers += in ? 1U : 0U;
  }
  return inliers;
}

std::optional<Plane> GroundEstimator::refit(const PointCloud& cloud) const noexcept {
  Sums s;
  for (std::size_t i = 0; i < points_; ++i)
    if (label_[i] == GroundLabel::ground) s.add(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
  auto p = s.plane();
  if (p && p->tilt_rad() > config_.max_tilt_rad) return std::nullopt;
  return p;
}

std::optional<Plane> GroundEstimator::ransac(const PointCloud& cloud, std::uint32_t& iterations) noexcept {
  // An evenly spread subset: the scan order puts neighbours together, so a stride samples
  // every part of the sweep.
  const std::size_t m = std::min(config_.hypothesis_points, points_);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k * points_ / m;
    sample_x_[k] = cloud.x_m[i];
    sample_y_[k] = cloud.y_m[i];
    sample_z_[k] = cloud.z_m[i];
  }
  const float band = config_.inlier_band_m;
  const float min_up = std::cos(config_.max_tilt_rad);
  const auto draw = [&]() noexcept {
    return static_cast<std::size_t>(((next_random() >> 32U) * static_cast<std::uint64_t>(m)) >> 32U);
  };
  const double log_miss = std::log(1.0 - static_cast<double>(config_.confidence));
  std::size_t best = 0;
  Plane best_plane;
  std::uint32_t needed = config_.max_iterations;
  std::uint32_t it = 0;
  for (; it < needed; ++it) {
    const std::size_t a = draw(), b = draw(), c = draw();
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3f pa(sample_x_[a], sample_y_[a], sample_z_[a]);
    const Eigen::Vector3f pb(sample_x_[b], sample_y_[b], sample_z_[b]);
    const Eigen::Vector3f pc(sample_x_[c], sample_y_[c], sample_z_[c]);
    Eigen::Vector3f n = (pb - pa).cross(pc - pa);
    const float len = n.norm();
    if (!(len > 1e-6F)) continue;
    n /= len;
    if (n.z() < 0.0F) n = -n;
    if (n.z() < min_up) continue;  // too steep to be ground
    const float d = -n.dot(pa);
    const float nx = n.x(), ny = n.y(), nz = n.z();
    std::size_t count = 0;
    for (std::size_t k = 0; k < m; ++k)
      count += std::fabs(nx * sample_x_[k] + ny * sample_y_[k] + nz * sample_z_[k] + d) <= band ? 1U : 0U;
    if (count > best) {
      best = count;
      best_plane.normal = n;
      best_plane.offset_m = d;
      const double w = static_cast<double>(count) / static_cast<double>(m);
      const double miss = 1.0 - w * w * w;
      if (miss <= 0.0) {
        needed = it + 1;
      } else {
        const double k_needed = std::ceil(log_miss / std::log(miss));
        if (k_needed < static_cast<double>(needed)) needed = static_cast<std::uint32_t>(std::max(k_needed, 1.0));
      }
    }
  }
  iterations = it;
  if (best < 3) return std::nullopt;
  return best_plane;
}

std::uint32_t GroundEstimator::local_planes(const PointCloud& cloud, const Plane& global) noexcept {
  const LocalPlaneConfig& l = config_.local;
  std::fill(patch_sums_.begin(), patch_sums_.end(), 0.0);
  for (std::size_t i = 0; i < points_; ++i) {
    const float fx = (cloud.x_m[i] - l.x_min_m) / l.patch_m;
    const float fy = (cloud.y_m[i] - l.y_min_m) / l.patch_m;
    std::int32_t p = -1;
    if (fx >= 0.0F && fy >= 0.0F && fx < static_cast<float>(patches_x_) && fy < static_cast<float>(patches_y_)) {
      const auto px = std::min(static_cast<int>(fx), patches_x_ - 1), py = std::min(static_cast<int>(fy), patches_y_ - 1);
      p = py * patches_x_ + px;
    }
    patch_of_point_[i] = p;
    if (p >= 0 && std::fabs(height_[i]) <= l.capture_band_m) {
      Sums s;
      double* at = patch_sums_.data() + static_cast<std::size_t>(p) * 10U;
      s.load(at);
      s.add(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
      s.store(at);
    }
  }
  std::uint32_t own = 0;
  for (std::size_t p = 0; p < patch_plane_.size(); ++p) {
    Sums s;
    s.load(patch_sums_.data() + p * 10U);
    patch_plane_[p] = global;
    if (s.n < static_cast<double>(std::max<std::size_t>(l.min_points, 3))) continue;
    const auto local = s.plane();
    if (!local) continue;
    const float cos_between = std::clamp(local->normal.dot(global.normal), -1.0F, 1.0F);
    if (std::acos(cos_between) > l.max_tilt_vs_global_rad) continue;
    patch_plane_[p] = *local;
    ++own;
  }
  const float band = config_.inlier_band_m;
  for (std::size_t i = 0; i < points_; ++i) {
    const std::int32_t p = patch_of_point_[i];
    if (p < 0) continue;
    const float h = patch_plane_[static_cast<std::size_t>(p)].height_m(cloud.x_m[i], cloud.y_m[i], cloud.z_m[i]);
    height_[i] = h;
    label_[i] = std::fabs(h) <= band ? GroundLabel::ground : GroundLabel::obstacle;
  }
  return own;
}

Result<GroundFit> GroundEstimator::estimate(const PointCloud& cloud) noexcept {
  counters_.sweeps.increment();
  if (!config_valid()) return fail(Error::invalid_argument);
  if (cloud.size() > config_.max_points) {
    counters_.capacity_exceeded.increment();
    return fail(Error::capacity_exceeded);
  }
  points_ = cloud.size();
  const auto refuse = [this]() noexcept {
    std::fill_n(label_.begin(), points_, GroundLabel::unknown);
    std::fill_n(height_.begin(), points_, std::numeric_limits<float>::quiet_NaN());
  };
  if (points_ < std::max<std::size_t>(config_.min_points, 3)) {
    counters_.refused_too_few_points.increment();
    refuse();
    return fail(Error::out_of_range);
  }
  const auto fraction = [this](std::size_t inliers) noexcept {
    return static_cast<float>(inliers) / static_cast<float>(points_);
  };

  GroundFit fit;
  fit.points = points_;
  bool accepted = false;
  std::size_t inliers = 0;
  if (have_seed_) {
    (void)label_all(cloud, seed_);
    if (const auto refined = refit(cloud)) {
      inliers = label_all(cloud, *refined);
      const float needed = std::max(config_.min_inlier_fraction, config_.seed_relative_fraction * seed_fraction_);
      if (fraction(inliers) >= needed) {
        accepted = true;
        fit.plane = *refined;
        fit.from_seed = true;
        counters_.seeded.increment();
      }
    }
    if (!accepted) counters_.seed_rejected.increment();
  }
  if (!accepted) {
    counters_.ransac.increment();
    if (const auto best = ransac(cloud, fit.iterations)) {
      Plane plane = *best;
      inliers = label_all(cloud, plane);
      for (std::uint32_t r = 0; r < config_.refinements; ++r) {
        const auto refined = refit(cloud);
        if (!refined) break;
        plane = *refined;
        inliers = label_all(cloud, plane);
      }
      if (fraction(inliers) >= config_.min_inlier_fraction) {
        accepted = true;
        fit.plane = plane;
      }
    }
  }
  if (!accepted) {
    counters_.refused_no_plane.increment();
    refuse();
    return fail(Error::out_of_range);
  }
  const float global_fraction = fraction(inliers);
  if (config_.local.enabled) {
    fit.local_planes = local_planes(cloud, fit.plane);
    inliers = static_cast<std::size_t>(
        std::count(label_.begin(), label_.begin() + static_cast<std::ptrdiff_t>(points_), GroundLabel::ground));
  }
  fit.inliers = inliers;
  fit.inlier_fraction = fraction(inliers);
  // The seed is the global plane and its own fraction (local planes are per sweep).
  set_seed(fit.plane, global_fraction);
  return fit;
}

}  // namespace footing::obstacles
