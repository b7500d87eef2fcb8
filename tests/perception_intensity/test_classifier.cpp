// Classifiers: behaviour on a hand-built model, Bayes-optimality on synthetic readings
// drawn from known per-bin distributions, and the no-allocation contract.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "footing/intensity/classifier.hpp"
#include "footing/intensity/train.hpp"
#include "alloc_counter.hpp"
#include "synthetic.hpp"

using namespace footing;
using namespace footing::intensity;

namespace {

// Two materials on 1.00..1.10 m: "grass" N(100, 10), "metal" N(200, 40); metal has no
// valid bin from 1.05 m on.
IntensityModel hand_model() {
  IntensityModel m;
  m.range_lo_m = 1.0;
  m.bin_m = 0.01;
  m.bin_count = 10;
  const struct {
    const char* name;
    double mean, sd;
    std::uint32_t valid_bins;
  } spec[] = {{"grass", 100.0, 10.0, 10}, {"metal", 200.0, 40.0, 5}};
  for (const auto& s : spec) {
    MaterialModel mat;
    mat.name = s.name;
    mat.terrain = terrain_for_material_name(s.name);
    mat.bins.resize(10);
    for (std::uint32_t b = 0; b < s.valid_bins; ++b) {
      mat.bins[b].valid = true;
      mat.bins[b].mean = s.mean;
      mat.bins[b].stddev = s.sd;
      mat.bins[b].dist = Distribution{Family::normal, s.mean, s.sd};
    }
    m.materials.push_back(mat);
  }
  return m;
}

// The truth for the synthetic tests: three materials in three families whose intensity
// drifts with range. Materials 0 and 1 share their mean curve and differ only in spread,
// which the Simple classifier cannot see and the density-based ones can.
Distribution truth(std::size_t material, double range_m) {
  const double t = range_m - 1.0;
  switch (material) {
    case 0: return {Family::normal, 900.0 + 500.0 * t, 160.0};
    case 1: return {Family::gamma, 400.0, (900.0 + 500.0 * t) / 400.0};
    default: return {Family::logistic, 1400.0 - 300.0 * t, 50.0};
  }
}

constexpr double kLo = 1.0, kHi = 1.3;

const IntensityModel& trained() {
  static const IntensityModel model = [] {
    const auto r = intensity::test::make_readings({"grass", "sand", "concrete"}, kLo, kHi, 21000, truth, 42);
    return train(r.input(), TrainingOptions{}).value();
  }();
  return model;
}

int oracle(const std::vector<float>& range, const std::vector<float>& intensity) {
  double best = -std::numeric_limits<double>::infinity();
  int arg = -1;
  for (int m = 0; m < 3; ++m) {
    double s = 0.0;
    for (std::size_t i = 0; i < range.size(); ++i) {
      s += log_density(truth(static_cast<std::size_t>(m), static_cast<double>(range[i])), static_cast<double>(intensity[i]));
    }
    if (s > best) {
      best = s;
      arg = m;
    }
  }
  return arg;
}

}  // namespace

TEST_CASE("simple picks the nearest mean curve, probability the highest density", "[intensity][classifier]") {
  const Classifier c(hand_model());
  // 140: nearer grass's mean (40 vs 60) but 4 sd from grass and 1.5 sd from metal.
  CHECK(c.classify_point(1.02F, 140.0F, Method::simple).material == 0);
  CHECK(c.classify_point(1.02F, 140.0F, Method::simple).margin == Approx(20.0F));
  CHECK(c.classify_point(1.02F, 140.0F, Method::probability).material == 1);
  CHECK(c.classify_point(1.02F, 100.0F, Method::probability).material == 0);
  CHECK(c.terrain_of(1) == TerrainClass::metal);
}

TEST_CASE("outside the trained range the answer is unknown", "[intensity][classifier]") {
  const Classifier c(hand_model());
  for (const Method m : {Method::simple, Method::probability, Method::likelihood}) {
    CHECK(c.classify_point(0.99F, 100.0F, m).material == kUnknownMaterial);
    CHECK(c.classify_point(1.10F, 100.0F, m).material == kUnknownMaterial);
    CHECK(c.classify_point(std::nanf(""), 100.0F, m).material == kUnknownMaterial);
    CHECK(c.classify_point(1.02F, std::nanf(""), m).material == kUnknownMaterial);
  }
  // From 1.05 m metal has no bin: it is not a candidate, grass is the only one.
  const PointLabel p = c.classify_point(1.07F, 200.0F, Method::probability);
  CHECK(p.material == 0);
  CHECK(std::isinf(p.margin));
  const float r[] = {0.5F, 0.6F};
  const float x[] = {100.0F, 100.0F};
  const SegmentLabel s = c.classify_segment(r, x, Method::likelihood);
  CHECK(s.terrain == TerrainClass::unknown);
  CHECK(s.points_used == 0);
  CHECK(s.points_skipped == 2);
}

