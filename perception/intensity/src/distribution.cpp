// Maximum-likelihood fits and KS selection for the six candidate families.
#include "footing/intensity/distribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <boost/math/distributions/cauchy.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/logistic.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>

namespace footing::intensity {
namespace {

// Boost.Math throws on domain errors by default; the classifier path must not throw,
// so every call goes through a policy that returns NaN/inf instead. It also stops Boost
// promoting double to long double internally: on aarch64 long double is a 128-bit
// software float, which made the KS statistics (gamma's incomplete gamma) ~20x slower.
namespace bmp = boost::math::policies;
using NoThrow = bmp::policy<bmp::domain_error<bmp::ignore_error>, bmp::pole_error<bmp::ignore_error>,
                            bmp::overflow_error<bmp::ignore_error>,
                            bmp::evaluation_error<bmp::ignore_error>,
                            bmp::rounding_error<bmp::ignore_error>, bmp::promote_double<false>>;

constexpr int kMaxIterations = 200;
constexpr double kHalfLog2Pi = 0.91893853320467274178;

bool finite_positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }

std::optional<Distribution> make(Family f, double p1, double p2) {
  const Distribution d{f, p1, p2};
  if (!is_valid(d)) return std::nullopt;
  return d;
}

double mean_of(std::span<const float> x) {
  double s = 0.0;
  for (const float v : x) s += static_cast<double>(v);
  return s / static_cast<double>(x.size());
}

double sd_of(std::span<const float> x, double mean) {
  double s = 0.0;
  for (const float v : x) {
    const double d = static_cast<double>(v) - mean;
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(x.size()));
}

std::optional<Distribution> fit_weibull(std::span<const float> x) {
  // Newton on the profile equation g(k) = sum x^k ln x / sum x^k - 1/k - mean(ln x) = 0,
  // which is increasing in k. Powers are taken relative to the largest sample so that
  // x^k cannot overflow for large shapes.
  const std::size_t n = x.size();
  double ymax = -std::numeric_limits<double>::infinity();
  double ymean = 0.0;
  for (const float v : x) {
    if (!(v > 0.0F)) return std::nullopt;
    const double y = std::log(static_cast<double>(v));
    ymax = std::max(ymax, y);
    ymean += y;
  }
  ymean /= static_cast<double>(n);
  double yvar = 0.0;
  for (const float v : x) {
    const double d = std::log(static_cast<double>(v)) - ymean;
    yvar += d * d;
  }
  yvar /= static_cast<double>(n);
  if (!(yvar > 0.0)) return std::nullopt;
  // For a Weibull variable, sd(ln x) = pi / (k sqrt 6): a good starting shape.
  double k = std::numbers::pi / (std::sqrt(6.0 * yvar));
  for (int it = 0; it < kMaxIterations; ++it) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (const float v : x) {
      const double y = std::log(static_cast<double>(v));
      const double u = std::exp(k * (y - ymax));
      s0 += u;
      s1 += u * y;
      s2 += u * y * y;
    }
    const double a = s1 / s0;
    const double g = a - 1.0 / k - ymean;
    const double dg = s2 / s0 - a * a + 1.0 / (k * k);
    double step = g / dg;
    // Keep the shape positive: halve the step until it is.
    while (k - step <= 0.0) step *= 0.5;
    k -= step;
    if (std::abs(step) < 1e-10 * k) {
      double sk = 0.0;
      for (const float v : x) sk += std::exp(k * (std::log(static_cast<double>(v)) - ymax));
      const double lambda = std::exp(ymax + std::log(sk / static_cast<double>(n)) / k);
      return make(Family::weibull, k, lambda);
    }
  }
  return std::nullopt;
}

std::optional<Distribution> fit_cauchy(std::span<const float> x) {
  // EM for the t distribution with one degree of freedom: monotone in the likelihood and
  // safe from any start, started at the median and half the interquartile range.
  std::vector<float> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  double loc = static_cast<double>(sorted[n / 2]);
  double scale = 0.5 * static_cast<double>(sorted[(3 * n) / 4] - sorted[n / 4]);
  if (!(scale > 0.0)) scale = sd_of(x, mean_of(x));
  if (!(scale > 0.0)) return std::nullopt;
  for (int it = 0; it < kMaxIterations; ++it) {
    double sw = 0.0, swx = 0.0;
    for (const float v : x) {
      const double z = (static_cast<double>(v) - loc) / scale;
      const double w = 1.0 / (1.0 + z * z);
      sw += w;
      swx += w * static_cast<double>(v);
    }
    const double new_loc = swx / sw;
    double swd = 0.0;
    for (const float v : x) {
      const double d = static_cast<double>(v) - new_loc;
      const double z = d / scale;
      swd += d * d / (1.0 + z * z);
    }
    const double new_scale = std::sqrt(2.0 * swd / static_cast<double>(n));
    const bool done = std::abs(new_loc - loc) < 1e-9 * scale && std::abs(new_scale - scale) < 1e-9 * scale;
    loc = new_loc;
    scale = new_scale;
    if (done) break;
  }
  return make(Family::cauchy, loc, scale);
}

