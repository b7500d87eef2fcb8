// Monte-Carlo localisation on a saved map (particle_filter.hpp; docs/localisation.md).
#include "footing/localisation/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>

namespace footing::localisation {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kUnknownOccupancy = 0.5F;
constexpr float kUniformClass = 0.25F;

std::unexpected<DetailedError> invalid(std::string message) {
  return fail(Error::invalid_argument, std::move(message));
}

float wrap(float a) noexcept {
  a = std::remainder(a, 2.0F * kPi);
  return a <= -kPi ? a + 2.0F * kPi : a;
}

bool finite_nonneg(float v) {
  return std::isfinite(v) && v >= 0.0F;
}

// The combined weight of (6.8)-(6.10) from the two sums. A term without cells (its mean
// is undefined) is left out and the other's factor renormalised: w = w_terrain alone when
// nothing occupied was seen (for 0 < kappa), nothing (-1: no information) when the only
// term with cells has factor 0, so kappa 0 and 1 use one term and only that one.
float combine(float kappa, float terrain_sum, std::size_t n_terrain, float height_sum, std::size_t n_occupied,
              WeightTerms* terms) noexcept {
  const float wt = n_terrain > 0 ? terrain_sum / float(n_terrain) : 0.0F;
  const float wh = n_occupied > 0 ? height_sum / float(n_occupied) : 0.0F;
  const float at = n_terrain > 0 ? kappa : 0.0F, ah = n_occupied > 0 ? 1.0F - kappa : 0.0F;
  const float w = at + ah > 0.0F ? (at * wt + ah * wh) / (at + ah) : -1.0F;
  if (terms != nullptr) *terms = WeightTerms{wt, wh, w, std::uint32_t(n_terrain), std::uint32_t(n_occupied)};
  return w;
}

}  // namespace

OdometryIncrement OdometryIncrement::between(const Eigen::Isometry3f& from,
                                             const Eigen::Isometry3f& to) noexcept {
  const Pose2 rel = pose2_of(from.inverse() * to);
  return OdometryIncrement{rel.x_m, rel.y_m, rel.yaw_rad};
}

Detailed<ParticleFilter> ParticleFilter::create(const SavedMap& map, const ParticleFilterConfig& c) {
  if (auto ok = check_saved_map(map); !ok) return std::unexpected(prefixed("saved map", ok.error()));
  if (c.particles == 0 || c.particles > 1000000)
    return invalid("particles " + std::to_string(c.particles) + " outside 1..1000000");
  if (c.max_observation_cells == 0 || c.max_observation_cells > 1000000) {
    return invalid("max_observation_cells " + std::to_string(c.max_observation_cells) +
                   " outside 1..1000000");
  }
  if (!(c.kappa >= 0.0F && c.kappa <= 1.0F))
    return invalid("kappa " + std::to_string(c.kappa) + " outside [0, 1]");
  if (!(std::isfinite(c.occupied_height_m) && c.occupied_height_m > 0.0F)) {
    return invalid("occupied_height_m " + std::to_string(c.occupied_height_m) + " must be finite and > 0");
  }
  if (!(std::isfinite(c.ground_window_m) && c.ground_window_m > 0.0F && c.ground_window_m <= 100.0F)) {
    return invalid("ground_window_m " + std::to_string(c.ground_window_m) + " outside (0, 100]");
  }
  if (!finite_nonneg(c.max_variance_m2)) return invalid("max_variance_m2 must be finite and >= 0");
  if (!(c.weight_exponent >= 0.01F && c.weight_exponent <= 1000.0F)) {
    return invalid("weight_exponent " + std::to_string(c.weight_exponent) + " outside [0.01, 1000]");
  }
  if (!(c.resample_ess_fraction >= 0.0F && c.resample_ess_fraction <= 1.0F)) {
    return invalid("resample_ess_fraction " + std::to_string(c.resample_ess_fraction) + " outside [0, 1]");
  }
  const OdometryNoise& n = c.noise;
  if (!(finite_nonneg(n.trans_per_m) && finite_nonneg(n.trans_per_rad) && finite_nonneg(n.rot_per_rad) &&
        finite_nonneg(n.rot_per_m))) {
    return invalid("odometry noise coefficients must be finite and >= 0");
  }
  ParticleFilter f;
  f.config_ = c;
  f.build_tables(map);
  const std::size_t np = c.particles, no = c.max_observation_cells;
  const float cx = float(map.origin_x_m) + 0.5F * float(map.width) * map.cell_m;
  const float cy = float(map.origin_y_m) + 0.5F * float(map.height) * map.cell_m;
  f.x_m_.assign(np, cx);
  f.y_m_.assign(np, cy);
  f.yaw_rad_.assign(np, 0.0F);
  f.weight_.assign(np, 1.0F / float(np));
  f.next_x_m_.assign(np, 0.0F);
  f.next_y_m_.assign(np, 0.0F);
  f.next_yaw_rad_.assign(np, 0.0F);
  f.tx_.assign(no, 0.0F);
  f.ty_.assign(no, 0.0F);
  f.tq_.assign(4 * no, 0.0F);
  f.hx_.assign(no, 0.0F);
  f.hy_.assign(no, 0.0F);
  f.cell_.assign(no, 0);
  f.rng_.seed(c.seed);
  return f;
}