TEST_CASE("majority and probability-vote take the plurality; skipped points are counted", "[intensity][classifier]") {
  const Classifier c(hand_model());
  const float r[] = {1.01F, 1.02F, 1.03F, 1.04F, 1.00F, 2.0F};
  const float x[] = {100.0F, 105.0F, 140.0F, 220.0F, 95.0F, 100.0F};
  const SegmentLabel maj = c.classify_segment(r, x, Method::majority);
  CHECK(maj.material == 0);  // simple: 100, 105, 140, 95 -> grass; 220 -> metal
  CHECK(maj.terrain == TerrainClass::grass);
  CHECK(maj.points_used == 5);
  CHECK(maj.points_skipped == 1);
  CHECK(maj.margin == Approx(3.0 / 5.0));
  const SegmentLabel pv = c.classify_segment(r, x, Method::probability_vote);
  CHECK(pv.material == 0);  // probability: 140 and 220 -> metal, three grass
  CHECK(pv.margin == Approx(1.0 / 5.0));
  // classify_segment with a point method votes with it.
  CHECK(c.classify_segment(r, x, Method::simple).margin == maj.margin);
}

TEST_CASE("likelihood rejects a segment whose margin is below the threshold", "[intensity][classifier]") {
  const float r[] = {1.01F, 1.02F};
  const float x[] = {140.0F, 150.0F};
  ClassifierOptions none;
  none.min_likelihood_margin_nats = 0.0;
  const Classifier plain(hand_model(), none);
  const SegmentLabel s = plain.classify_segment(r, x, Method::likelihood);
  REQUIRE(s.material == 1);
  REQUIRE(s.margin > 5.0F);
  ClassifierOptions strict;
  strict.min_likelihood_margin_nats = static_cast<double>(s.margin) + 1.0;
  const Classifier c(hand_model(), strict);
  const SegmentLabel t = c.classify_segment(r, x, Method::likelihood);
  CHECK(t.material == kUnknownMaterial);
  CHECK(t.terrain == TerrainClass::unknown);
  CHECK(t.best == 1);
  CHECK(t.margin == Approx(s.margin));
  // A prior shifts the decision by exactly its log ratio.
  ClassifierOptions prior = none;
  prior.log_prior[0] = static_cast<double>(s.margin) + 0.5;
  CHECK(Classifier(hand_model(), prior).classify_segment(r, x, Method::likelihood).material == 0);
}

TEST_CASE("one stray reading cannot veto a material in the likelihood", "[intensity][classifier]") {
  // Nine readings near grass and one 30 sd away from grass: the cap bounds its weight.
  std::vector<float> r(10, 1.02F);
  std::vector<float> x = {100, 98, 103, 101, 97, 99, 102, 100, 104, 400};
  ClassifierOptions capped_options;
  capped_options.min_likelihood_margin_nats = 0.0;
  const Classifier capped(hand_model(), capped_options);
  CHECK(capped.classify_segment(r, x, Method::likelihood).material == 0);
  capped_options.contamination = 0.0;  // the cap alone
  ClassifierOptions plain = capped_options;
  plain.max_point_log_ratio_nats = std::numeric_limits<double>::infinity();
  CHECK(Classifier(hand_model(), plain).classify_segment(r, x, Method::likelihood).material == 1);
}

namespace {

// Three materials on 1.00..1.10 m as on the bench (docs/intensity-model.md, "Mixed
// segments"): a dim narrow "concrete" N(50, 10), a bright narrow "grass" N(100, 10) and
// a wide "metal" N(70, 25) between them.
IntensityModel three_material_model() {
  IntensityModel m;
  m.range_lo_m = 1.0;
  m.bin_m = 0.01;
  m.bin_count = 10;
  const struct {
    const char* name;
    double mean, sd;
  } spec[] = {{"grass", 100.0, 10.0}, {"concrete", 50.0, 10.0}, {"metal", 70.0, 25.0}};
  for (const auto& s : spec) {
    MaterialModel mat;
    mat.name = s.name;
    mat.terrain = terrain_for_material_name(s.name);
    mat.bins.resize(10);
    for (auto& b : mat.bins) {
      b.valid = true;
      b.mean = s.mean;
      b.stddev = s.sd;
      b.dist = Distribution{Family::normal, s.mean, s.sd};
    }
    m.materials.push_back(mat);
  }
  return m;
}

// A segment of `main_n` readings of material N(main_mean, 10) and `stray_n` of N(stray_mean, 10).
void mixed_segment(double main_mean, int main_n, double stray_mean, int stray_n, std::uint64_t seed,
                   std::vector<float>& r, std::vector<float>& x) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 10.0);
  r.assign(static_cast<std::size_t>(main_n + stray_n), 1.04F);
  x.clear();
  for (int i = 0; i < main_n; ++i) x.push_back(static_cast<float>(main_mean + z(rng)));
  for (int i = 0; i < stray_n; ++i) x.push_back(static_cast<float>(stray_mean + z(rng)));
}

}  // namespace