std::optional<Distribution> fit_logistic(std::span<const float> x) {
  // Newton on the two score equations, alternating: sum tanh(z/2) = 0 for the location,
  // sum z tanh(z/2) = n for the scale (z = (x - mu) / s).
  const double n = static_cast<double>(x.size());
  double mu = mean_of(x);
  double s = sd_of(x, mu) * std::numbers::sqrt3 / std::numbers::pi;
  if (!(s > 0.0)) return std::nullopt;
  for (int it = 0; it < kMaxIterations; ++it) {
    double h = 0.0, dh = 0.0;
    for (const float v : x) {
      const double t = std::tanh(0.5 * (static_cast<double>(v) - mu) / s);
      h += t;
      dh += 1.0 - t * t;
    }
    const double mu_step = h / (dh / (2.0 * s));  // h'(mu) = -dh / (2 s)
    mu += mu_step;
    double g = -n, dg = 0.0;
    for (const float v : x) {
      const double z = (static_cast<double>(v) - mu) / s;
      const double t = std::tanh(0.5 * z);
      g += z * t;
      dg -= (z / s) * (t + 0.5 * z * (1.0 - t * t));
    }
    double s_step = g / dg;
    while (s - s_step <= 0.0) s_step *= 0.5;
    s -= s_step;
    if (std::abs(mu_step) < 1e-10 * s && std::abs(s_step) < 1e-10 * s) return make(Family::logistic, mu, s);
  }
  return std::nullopt;
}

}  // namespace

bool is_valid(const Distribution& d) noexcept {
  if (!std::isfinite(d.p1) || !finite_positive(d.p2)) return false;
  if ((d.family == Family::gamma || d.family == Family::weibull) && !finite_positive(d.p1)) return false;
  return static_cast<std::uint8_t>(d.family) <= static_cast<std::uint8_t>(Family::logistic);
}

double log_density(const Distribution& d, double x) noexcept {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  switch (d.family) {
    case Family::normal: {
      const double z = (x - d.p1) / d.p2;
      return -0.5 * z * z - std::log(d.p2) - kHalfLog2Pi;
    }
    case Family::cauchy: {
      const double z = (x - d.p1) / d.p2;
      return -std::log(std::numbers::pi * d.p2) - std::log1p(z * z);
    }
    case Family::lognormal: {
      if (!(x > 0.0)) return kNegInf;
      const double lx = std::log(x);
      const double z = (lx - d.p1) / d.p2;
      return -lx - std::log(d.p2) - kHalfLog2Pi - 0.5 * z * z;
    }
    case Family::gamma: {
      if (!(x > 0.0)) return kNegInf;
      return (d.p1 - 1.0) * std::log(x) - x / d.p2 - boost::math::lgamma(d.p1, NoThrow()) -
             d.p1 * std::log(d.p2);
    }
    case Family::weibull: {
      if (!(x > 0.0)) return kNegInf;
      const double lr = std::log(x / d.p2);
      return std::log(d.p1 / d.p2) + (d.p1 - 1.0) * lr - std::exp(d.p1 * lr);
    }
    case Family::logistic: {
      const double az = std::abs((x - d.p1) / d.p2);
      return -az - std::log(d.p2) - 2.0 * std::log1p(std::exp(-az));
    }
  }
  return kNegInf;
}