void ParticleFilter::build_tables(const SavedMap& map) {
  origin_x_m_ = float(map.origin_x_m);
  origin_y_m_ = float(map.origin_y_m);
  inv_cell_ = 1.0F / map.cell_m;
  width_ = map.width;
  padded_width_ = map.width + 2;
  width_f_ = float(map.width);
  height_f_ = float(map.height);
  const std::size_t n = map.cells();
  // The tables have a border of one cell of no information all round: a point off the map
  // is clamped onto it, so a lookup needs no branch.
  const std::size_t padded = std::size_t(padded_width_) * (map.height + 2);
  probability_.assign(4 * padded, kUniformClass);
  for (std::size_t i = 0; i < n; ++i) {
    if ((map.flags[i] & kCellLabelled) != 0)
      std::copy(map.probability[i].begin(), map.probability[i].end(), &probability_[4 * table_index(i)]);
  }
  // The ground under each cell: the lowest usable elevation in a square of
  // ground_window_m, as two separable running minima (rows, then columns).
  const auto usable = [&](std::size_t i) {
    return (map.flags[i] & kCellObserved) != 0 && map.variance_m2[i] <= config_.max_variance_m2;
  };
  const int r = std::max(0, int(std::lround(0.5F * config_.ground_window_m / map.cell_m)));
  const int w = int(map.width), h = int(map.height);
  constexpr float kNone = std::numeric_limits<float>::infinity();
  std::vector<float> rows(n, kNone), ground(n, kNone);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float m = kNone;
      for (int k = std::max(0, x - r); k <= std::min(w - 1, x + r); ++k) {
        const std::size_t i = std::size_t(y) * map.width + std::size_t(k);
        if (usable(i)) m = std::min(m, map.elevation_m[i]);
      }
      rows[std::size_t(y) * map.width + std::size_t(x)] = m;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float m = kNone;
      for (int k = std::max(0, y - r); k <= std::min(h - 1, y + r); ++k)
        m = std::min(m, rows[std::size_t(k) * map.width + std::size_t(x)]);
      ground[std::size_t(y) * map.width + std::size_t(x)] = m;
    }
  }
  occupancy_.assign(padded, kUnknownOccupancy);
  for (std::size_t i = 0; i < n; ++i) {
    if (usable(i))
      occupancy_[table_index(i)] = map.elevation_m[i] - ground[i] > config_.occupied_height_m ? 1.0F : 0.0F;
  }
}

float ParticleFilter::gaussian() noexcept {
  return boost::random::normal_distribution<float>(0.0F, 1.0F)(rng_);
}
float ParticleFilter::uniform01() noexcept {
  return boost::random::uniform_01<float>()(rng_);
}

void ParticleFilter::reset_gaussian(const Pose2& mean, float sigma_xy_m, float sigma_yaw_rad) noexcept {
  for (std::size_t i = 0; i < size(); ++i) {
    x_m_[i] = mean.x_m + sigma_xy_m * gaussian();
    y_m_[i] = mean.y_m + sigma_xy_m * gaussian();
    yaw_rad_[i] = wrap(mean.yaw_rad + sigma_yaw_rad * gaussian());
  }
  std::fill(weight_.begin(), weight_.end(), 1.0F / float(size()));
}

void ParticleFilter::reset_uniform(float x0_m, float y0_m, float x1_m, float y1_m) noexcept {
  for (std::size_t i = 0; i < size(); ++i) {
    x_m_[i] = x0_m + (x1_m - x0_m) * uniform01();
    y_m_[i] = y0_m + (y1_m - y0_m) * uniform01();
    yaw_rad_[i] = wrap(2.0F * kPi * uniform01() - kPi);
  }
  std::fill(weight_.begin(), weight_.end(), 1.0F / float(size()));
}

