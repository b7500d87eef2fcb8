// The six candidate families of a bin's intensity distribution (paper 002, III-B), their
// maximum-likelihood fits and the Kolmogorov-Smirnov statistic that chooses between them.
//
// Parameters, per family (p1, p2):
//   normal    (mean, standard deviation)          support: all x
//   cauchy    (location, scale)                   support: all x
//   lognormal (mean of ln x, sd of ln x)          support: x > 0
//   gamma     (shape k, scale theta)              support: x > 0
//   weibull   (shape k, scale lambda)             support: x > 0
//   logistic  (location, scale s)                 support: all x
// The second parameter is a scale in every family and must be finite and > 0; gamma's and
// Weibull's shape must be too. `is_valid` checks this; the model loader refuses anything else.
//
// Fits are for the training path: they may allocate (the KS statistic sorts a copy) and
// are not real-time. `log_density` is the real-time path: no allocation, no exceptions.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace footing::intensity {

enum class Family : std::uint8_t {
  normal = 0,
  cauchy = 1,
  lognormal = 2,
  gamma = 3,
  weibull = 4,
  logistic = 5,
};

inline constexpr std::array<Family, 6> kFamilies = {Family::normal,  Family::cauchy,
                                                    Family::lognormal, Family::gamma,
                                                    Family::weibull, Family::logistic};

constexpr std::string_view to_string(Family f) noexcept {
  switch (f) {
    case Family::normal: return "normal";
    case Family::cauchy: return "cauchy";
    case Family::lognormal: return "lognormal";
    case Family::gamma: return "gamma";
    case Family::weibull: return "weibull";
    case Family::logistic: return "logistic";
  }
  return "invalid";
}

constexpr std::optional<Family> family_from_string(std::string_view s) noexcept {
  for (const Family f : kFamilies) {
    if (to_string(f) == s) return f;
  }
  return std::nullopt;
}

// True when the family needs strictly positive data (ln x appears in its density).
constexpr bool needs_positive(Family f) noexcept {
  return f == Family::lognormal || f == Family::gamma || f == Family::weibull;
}

struct Distribution {
  Family family = Family::normal;
  double p1 = 0.0;
  double p2 = 1.0;
};

// Finite parameters, positive scale (and positive shape for gamma and Weibull).
[[nodiscard]] bool is_valid(const Distribution& d) noexcept;

// Natural log of the density at x; -infinity outside the support. Uses Boost.Math's
// special functions where needed (lgamma); for the hot path see classifier.hpp, which
// precomputes the constants. No allocation, no exceptions.
[[nodiscard]] double log_density(const Distribution& d, double x) noexcept;

// Cumulative distribution function (Boost.Math). No allocation; returns NaN for an
// invalid distribution instead of throwing.
[[nodiscard]] double cdf(const Distribution& d, double x) noexcept;

// Maximum-likelihood fit of one family to the samples. nullopt when the family cannot
// describe them (fewer than 2 samples, zero spread, non-positive data for a positive
// family, or an iteration that did not converge). Normal and lognormal are closed form;
// gamma is Newton on the sufficient statistics (mean x, mean ln x); Weibull is Newton on
// the shape; Cauchy is the EM fixed point of the t(1) likelihood; logistic is Newton,
// alternating location and scale. Each iterative fit is bounded (200 iterations).
[[nodiscard]] std::optional<Distribution> fit(Family family, std::span<const float> samples);

// Summary statistics that the closed-form fits need, accumulated over all of a bin's
// readings (the iterative fits may see only a subsample; see docs/intensity-model.md).
struct SufficientStats {
  double n = 0.0;
  double sum = 0.0;
  double sum_sq = 0.0;      // sum of (x - shift)^2 with shift = first sample, for accuracy
  double shift = 0.0;
  double sum_log = 0.0;     // sum of ln x over positive samples
  double sum_log_sq = 0.0;  // sum of (ln x)^2
  double min = 0.0;
  double max = 0.0;
  bool all_positive = true;

  void add(double x) noexcept;
};

// Closed-form or sufficient-statistics fit (normal, lognormal, gamma); nullopt for the
// others or when the statistics cannot support the family.
[[nodiscard]] std::optional<Distribution> fit_from_stats(Family family, const SufficientStats& s);

// Kolmogorov-Smirnov statistic sup |F_n(x) - F(x)| of sorted samples against d.
// `sorted` must be sorted ascending. Returns 1 for empty input.
[[nodiscard]] double ks_statistic(const Distribution& d, std::span<const float> sorted) noexcept;

// The family with the lowest KS statistic among those that fit, with that statistic.
struct BestFit {
  Distribution dist;
  double ks = 1.0;
};
// `sorted` is the (sub)sample used for the iterative fits and the KS statistic; `stats`
// covers every reading and serves the closed-form fits. nullopt if no family fits.
[[nodiscard]] std::optional<BestFit> best_fit(std::span<const float> sorted, const SufficientStats& stats);

}  // namespace footing::intensity