double cdf(const Distribution& d, double x) noexcept {
  if (!is_valid(d)) return std::numeric_limits<double>::quiet_NaN();
  namespace bm = boost::math;
  switch (d.family) {
    case Family::normal: return bm::cdf(bm::normal_distribution<double, NoThrow>(d.p1, d.p2), x);
    case Family::cauchy: return bm::cdf(bm::cauchy_distribution<double, NoThrow>(d.p1, d.p2), x);
    case Family::lognormal:
      return x > 0.0 ? bm::cdf(bm::lognormal_distribution<double, NoThrow>(d.p1, d.p2), x) : 0.0;
    case Family::gamma:
      return x > 0.0 ? bm::cdf(bm::gamma_distribution<double, NoThrow>(d.p1, d.p2), x) : 0.0;
    case Family::weibull:
      return x > 0.0 ? bm::cdf(bm::weibull_distribution<double, NoThrow>(d.p1, d.p2), x) : 0.0;
    case Family::logistic: return bm::cdf(bm::logistic_distribution<double, NoThrow>(d.p1, d.p2), x);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void SufficientStats::add(double x) noexcept {
  if (n == 0.0) {
    shift = x;
    min = x;
    max = x;
  }
  min = std::min(min, x);
  max = std::max(max, x);
  n += 1.0;
  sum += x;
  sum_sq += (x - shift) * (x - shift);
  if (x > 0.0) {
    const double lx = std::log(x);
    sum_log += lx;
    sum_log_sq += lx * lx;
  } else {
    all_positive = false;
  }
}

std::optional<Distribution> fit_from_stats(Family family, const SufficientStats& s) {
  // Identical samples have no spread; rounding would otherwise leave a tiny variance.
  if (s.n < 2.0 || !(s.max > s.min)) return std::nullopt;
  const double mean = s.sum / s.n;
  switch (family) {
    case Family::normal: {
      const double dm = mean - s.shift;
      const double var = s.sum_sq / s.n - dm * dm;
      return var > 0.0 ? make(family, mean, std::sqrt(var)) : std::nullopt;
    }
    case Family::lognormal: {
      if (!s.all_positive) return std::nullopt;
      const double m = s.sum_log / s.n;
      const double var = s.sum_log_sq / s.n - m * m;
      return var > 0.0 ? make(family, m, std::sqrt(var)) : std::nullopt;
    }
    case Family::gamma: {
      if (!s.all_positive || !(mean > 0.0)) return std::nullopt;
      // Newton on ln k - digamma(k) = ln(mean) - mean(ln x), from Minka's closed-form start.
      const double t = std::log(mean) - s.sum_log / s.n;
      if (!(t > 0.0)) return std::nullopt;
      double k = (3.0 - t + std::sqrt((t - 3.0) * (t - 3.0) + 24.0 * t)) / (12.0 * t);
      for (int it = 0; it < kMaxIterations; ++it) {
        const double f = std::log(k) - boost::math::digamma(k, NoThrow()) - t;
        const double df = 1.0 / k - boost::math::trigamma(k, NoThrow());
        double step = f / df;
        while (k - step <= 0.0) step *= 0.5;
        k -= step;
        if (std::abs(step) < 1e-12 * k) return make(family, k, mean / k);
      }
      return std::nullopt;
    }
    default: return std::nullopt;
  }
}

std::optional<Distribution> fit(Family family, std::span<const float> samples) {
  if (samples.size() < 2) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(samples.begin(), samples.end());
  if (!(*hi > *lo)) return std::nullopt;
  switch (family) {
    case Family::normal:
    case Family::lognormal:
    case Family::gamma: {
      SufficientStats s;
      for (const float v : samples) s.add(static_cast<double>(v));
      return fit_from_stats(family, s);
    }
    case Family::cauchy: return fit_cauchy(samples);
    case Family::weibull: return fit_weibull(samples);
    case Family::logistic: return fit_logistic(samples);
  }
  return std::nullopt;
}

double ks_statistic(const Distribution& d, std::span<const float> sorted) noexcept {
  if (sorted.empty()) return 1.0;
  const double n = static_cast<double>(sorted.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = cdf(d, static_cast<double>(sorted[i]));
    if (!std::isfinite(f)) return 1.0;
    const double lo = static_cast<double>(i) / n;
    const double hi = static_cast<double>(i + 1) / n;
    worst = std::max({worst, f - lo, hi - f});
  }
  return worst;
}

std::optional<BestFit> best_fit(std::span<const float> sorted, const SufficientStats& stats) {
  std::optional<BestFit> best;
  for (const Family f : kFamilies) {
    std::optional<Distribution> d =
        (f == Family::normal || f == Family::lognormal || f == Family::gamma) ? fit_from_stats(f, stats)
                                                                               : fit(f, sorted);
    if (!d) continue;
    const double ks = ks_statistic(*d, sorted);
    if (!best || ks < best->ks) best = BestFit{*d, ks};
  }
  return best;
}

}  // namespace footing::intensity