void ParticleFilter::predict(const OdometryIncrement& u) noexcept {
  ++counts_.predicts;
  const OdometryNoise& n = config_.noise;
  const float d = std::hypot(u.dx_m, u.dy_m), turn = std::abs(u.dyaw_rad);
  const float sigma_t = n.trans_per_m * d + n.trans_per_rad * turn;
  const float sigma_r = n.rot_per_rad * turn + n.rot_per_m * d;
  for (std::size_t i = 0; i < size(); ++i) {
    const float dx = u.dx_m + sigma_t * gaussian();
    const float dy = u.dy_m + sigma_t * gaussian();
    const float dr = u.dyaw_rad + sigma_r * gaussian();
    const float c = std::cos(yaw_rad_[i]), s = std::sin(yaw_rad_[i]);
    x_m_[i] += c * dx - s * dy;
    y_m_[i] += s * dx + c * dy;
    yaw_rad_[i] = wrap(yaw_rad_[i] + dr);
  }
}

void ParticleFilter::intake(std::span<const ObservedCell> cells) noexcept {
  n_terrain_ = n_occupied_ = 0;
  for (const ObservedCell& o : cells) {
    if (!(std::isfinite(o.x_m) && std::isfinite(o.y_m))) {
      ++counts_.invalid_cells;
      continue;
    }
    float sum = 0.0F;
    bool good = true;
    for (const float p : o.probability) {
      good = good && std::isfinite(p) && p >= 0.0F;
      sum += p;
    }
    if (good && sum > 0.0F) {
      tx_[n_terrain_] = o.x_m * inv_cell_;
      ty_[n_terrain_] = o.y_m * inv_cell_;
      for (std::size_t k = 0; k < 4; ++k) tq_[4 * n_terrain_ + k] = o.probability[k] / sum;
      ++n_terrain_;
    }
    if (std::isfinite(o.height_m) && o.height_m > config_.occupied_height_m) {
      hx_[n_occupied_] = o.x_m * inv_cell_;
      hy_[n_occupied_] = o.y_m * inv_cell_;
      ++n_occupied_;
    }
  }
}

Status ParticleFilter::update(std::span<const ObservedCell> cells) noexcept {
  if (cells.size() > config_.max_observation_cells) {
    ++counts_.too_large;
    return fail(Error::capacity_exceeded);
  }
  intake(cells);
  // The terms this observation can use (combine()): none, and it says nothing.
  if ((n_terrain_ == 0 || config_.kappa == 0.0F) && (n_occupied_ == 0 || config_.kappa == 1.0F)) {
    ++counts_.no_information;
    return ok();
  }
  ++counts_.updates;
  const float* prob = probability_.data();
  const float* occ = occupancy_.data();
  // Cell coordinates shifted by the border's one cell.
  const float ox = origin_x_m_ * inv_cell_ - 1.0F, oy = origin_y_m_ * inv_cell_ - 1.0F;
  const float xmax = width_f_ + 1.0F, ymax = height_f_ + 1.0F;
  const auto pw = std::int32_t(padded_width_);
  double total = 0.0;
  const float exponent = config_.weight_exponent;
  std::int32_t* cell = cell_.data();
  for (std::size_t i = 0; i < size(); ++i) {
    // The particle in cell units; each observed cell at p + R(yaw) q. Two passes per term:
    // the cells' table indices (clamped onto the border: branch-free, in Eigen's SIMD
    // packets), then the lookups.
    const float px = x_m_[i] * inv_cell_ - ox, py = y_m_[i] * inv_cell_ - oy;
    const float c = std::cos(yaw_rad_[i]), s = std::sin(yaw_rad_[i]);
    const auto index = [&](const float* qx, const float* qy, std::size_t n) {
      const Eigen::Map<const Eigen::ArrayXf> rx(qx, Eigen::Index(n)), ry(qy, Eigen::Index(n));
      Eigen::Map<Eigen::ArrayXi>(cell, Eigen::Index(n)) =
          (py + s * rx + c * ry).max(0.0F).min(ymax).cast<int>() * pw +
          (px + c * rx - s * ry).max(0.0F).min(xmax).cast<int>();
    };
    index(tx_.data(), ty_.data(), n_terrain_);
    float st = 0.0F;
    for (std::size_t j = 0; j < n_terrain_; ++j) {
      const float* p = prob + 4 * std::size_t(cell[j]);
      const float* q = &tq_[4 * j];
      st += q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3];
    }
    index(hx_.data(), hy_.data(), n_occupied_);
    float sh = 0.0F;
    for (std::size_t j = 0; j < n_occupied_; ++j) sh += occ[cell[j]];
    const float wgt = combine(config_.kappa, st, n_terrain_, sh, n_occupied_, nullptr);
    weight_[i] *= exponent == 1.0F ? wgt : std::pow(wgt, exponent);
    total += double(weight_[i]);
  }
  if (!(total > 0.0) || !std::isfinite(total)) {
    ++counts_.degenerate;
    std::fill(weight_.begin(), weight_.end(), 1.0F / float(size()));
    return ok();
  }
  const auto inv = float(1.0 / total);
  double sq = 0.0;
  for (float& x : weight_) {
    x *= inv;
    sq += double(x) * double(x);
  }
  if (float(1.0 / sq) < config_.resample_ess_fraction * float(size())) resample();
  return ok();
}

