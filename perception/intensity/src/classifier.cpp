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

// Log densities to relative ones, clamped at e^-700 so that a candidate's density stays
// positive in double (the per-reading cap floors far above it unless the caller asks for
// the plain sum). False when no material is a candidate.
bool to_relative(const double* lp, std::size_t k_count, double* rel) noexcept {
  double best = kNegInf;
  for (std::size_t m = 0; m < k_count; ++m) best = std::max(best, lp[m]);
  if (!(best > kNegInf) || !std::isfinite(best)) return false;
  for (std::size_t m = 0; m < k_count; ++m) rel[m] = lp[m] > kNegInf ? std::exp(std::max(lp[m] - best, -700.0)) : 0.0;
  return true;
}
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
                                          Method method, SegmentScratch* scratch) const noexcept {
  if (method == Method::likelihood) return likelihood_segment(range_m, intensity, scratch);
  const std::size_t n = std::min(range_m.size(), intensity.size());
  SegmentLabel out;
  TopTwo top;
  {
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

bool Classifier::relative_densities(float range_m, float intensity, double* rel) const noexcept {
  const Density* row = std::isfinite(intensity) ? row_for(range_m) : nullptr;
  if (row == nullptr) return false;
  const float lx = safe_log(intensity);
  std::array<double, kMaxMaterials> lp{};
  for (std::size_t m = 0; m < materials_; ++m) {
    lp[m] = row[m].valid ? static_cast<double>(eval(row[m], intensity, lx)) : kNegInf;
  }
  return to_relative(lp.data(), materials_, rel);
}

namespace {

// The default rule (no fit): one pass, each reading's density under m mixed with the share
// c of the mean of its own candidates' densities (the fixed epsilon-contamination model),
// each term floored at the reading's best minus the cap. each_reading as below.
template <class EachReading>
SegmentLabel score_fixed(EachReading&& each_reading, std::size_t k_count, const ClassifierOptions& options) noexcept {
  const double eps = std::clamp(options.contamination, 0.0, kMaxContamination);
  const double cap = options.max_point_log_ratio_nats;
  std::array<double, kMaxMaterials> sum{};
  SegmentLabel out;
  each_reading([&](const double* rel) {
    double q = 0.0;
    int candidates = 0;
    for (std::size_t m = 0; m < k_count; ++m) {
      q += rel[m];
      candidates += rel[m] > 0.0 ? 1 : 0;
    }
    q *= eps / static_cast<double>(candidates);
    std::array<double, kMaxMaterials> t{};
    double top = kNegInf;
    for (std::size_t m = 0; m < k_count; ++m) {
      const double mix = (1.0 - eps) * rel[m] + q;
      t[m] = mix > 0.0 ? std::log(mix) : kNegInf;
      top = std::max(top, t[m]);
    }
    const double floor = cap < kInf ? top - cap : kNegInf;
    for (std::size_t m = 0; m < k_count; ++m) sum[m] += std::max(t[m], floor);
    ++out.points_used;
  });
  if (out.points_used == 0) return out;
  TopTwo top;
  for (std::size_t m = 0; m < k_count; ++m) {
    const double s = sum[m] + options.log_prior[m];
    if (s > kNegInf) top.offer(static_cast<int>(m), s);
  }
  out.best = static_cast<std::int8_t>(top.best);
  out.margin = margin_of(top);
  if (top.best >= 0 && static_cast<double>(out.margin) >= options.min_likelihood_margin_nats) out.material = out.best;
  return out;
}

// The fit and the score of the likelihood's segment rule (classifier.hpp, Method::likelihood)
// over readings given as relative densities: each_reading(fn) calls fn(const double* rel)
// for every used reading, rel[m] its density under material m divided by its best one (0
// where m is no candidate). Relative densities leave every comparison unchanged: the
// dropped factor is the same for all hypotheses.
//
// Per candidate material m, the hypothesis "this segment is mostly m": each reading is m's
// with probability 1 - e, else drawn from the other candidates with weights w (sum 1). e
// and w are fitted by EM under a Beta(1, b) prior on e, b = 1/c - 1 (c the prior mean, > 0;
// contamination_iterations > 0): the M-step for e adds b - 1 pseudo-readings that are m's.
template <class EachReading>
SegmentLabel fit_and_score(EachReading&& each_reading, const std::array<bool, kMaxMaterials>& candidate,
                           std::uint32_t points_used, std::size_t k_count, const ClassifierOptions& options) noexcept {
  SegmentLabel out;
  out.points_used = points_used;
  if (points_used == 0) return out;
  const double c = std::clamp(options.contamination, 0.0, kMaxContamination);
  std::array<double, kMaxMaterials> e{};
  std::array<std::array<double, kMaxMaterials>, kMaxMaterials> w{};
  for (std::size_t m = 0; m < k_count; ++m) {
    int others = 0;
    for (std::size_t k = 0; k < k_count; ++k) others += (k != m && candidate[k]) ? 1 : 0;
    e[m] = others > 0 ? c : 0.0;
    for (std::size_t k = 0; k < k_count; ++k) {
      w[m][k] = (k != m && candidate[k]) ? 1.0 / static_cast<double>(others) : 0.0;
    }
  }
  const double b = 1.0 / c - 1.0;
  const double pseudo = static_cast<double>(points_used) + b - 1.0;
  for (int it = 0; it < options.contamination_iterations; ++it) {
    std::array<double, kMaxMaterials> se{};
    std::array<std::array<double, kMaxMaterials>, kMaxMaterials> sw{};
    each_reading([&](const double* rel) {
      for (std::size_t m = 0; m < k_count; ++m) {
        if (!candidate[m] || e[m] <= 0.0) continue;
        double q = 0.0;
        for (std::size_t k = 0; k < k_count; ++k) q += w[m][k] * rel[k];
        const double den = (1.0 - e[m]) * rel[m] + e[m] * q;
        if (!(den > 0.0)) continue;
        const double f = e[m] / den;
        se[m] += f * q;
        for (std::size_t k = 0; k < k_count; ++k) sw[m][k] += f * w[m][k] * rel[k];
      }
    });
    for (std::size_t m = 0; m < k_count; ++m) {
      if (!candidate[m] || e[m] <= 0.0) continue;
      e[m] = std::min(kMaxContamination, se[m] / pseudo);
      double total = 0.0;
      for (std::size_t k = 0; k < k_count; ++k) total += sw[m][k];
      if (total > 0.0) {
        for (std::size_t k = 0; k < k_count; ++k) w[m][k] = sw[m][k] / total;
      }
    }
  }

  // The score at the fit; each reading's term floored at its best term minus the cap.
  const double cap = options.max_point_log_ratio_nats;
  std::array<double, kMaxMaterials> sum{};
  each_reading([&](const double* rel) {
    std::array<double, kMaxMaterials> t{};
    double top = kNegInf;
    for (std::size_t m = 0; m < k_count; ++m) {
      if (!candidate[m]) continue;
      double q = 0.0;
      for (std::size_t k = 0; k < k_count; ++k) q += w[m][k] * rel[k];
      const double mix = (1.0 - e[m]) * rel[m] + e[m] * q;
      t[m] = mix > 0.0 ? std::log(mix) : kNegInf;
      top = std::max(top, t[m]);
    }
    const double floor = cap < kInf ? top - cap : kNegInf;
    for (std::size_t m = 0; m < k_count; ++m) sum[m] += std::max(t[m], floor);
  });
  TopTwo top;
  for (std::size_t m = 0; m < k_count; ++m) {
    if (!candidate[m]) continue;
    // ln Beta(e; 1, b) without its constant ln b (the same for every material).
    const double prior_e = e[m] > 0.0 ? (b - 1.0) * std::log1p(-e[m]) : 0.0;
    const double s = sum[m] + prior_e + options.log_prior[m];
    if (s > kNegInf) top.offer(static_cast<int>(m), s);
  }
  out.best = static_cast<std::int8_t>(top.best);
  out.margin = margin_of(top);
  if (top.best >= 0 && static_cast<double>(out.margin) >= options.min_likelihood_margin_nats) out.material = out.best;
  return out;
}


}  // namespace

SegmentLabel Classifier::likelihood_segment(std::span<const float> range_m, std::span<const float> intensity,
                                            SegmentScratch* scratch) const noexcept {
  const std::size_t n = std::min(range_m.size(), intensity.size());
  if (!fits_contamination(options_)) {
    std::array<double, kMaxMaterials> rel{};
    std::uint32_t skipped = 0;
    SegmentLabel out = score_fixed(
        [&](auto&& fn) {
          for (std::size_t i = 0; i < n; ++i) {
            if (relative_densities(range_m[i], intensity[i], rel.data())) {
              fn(rel.data());
            } else {
              ++skipped;
            }
          }
        },
        materials_, options_);
    out.points_skipped = skipped;
    out.terrain = terrain_of(out.material);
    return out;
  }
  const bool cached = scratch != nullptr && scratch->capacity_points() >= n;
  double* store = cached ? scratch->rel_.data() : nullptr;
  std::array<double, kMaxMaterials> tmp{};
  std::array<bool, kMaxMaterials> candidate{};
  std::uint32_t used = 0, skipped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double* rel = cached ? store + static_cast<std::size_t>(used) * kMaxMaterials : tmp.data();
    if (!relative_densities(range_m[i], intensity[i], rel)) {
      ++skipped;
      continue;
    }
    for (std::size_t m = 0; m < materials_; ++m) candidate[m] = candidate[m] || rel[m] > 0.0;
    ++used;
  }
  auto each_reading = [&](auto&& fn) {
    if (cached) {
      for (std::uint32_t j = 0; j < used; ++j) fn(store + static_cast<std::size_t>(j) * kMaxMaterials);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (relative_densities(range_m[i], intensity[i], tmp.data())) fn(tmp.data());
    }
  };
  SegmentLabel out = fit_and_score(each_reading, candidate, used, materials_, options_);
  out.points_skipped = skipped;
  out.terrain = terrain_of(out.material);
  return out;
}

SegmentLabel likelihood_segment_rule(std::span<const double> log_density, std::size_t stride, std::size_t materials,
                                     const ClassifierOptions& options) noexcept {
  materials = std::min({materials, stride, kMaxMaterials});
  const std::size_t n = stride > 0 ? log_density.size() / stride : 0;
  std::array<double, kMaxMaterials> rel{};
  if (!fits_contamination(options)) {
    std::uint32_t skipped = 0;
    SegmentLabel out = score_fixed(
        [&](auto&& fn) {
          for (std::size_t i = 0; i < n; ++i) {
            if (to_relative(log_density.data() + i * stride, materials, rel.data())) {
              fn(rel.data());
            } else {
              ++skipped;
            }
          }
        },
        materials, options);
    out.points_skipped = skipped;
    return out;
  }
  std::array<bool, kMaxMaterials> candidate{};
  std::uint32_t used = 0, skipped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!to_relative(log_density.data() + i * stride, materials, rel.data())) {
      ++skipped;
      continue;
    }
    for (std::size_t m = 0; m < materials; ++m) candidate[m] = candidate[m] || rel[m] > 0.0;
    ++used;
  }
  auto each_reading = [&](auto&& fn) {
    for (std::size_t i = 0; i < n; ++i) {
      if (to_relative(log_density.data() + i * stride, materials, rel.data())) fn(rel.data());
    }
  };
  SegmentLabel out = fit_and_score(each_reading, candidate, used, materials, options);
  out.points_skipped = skipped;
  return out;
}

}  // namespace footing::intensity
