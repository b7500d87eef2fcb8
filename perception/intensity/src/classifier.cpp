// Classifiers. The per-bin densities are flattened into one table with their constants
// precomputed, so a point costs one table row and at most one shared log.
#include "footing/intensity/classifier.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/math/special_functions/gamma.hpp>

namespace footing::intensity {
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Top two of up to kMaxMaterials scores; ties go to the lower index.
struct TopTwo {
  int best = -1;
  double best_score = kNegInf;
  double second_score = kNegInf;
  void offer(int i, double s) noexcept {
    if (s > best_score) {
      second_score = best_score;
      best_score = s;
      best = i;
    } else if (s > second_score) {
      second_score = s;
    }
  }
};

float margin_of(const TopTwo& t) noexcept {
  if (t.best < 0) return 0.0F;
  if (t.second_score == kNegInf) return std::numeric_limits<float>::infinity();
  return static_cast<float>(t.best_score - t.second_score);
}

Method point_method_of(Method m) noexcept {
  switch (m) {
    case Method::simple:
    case Method::majority: return Method::simple;
    default: return Method::probability;
  }
}

}  // namespace

Classifier::Classifier(const IntensityModel& model, ClassifierOptions options)
    : range_lo_m_(model.range_lo_m),
      bin_m_(model.bin_m),
      bin_count_(model.bin_count),
      materials_(std::min(model.materials.size(), kMaxMaterials)),
      options_(options) {
  table_.resize(static_cast<std::size_t>(bin_count_) * materials_);
  for (std::size_t m = 0; m < materials_; ++m) {
    const MaterialModel& mat = model.materials[m];
    terrain_[m] = mat.terrain;
    for (std::uint32_t b = 0; b < bin_count_ && b < mat.bins.size(); ++b) {
      const BinModel& bin = mat.bins[b];
      Density& d = table_[static_cast<std::size_t>(b) * materials_ + m];
      d.valid = bin.valid && is_valid(bin.dist);
      if (!d.valid) continue;
      d.family = static_cast<std::uint8_t>(bin.dist.family);
      d.mean = bin.mean;
      const double p1 = bin.dist.p1;
      const double p2 = bin.dist.p2;
      d.a = p1;
      d.inv_b = 1.0 / p2;
      switch (bin.dist.family) {
        case Family::normal:
        case Family::lognormal: d.c = -std::log(p2) - kHalfLog2Pi; break;
        case Family::cauchy: d.c = -std::log(std::numbers::pi * p2); break;
        case Family::gamma: d.c = -std::lgamma(p1) - p1 * std::log(p2); break;
        case Family::weibull:
          d.log_b = std::log(p2);
          d.c = std::log(p1 / p2);
          break;
        case Family::logistic: d.c = -std::log(p2); break;
      }
    }
  }
}

TerrainClass Classifier::terrain_of(std::int8_t material) const noexcept {
  if (material < 0 || static_cast<std::size_t>(material) >= materials_) return TerrainClass::unknown;
  return terrain_[static_cast<std::size_t>(material)];
}

double Classifier::eval(const Density& d, double x, double log_x) noexcept {
  switch (static_cast<Family>(d.family)) {
    case Family::normal: {
      const double z = (x - d.a) * d.inv_b;
      return d.c - 0.5 * z * z;
    }
    case Family::cauchy: {
      const double z = (x - d.a) * d.inv_b;
      return d.c - std::log1p(z * z);
    }
    case Family::lognormal: {
      if (!(x > 0.0)) return kNegInf;
      const double z = (log_x - d.a) * d.inv_b;
      return d.c - log_x - 0.5 * z * z;
    }
    case Family::gamma:
      if (!(x > 0.0)) return kNegInf;
      return d.c + (d.a - 1.0) * log_x - x * d.inv_b;
    case Family::weibull: {
      if (!(x > 0.0)) return kNegInf;
      const double lr = log_x - d.log_b;
      return d.c + (d.a - 1.0) * lr - std::exp(d.a * lr);
    }
    case Family::logistic: {
      const double az = std::abs(x - d.a) * d.inv_b;
      return d.c - az - 2.0 * std::log1p(std::exp(-az));
    }
  }
  return kNegInf;
}

const Classifier::Density* Classifier::row_for(float range_m) const noexcept {
  const double f = std::floor((static_cast<double>(range_m) - range_lo_m_) / bin_m_);
  if (!(f >= 0.0) || !(f < static_cast<double>(bin_count_))) return nullptr;
  return &table_[static_cast<std::size_t>(f) * materials_];
}

bool Classifier::log_densities(float range_m, float intensity, std::span<double> out) const noexcept {
  const Density* row = row_for(range_m);
  const double x = static_cast<double>(intensity);
  const double lx = x > 0.0 ? std::log(x) : kNegInf;
  for (std::size_t m = 0; m < materials_ && m < out.size(); ++m) {
    out[m] = (row != nullptr && row[m].valid) ? eval(row[m], x, lx) : kNegInf;
  }
  return row != nullptr;
}