void ParticleFilter::resample() noexcept {
  ++counts_.resamples;
  const std::size_t n = size();
  const double step = 1.0 / double(n);
  double sum = 0.0;
  for (const float x : weight_) sum += double(x);
  // Pointers at (r + m) / n of the total, r in [0, 1): one draw for all of them.
  const double r = double(uniform01()) * step * sum;
  double cumulative = double(weight_[0]);
  std::size_t k = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const double u = r + double(m) * step * sum;
    while (u > cumulative && k + 1 < n) cumulative += double(weight_[++k]);
    next_x_m_[m] = x_m_[k];
    next_y_m_[m] = y_m_[k];
    next_yaw_rad_[m] = yaw_rad_[k];
  }
  x_m_.swap(next_x_m_);
  y_m_.swap(next_y_m_);
  yaw_rad_.swap(next_yaw_rad_);
  std::fill(weight_.begin(), weight_.end(), 1.0F / float(n));
}

LocalisationReport ParticleFilter::report() const noexcept {
  LocalisationReport out;
  double sw = 0.0, sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0, sq = 0.0, mx = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    const double w = double(weight_[i]);
    sw += w;
    sx += w * double(x_m_[i]);
    sy += w * double(y_m_[i]);
    sc += w * double(std::cos(yaw_rad_[i]));
    ss += w * double(std::sin(yaw_rad_[i]));
    mx = std::max(mx, w);
  }
  if (!(sw > 0.0)) return out;
  const double x = sx / sw, y = sy / sw, yaw = std::atan2(ss, sc);
  double vx = 0.0, vy = 0.0, vr = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    const double w = double(weight_[i]) / sw;
    const double dx = double(x_m_[i]) - x, dy = double(y_m_[i]) - y;
    const double dr = double(wrap(float(double(yaw_rad_[i]) - yaw)));
    vx += w * dx * dx;
    vy += w * dy * dy;
    vr += w * dr * dr;
    sq += w * w;
  }
  out.mean = Pose2{float(x), float(y), float(yaw)};
  out.std_x_m = float(std::sqrt(vx));
  out.std_y_m = float(std::sqrt(vy));
  out.std_yaw_rad = float(std::sqrt(vr));
  out.ess = float(1.0 / sq);
  out.ess_fraction = out.ess / float(size());
  out.max_weight = float(mx / sw);
  return out;
}

WeightTerms ParticleFilter::weight_at(const Pose2& pose, std::span<const ObservedCell> cells) const noexcept {
  const float c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  float st = 0.0F, sh = 0.0F;
  std::size_t nt = 0, nh = 0;
  // The table index, off-map points clamped onto the border as update() does.
  const auto lookup = [&](float rx, float ry) -> std::size_t {
    const float gx = (pose.x_m + c * rx - s * ry - origin_x_m_) * inv_cell_ + 1.0F;
    const float gy = (pose.y_m + s * rx + c * ry - origin_y_m_) * inv_cell_ + 1.0F;
    return std::size_t(std::min(std::max(gy, 0.0F), height_f_ + 1.0F)) * padded_width_ +
           std::size_t(std::min(std::max(gx, 0.0F), width_f_ + 1.0F));
  };
  for (const ObservedCell& o : cells) {
    if (!(std::isfinite(o.x_m) && std::isfinite(o.y_m))) continue;
    float sum = 0.0F;
    bool good = true;
    for (const float p : o.probability) {
      good = good && std::isfinite(p) && p >= 0.0F;
      sum += p;
    }
    const std::size_t i = lookup(o.x_m, o.y_m);
    if (good && sum > 0.0F) {
      ++nt;
      for (std::size_t k = 0; k < 4; ++k) st += o.probability[k] / sum * probability_[4 * i + k];
    }
    if (std::isfinite(o.height_m) && o.height_m > config_.occupied_height_m) {
      ++nh;
      sh += occupancy_[i];
    }
  }
  WeightTerms t;
  (void)combine(config_.kappa, st, nt, sh, nh, &t);
  return t;
}

}  // namespace footing::localisation
