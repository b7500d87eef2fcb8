// Maximum-likelihood fits recover known parameters; KS picks the generating family.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/cauchy.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/logistic.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>

#include "footing/intensity/distribution.hpp"
#include "synthetic.hpp"

using namespace footing::intensity;

namespace {

double boost_pdf(const Distribution& d, double x) {
  namespace bm = boost::math;
  switch (d.family) {
    case Family::normal: return bm::pdf(bm::normal_distribution<>(d.p1, d.p2), x);
    case Family::cauchy: return bm::pdf(bm::cauchy_distribution<>(d.p1, d.p2), x);
    case Family::lognormal: return bm::pdf(bm::lognormal_distribution<>(d.p1, d.p2), x);
    case Family::gamma: return bm::pdf(bm::gamma_distribution<>(d.p1, d.p2), x);
    case Family::weibull: return bm::pdf(bm::weibull_distribution<>(d.p1, d.p2), x);
    case Family::logistic: return bm::pdf(bm::logistic_distribution<>(d.p1, d.p2), x);
  }
  return 0.0;
}

// Parameters for which the six families look different from each other.
const Distribution kTruth[] = {
    {Family::normal, 1200.0, 300.0}, {Family::cauchy, 1200.0, 40.0}, {Family::lognormal, 7.0, 0.6},
    {Family::gamma, 2.5, 400.0},     {Family::weibull, 0.8, 1000.0}, {Family::logistic, 1200.0, 60.0},
};

}  // namespace

TEST_CASE("log_density agrees with Boost.Math's pdf", "[intensity][distribution]") {
  for (const Distribution& d : kTruth) {
    for (const double x : {50.0, 400.0, 1100.0, 1200.0, 1500.0, 4000.0}) {
      INFO(to_string(d.family) << " at " << x);
      CHECK(log_density(d, x) == Approx(std::log(boost_pdf(d, x))).epsilon(1e-9));
    }
  }
  CHECK(log_density(Distribution{Family::gamma, 2.0, 1.0}, -1.0) == -std::numeric_limits<double>::infinity());
}

TEST_CASE("each maximum-likelihood fit recovers the parameters it was drawn with", "[intensity][distribution]") {
  std::uint64_t seed = 11;
  for (const Distribution& truth : kTruth) {
    const auto samples = test::draw_n(truth, 20000, seed++);
    const auto fitted = fit(truth.family, samples);
    INFO(to_string(truth.family));
    REQUIRE(fitted.has_value());
    CHECK(fitted->family == truth.family);
    // 20000 samples: standard errors are well under 2% for every family here.
    CHECK(fitted->p1 == Approx(truth.p1).epsilon(0.03));
    CHECK(fitted->p2 == Approx(truth.p2).epsilon(0.03));
  }
}

TEST_CASE("the fit is the likelihood maximum, not merely close to the truth", "[intensity][distribution]") {
  // Perturbing any fitted parameter by 1% must lower the log-likelihood.
  std::uint64_t seed = 101;
  for (const Distribution& truth : kTruth) {
    const auto samples = test::draw_n(truth, 3000, seed++);
    const auto fitted = fit(truth.family, samples);
    REQUIRE(fitted.has_value());
    const auto loglik = [&](const Distribution& d) {
      double s = 0.0;
      for (const float v : samples) s += log_density(d, static_cast<double>(v));
      return s;
    };
    const double at_max = loglik(*fitted);
    for (const double f : {0.99, 1.01}) {
      INFO(to_string(truth.family) << " factor " << f);
      Distribution a = *fitted;
      a.p1 = a.p1 * f;
      CHECK(loglik(a) < at_max);
      Distribution b = *fitted;
      b.p2 = b.p2 * f;
      CHECK(loglik(b) < at_max);
    }
  }
}

TEST_CASE("KS selection picks the generating family where the families are distinguishable", "[intensity][distribution]") {
  std::uint64_t seed = 1000;
  for (const Distribution& truth : kTruth) {
    auto samples = test::draw_n(truth, 5000, seed++);
    SufficientStats stats;
    for (const float v : samples) stats.add(static_cast<double>(v));
    std::sort(samples.begin(), samples.end());
    const auto best = best_fit(samples, stats);
    INFO("generated " << to_string(truth.family));
    REQUIRE(best.has_value());
    CHECK(to_string(best->dist.family) == to_string(truth.family));
    CHECK(best->ks < 0.02);
  }
}

TEST_CASE("families that cannot describe the data are not fitted", "[intensity][distribution]") {
  const std::vector<float> constant(100, 5.0F);
  for (const Family f : kFamilies) CHECK_FALSE(fit(f, constant).has_value());
  const std::vector<float> with_zero = {0.0F, 1.0F, 2.0F, 3.0F};
  CHECK_FALSE(fit(Family::lognormal, with_zero).has_value());
  CHECK_FALSE(fit(Family::gamma, with_zero).has_value());
  CHECK_FALSE(fit(Family::weibull, with_zero).has_value());
  CHECK(fit(Family::normal, with_zero).has_value());
  CHECK_FALSE(fit(Family::normal, std::vector<float>{1.0F}).has_value());
}

TEST_CASE("KS statistic of a perfect and of a wrong fit", "[intensity][distribution]") {
  // Quantiles at (i + 0.5) / n: the statistic is exactly 1 / (2n).
  const Distribution d{Family::logistic, 0.0, 1.0};
  std::vector<float> q;
  for (int i = 0; i < 100; ++i) {
    const double p = (i + 0.5) / 100.0;
    q.push_back(static_cast<float>(std::log(p / (1.0 - p))));
  }
  CHECK(ks_statistic(d, q) == Approx(0.005).margin(1e-6));
  CHECK(ks_statistic(Distribution{Family::logistic, 5.0, 1.0}, q) > 0.8);
  CHECK(ks_statistic(d, std::span<const float>{}) == 1.0);
}

TEST_CASE("validity of parameters", "[intensity][distribution]") {
  CHECK(is_valid(Distribution{Family::normal, -3.0, 1.0}));
  CHECK_FALSE(is_valid(Distribution{Family::normal, 0.0, 0.0}));
  CHECK_FALSE(is_valid(Distribution{Family::normal, 0.0, -1.0}));
  CHECK_FALSE(is_valid(Distribution{Family::cauchy, std::nan(""), 1.0}));
  CHECK_FALSE(is_valid(Distribution{Family::gamma, 0.0, 1.0}));
  CHECK_FALSE(is_valid(Distribution{Family::weibull, 2.0, std::numeric_limits<double>::infinity()}));
  for (const Family f : kFamilies) CHECK(family_from_string(to_string(f)) == f);
  CHECK_FALSE(family_from_string("poisson").has_value());
}