TEST_CASE("a segment spilling over into a second material is not given the widest material",
          "[intensity][classifier]") {
  // 90 concrete readings and 10 grass readings (a colour segment across the edge of a
  // lawn). Under the independent-points sum each grass reading is worth ~10 nats to the
  // wide metal over concrete (capped at 12), more than the concrete readings' ~0.8 nats
  // each: metal wins. The contamination model bounds a stray reading's weight.
  std::vector<float> r, x;
  int plain_metal = 0, default_concrete = 0;
  ClassifierOptions plain_options;
  plain_options.contamination = 0.0;
  const Classifier plain(three_material_model(), plain_options);
  const Classifier robust(three_material_model());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    mixed_segment(50.0, 90, 100.0, 10, seed, r, x);
    plain_metal += plain.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::metal;
    default_concrete += robust.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::concrete;
  }
  CHECK(plain_metal >= 15);        // the failure the default removes
  CHECK(default_concrete == 20);
}

TEST_CASE("a segment that is 30 % another material keeps its majority's class: the share is fitted",
          "[intensity][classifier]") {
  // 70 concrete readings and 30 grass readings. The default fixed share still lets the
  // wide metal explain both halves best; fitting the share to the segment explains the
  // grass as grass under "mostly concrete".
  std::vector<float> r, x;
  const Classifier fixed(three_material_model());
  ClassifierOptions fit_options;
  fit_options.contamination = 0.05;
  fit_options.contamination_iterations = 3;
  const Classifier fitted(three_material_model(), fit_options);
  int fixed_metal = 0, fitted_concrete = 0, fitted_grass = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    mixed_segment(50.0, 70, 100.0, 30, seed, r, x);
    fixed_metal += fixed.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::metal;
    fitted_concrete += fitted.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::concrete;
    mixed_segment(100.0, 65, 50.0, 35, seed, r, x);
    fitted_grass += fitted.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::grass;
  }
  CHECK(fixed_metal >= 10);  // the failure the fit removes (13 of 20 here)
  CHECK(fitted_concrete == 20);
  CHECK(fitted_grass == 20);
}

TEST_CASE("the likelihood's scratch changes nothing but speed", "[intensity][classifier]") {
  ClassifierOptions fit_options;
  fit_options.contamination_iterations = 3;
  const Classifier c(three_material_model(), fit_options);
  SegmentScratch big(200), small(10);
  REQUIRE(big.capacity_points() == 200);
  std::vector<float> r, x;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    mixed_segment(50.0, 60, 100.0, 40, seed, r, x);
    x[3] = std::numeric_limits<float>::quiet_NaN();  // skipped, counted
    const SegmentLabel none = c.classify_segment(r, x, Method::likelihood);
    const SegmentLabel with = c.classify_segment(r, x, Method::likelihood, &big);
    const SegmentLabel over = c.classify_segment(r, x, Method::likelihood, &small);  // 100 > 10: recomputed
    CHECK(with.material == none.material);
    CHECK(over.material == none.material);
    CHECK(with.margin == none.margin);
    CHECK(over.margin == none.margin);
    CHECK(with.points_used == 99);
    CHECK(with.points_skipped == 1);
    CHECK(over.points_skipped == 1);
  }
}

TEST_CASE("contamination leaves pure segments to their material, metal included", "[intensity][classifier]") {
  const Classifier robust(three_material_model());
  std::vector<float> r, x;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    mixed_segment(50.0, 30, 0.0, 0, seed, r, x);
    CHECK(robust.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::concrete);
    mixed_segment(100.0, 30, 0.0, 0, seed, r, x);
    CHECK(robust.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::grass);
  }
  // Metal readings: N(70, 25).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> metal(70.0, 25.0);
  for (int s = 0; s < 20; ++s) {
    r.assign(30, 1.04F);
    x.clear();
    for (int i = 0; i < 30; ++i) x.push_back(static_cast<float>(metal(rng)));
    CHECK(robust.classify_segment(r, x, Method::likelihood).terrain == TerrainClass::metal);
  }
}

