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
      inv_bin_m_(1.0 / model.bin_m),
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
      d.mean = static_cast<float>(bin.mean);
      d.positive = needs_positive(bin.dist.family);
      const double p1 = bin.dist.p1;
      const double p2 = bin.dist.p2;
      double c = 0.0, alpha = 0.0, beta = 0.0, g = 0.0, sx = 0.0, sl = 0.0, a = 0.0, ib = 1.0 / p2;
      switch (bin.dist.family) {
        case Family::normal:  // -(x - mu)^2 / 2 s^2 - ln s - ln sqrt(2 pi)
          c = -std::log(p2) - kHalfLog2Pi, g = -0.5, sx = 1.0, a = p1;
          break;
        case Family::lognormal:  // - ln x - (ln x - mu)^2 / 2 s^2 - ln s - ln sqrt(2 pi)
          c = -std::log(p2) - kHalfLog2Pi, alpha = -1.0, g = -0.5, sl = 1.0, a = p1;
          break;
        case Family::gamma:  // (k - 1) ln x - x / theta - ln Gamma(k) - k ln theta
          c = -std::lgamma(p1) - p1 * std::log(p2), alpha = p1 - 1.0, beta = -ib;
          break;
        case Family::weibull:  // ln(k/l) + (k - 1)(ln x - ln l) - exp(k (ln x - ln l))
          c = std::log(p1 / p2) - (p1 - 1.0) * std::log(p2), alpha = p1 - 1.0;
          d.extra = Extra::weibull;
          d.wk = static_cast<float>(p1);
          d.we0 = static_cast<float>(-p1 * std::log(p2));
          break;
        case Family::cauchy:  // - ln(pi s) - ln(1 + u^2)
          c = -std::log(std::numbers::pi * p2), sx = 1.0, a = p1;
          d.extra = Extra::cauchy;
          break;
        case Family::logistic:  // - ln s - |u| - 2 ln(1 + exp(-|u|))
          c = -std::log(p2), sx = 1.0, a = p1;
          d.extra = Extra::logistic;
          break;
      }
      d.c = static_cast<float>(c);
      d.alpha = static_cast<float>(alpha);
      d.beta = static_cast<float>(beta);
      d.g = static_cast<float>(g);
      d.sx = static_cast<float>(sx);
      d.sl = static_cast<float>(sl);
      d.a = static_cast<float>(a);
      d.ib = static_cast<float>(ib);
    }
  }
}

TerrainClass Classifier::terrain_of(std::int8_t material) const noexcept {
  if (material < 0 || static_cast<std::size_t>(material) >= materials_) return TerrainClass::unknown;
  return terrain_[static_cast<std::size_t>(material)];
}

[[gnu::always_inline]] inline float Classifier::eval(const Density& d, float x, float log_x) noexcept {
  // log_x is finite for every x (the caller clamps), so the products below never see
  // 0 * inf; positive-only families are masked to -inf for x <= 0 at the end.
  const float u = (d.sx * x + d.sl * log_x - d.a) * d.ib;
  float lp = d.c + d.alpha * log_x + d.beta * x + d.g * u * u;
  switch (d.extra) {
    case Extra::none: break;
    case Extra::weibull: lp -= std::exp(d.wk * log_x + d.we0); break;
    case Extra::cauchy: lp -= std::log1p(u * u); break;
    case Extra::logistic: {
      const float au = std::abs(u);
      lp -= au + 2.0F * std::log1p(std::exp(-au));
      break;
    }
  }
  return (d.positive && !(x > 0.0F)) ? -std::numeric_limits<float>::infinity() : lp;
}

namespace {
// ln x for the shared term, clamped so that it is finite for x <= 0 (those values only
// reach families with full support; the others are masked in eval).
float safe_log(float x) noexcept { return std::log(std::max(x, std::numeric_limits<float>::min())); }
}  // namespace

const Classifier::Density* Classifier::row_for(float range_m) const noexcept {
  // Truncation is floor here because t >= 0 is checked first (and it avoids a libm call
  // on x86-64 without SSE4.1).
  const double t = (static_cast<double>(range_m) - range_lo_m_) * inv_bin_m_;
  if (!(t >= 0.0) || !(t < static_cast<double>(bin_count_))) return nullptr;
  return &table_[static_cast<std::size_t>(t) * materials_];
}