PointLabel Classifier::point_simple(const Density* row, double x) const noexcept {
  TopTwo t;
  for (std::size_t m = 0; m < materials_; ++m) {
    if (row[m].valid) t.offer(static_cast<int>(m), -std::abs(x - row[m].mean));
  }
  return PointLabel{static_cast<std::int8_t>(t.best), margin_of(t)};
}

PointLabel Classifier::point_probability(const Density* row, double x, bool with_prior) const noexcept {
  const double lx = x > 0.0 ? std::log(x) : kNegInf;
  TopTwo t;
  for (std::size_t m = 0; m < materials_; ++m) {
    if (!row[m].valid) continue;
    const double lp = eval(row[m], x, lx) + (with_prior ? options_.log_prior[m] : 0.0);
    if (lp > kNegInf) t.offer(static_cast<int>(m), lp);
  }
  return PointLabel{static_cast<std::int8_t>(t.best), margin_of(t)};
}

PointLabel Classifier::classify_point(float range_m, float intensity, Method method) const noexcept {
  if (!std::isfinite(range_m) || !std::isfinite(intensity)) return {};
  const Density* row = row_for(range_m);
  if (row == nullptr) return {};
  const double x = static_cast<double>(intensity);
  if (point_method_of(method) == Method::simple) return point_simple(row, x);
  const bool lik = method == Method::likelihood;
  PointLabel p = point_probability(row, x, lik);
  if (lik && p.material >= 0 && static_cast<double>(p.margin) < options_.min_likelihood_margin_nats) {
    p.material = kUnknownMaterial;
  }
  return p;
}

void Classifier::classify_points(std::span<const float> range_m, std::span<const float> intensity, Method method,
                                 std::span<PointLabel> out) const noexcept {
  const std::size_t n = std::min({range_m.size(), intensity.size(), out.size()});
  for (std::size_t i = 0; i < n; ++i) out[i] = classify_point(range_m[i], intensity[i], method);
}

SegmentLabel Classifier::classify_segment(std::span<const float> range_m, std::span<const float> intensity,
                                          Method method) const noexcept {
  const std::size_t n = std::min(range_m.size(), intensity.size());
  SegmentLabel out;
  TopTwo top;
  if (method == Method::likelihood) {
    std::array<double, kMaxMaterials> sum{};
    std::array<double, kMaxMaterials> lp{};
    const double cap = options_.max_point_log_ratio_nats;
    for (std::size_t i = 0; i < n; ++i) {
      const Density* row = std::isfinite(intensity[i]) ? row_for(range_m[i]) : nullptr;
      if (row == nullptr) {
        ++out.points_skipped;
        continue;
      }
      const double x = static_cast<double>(intensity[i]);
      const double lx = x > 0.0 ? std::log(x) : kNegInf;
      double best = kNegInf;
      for (std::size_t m = 0; m < materials_; ++m) {
        lp[m] = row[m].valid ? eval(row[m], x, lx) : kNegInf;
        best = std::max(best, lp[m]);
      }
      if (best == kNegInf) {
        ++out.points_skipped;
        continue;
      }
      const double floor = cap < kInf ? best - cap : kNegInf;
      for (std::size_t m = 0; m < materials_; ++m) sum[m] += std::max(lp[m], floor);
      ++out.points_used;
    }
    if (out.points_used == 0) return out;
    for (std::size_t m = 0; m < materials_; ++m) {
      const double s = sum[m] + options_.log_prior[m];
      if (s > kNegInf) top.offer(static_cast<int>(m), s);
    }
    out.best = static_cast<std::int8_t>(top.best);
    out.margin = margin_of(top);
    if (top.best >= 0 && static_cast<double>(out.margin) >= options_.min_likelihood_margin_nats) out.material = out.best;
  } else {
    const Method pm = point_method_of(method);
    std::array<std::uint32_t, kMaxMaterials> votes{};
    for (std::size_t i = 0; i < n; ++i) {
      const PointLabel p = classify_point(range_m[i], intensity[i], pm);
      if (p.material < 0) {
        ++out.points_skipped;
        continue;
      }
      ++votes[static_cast<std::size_t>(p.material)];
      ++out.points_used;
    }
    if (out.points_used == 0) return out;
    for (std::size_t m = 0; m < materials_; ++m) top.offer(static_cast<int>(m), static_cast<double>(votes[m]));
    out.best = static_cast<std::int8_t>(top.best);
    out.material = out.best;
    const double second = top.second_score == kNegInf ? 0.0 : top.second_score;
    out.margin = static_cast<float>((top.best_score - second) / static_cast<double>(out.points_used));
  }
  out.terrain = terrain_of(out.material);
  return out;
}

}  // namespace footing::intensity