TEST_CASE("probability reaches the Bayes-optimal point accuracy", "[intensity][classifier][bayes]") {
  const Classifier c(trained());
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> range(kLo, kHi);
  std::uniform_int_distribution<int> which(0, 2);
  int n = 0, bayes_ok = 0, prob_ok = 0, simple_ok = 0;
  for (int i = 0; i < 10000; ++i) {
    const int m = which(rng);
    const float rr = static_cast<float>(range(rng));
    const float x = static_cast<float>(
        intensity::test::draw(truth(static_cast<std::size_t>(m), static_cast<double>(rr)), rng));
    ++n;
    bayes_ok += oracle({rr}, {x}) == m;
    prob_ok += c.classify_point(rr, x, Method::probability).material == m;
    simple_ok += c.classify_point(rr, x, Method::simple).material == m;
  }
  const double bayes = bayes_ok / double(n), prob = prob_ok / double(n), simple = simple_ok / double(n);
  INFO("bayes " << bayes << " probability " << prob << " simple " << simple);
  REQUIRE(bayes > 0.5);  // the problem is neither trivial ...
  REQUIRE(bayes < 0.9);  // ... nor easy
  CHECK(prob == Approx(bayes).margin(0.01));
  CHECK(simple < prob);
}

TEST_CASE("likelihood reaches the Bayes-optimal segment accuracy; votes do not", "[intensity][classifier][bayes]") {
  ClassifierOptions always;  // the Bayes decision never abstains
  always.min_likelihood_margin_nats = 0.0;
  const Classifier c(trained(), always);
  ClassifierOptions plain_sum = always;  // the independent-points sum itself
  plain_sum.contamination = 0.0;
  const Classifier plain(trained(), plain_sum);
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> range(kLo, kHi);
  std::uniform_int_distribution<int> which(0, 2);
  int n = 0, bayes_ok = 0, lik_ok = 0, plain_ok = 0, vote_ok = 0, maj_ok = 0;
  std::vector<float> r(4), x(4);
  for (int s = 0; s < 4000; ++s) {
    const int m = which(rng);
    for (std::size_t i = 0; i < r.size(); ++i) {
      r[i] = static_cast<float>(range(rng));
      x[i] = static_cast<float>(
          intensity::test::draw(truth(static_cast<std::size_t>(m), static_cast<double>(r[i])), rng));
    }
    ++n;
    bayes_ok += oracle(r, x) == m;
    lik_ok += c.classify_segment(r, x, Method::likelihood).material == m;
    plain_ok += plain.classify_segment(r, x, Method::likelihood).material == m;
    vote_ok += c.classify_segment(r, x, Method::probability_vote).material == m;
    maj_ok += c.classify_segment(r, x, Method::majority).material == m;
  }
  const double bayes = bayes_ok / double(n), lik = lik_ok / double(n), lik_plain = plain_ok / double(n);
  const double vote = vote_ok / double(n), maj = maj_ok / double(n);
  INFO("bayes " << bayes << " likelihood " << lik << " (contamination 0: " << lik_plain << ") probability-vote "
                << vote << " majority " << maj);
  REQUIRE(bayes < 0.97);
  // The plain sum is the Bayes decision up to the model's fit; the default's contamination
  // (a stray reading's weight bounded) may cost a little on these 4-point pure segments.
  CHECK(lik_plain == Approx(bayes).margin(0.01));
  CHECK(lik == Approx(bayes).margin(0.015));
  CHECK(vote < lik);
  CHECK(maj < vote);
}

TEST_CASE("classifying points and segments allocates nothing", "[intensity][classifier]") {
  const Classifier c(trained());
  std::vector<float> r(1000), x(1000);
  std::vector<PointLabel> out(1000);
  SegmentScratch scratch(1000);
  std::mt19937_64 rng(1);
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i] = static_cast<float>(0.9 + 0.5 * std::uniform_real_distribution<double>()(rng));
    x[i] = static_cast<float>(intensity::test::draw(truth(i % 3, 1.1), rng));
  }
  const footing::test::AllocationCounter counter;
  long labelled = c.classify_segment(r, x, Method::likelihood, &scratch).points_used;
  for (const Method m : {Method::simple, Method::probability, Method::majority, Method::probability_vote,
                         Method::likelihood}) {
    labelled += c.classify_segment(r, x, m).points_used;
    c.classify_points(r, x, m, out);
    labelled += c.classify_point(r[0], x[0], m).material;
  }
  CHECK(counter.allocations() == 0);
  CHECK(labelled > 0);
}