bool Classifier::log_densities(float range_m, float intensity, std::span<double> out) const noexcept {
  const Density* row = row_for(range_m);
  const float lx = safe_log(intensity);
  for (std::size_t m = 0; m < materials_ && m < out.size(); ++m) {
    out[m] = (row != nullptr && row[m].valid) ? static_cast<double>(eval(row[m], intensity, lx)) : kNegInf;
  }
  return row != nullptr;
}

PointLabel Classifier::point_simple(const Density* row, float x) const noexcept {
  TopTwo t;
  for (std::size_t m = 0; m < materials_; ++m) {
    if (row[m].valid) t.offer(static_cast<int>(m), static_cast<double>(-std::abs(x - row[m].mean)));
  }
  return PointLabel{static_cast<std::int8_t>(t.best), margin_of(t)};
}

PointLabel Classifier::point_probability(const Density* row, float x, bool with_prior) const noexcept {
  // Branch-free: which material wins changes from point to point, so a branchy argmax
  // would mispredict about once a point. Invalid bins are evaluated (their constants are
  // zero, so this is harmless) and then masked.
  constexpr float kNegInfF = -std::numeric_limits<float>::infinity();
  const float lx = safe_log(x);
  float b1 = kNegInfF, b2 = kNegInfF;
  int best = -1;
  for (std::size_t m = 0; m < materials_; ++m) {
    float v = eval(row[m], x, lx) + (with_prior ? static_cast<float>(options_.log_prior[m]) : 0.0F);
    v = row[m].valid ? v : kNegInfF;
    const bool gt = v > b1;
    b2 = gt ? b1 : std::max(b2, v);
    best = gt ? static_cast<int>(m) : best;
    b1 = gt ? v : b1;
  }
  if (best < 0) return {};
  const float margin = b2 == kNegInfF ? std::numeric_limits<float>::infinity() : b1 - b2;
  return PointLabel{static_cast<std::int8_t>(best), margin};
}

PointLabel Classifier::classify_point(float range_m, float intensity, Method method) const noexcept {
  if (!std::isfinite(range_m) || !std::isfinite(intensity)) return {};
  const Density* row = row_for(range_m);
  if (row == nullptr) return {};
  if (point_method_of(method) == Method::simple) return point_simple(row, intensity);
  const bool lik = method == Method::likelihood;
  PointLabel p = point_probability(row, intensity, lik);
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
    std::array<double, kMaxMaterials> rel{};
    const double cap = options_.max_point_log_ratio_nats;
    const double eps = std::clamp(options_.contamination, 0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const Density* row = std::isfinite(intensity[i]) ? row_for(range_m[i]) : nullptr;
      if (row == nullptr) {
        ++out.points_skipped;
        continue;
      }
      const float x = intensity[i];
      const float lx = safe_log(x);
      double best = kNegInf;
      for (std::size_t m = 0; m < materials_; ++m) {
        lp[m] = row[m].valid ? static_cast<double>(eval(row[m], x, lx)) : kNegInf;
        best = std::max(best, lp[m]);
      }
      if (best == kNegInf) {
        ++out.points_skipped;
        continue;
      }
      if (eps > 0.0) {
        // ln((1 - eps) p_m + eps q), q the mean candidate density, relative to the best.
        double q = 0.0;
        int candidates = 0;
        for (std::size_t m = 0; m < materials_; ++m) {
          rel[m] = lp[m] > kNegInf ? std::exp(lp[m] - best) : 0.0;
          q += rel[m];
          candidates += lp[m] > kNegInf ? 1 : 0;
        }
        q *= eps / static_cast<double>(candidates);
        double mixed_best = kNegInf;
        for (std::size_t m = 0; m < materials_; ++m) {
          lp[m] = best + std::log((1.0 - eps) * rel[m] + q);
          mixed_best = std::max(mixed_best, lp[m]);
        }
        best = mixed_best;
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
    const bool simple = point_method_of(method) == Method::simple;
    std::array<std::uint32_t, kMaxMaterials> votes{};
    for (std::size_t i = 0; i < n; ++i) {
      const Density* row = std::isfinite(intensity[i]) ? row_for(range_m[i]) : nullptr;
      if (row == nullptr) {
        ++out.points_skipped;
        continue;
      }
      const PointLabel p = simple ? point_simple(row, intensity[i]) : point_probability(row, intensity[i], false);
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
