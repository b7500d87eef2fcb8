// The incidence experiment's harness (bench/intensity/incidence_harness.hpp): with no
// incidence bins it scores exactly as the library's classifiers; with bins it wins where
// intensity depends on incidence and does not where it does not.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "incidence_harness.hpp"

using namespace footing::intensity;
using namespace footing::intensity::bench;

namespace {

struct Data {
  std::vector<float> range_m, intensity, incidence_rad;
  std::vector<std::uint16_t> material;
  std::vector<std::uint32_t> segment;
  std::vector<std::string> names{"a", "b"};
  TrainingInput input() const { return {range_m, intensity, material, names}; }
  TestSet test() const { return {range_m, intensity, incidence_rad, material, segment}; }
};

// Two materials over 0.5-1.0 m, incidence uniform in 0-80 degrees, segments of 10 rows of
// one material at one incidence. With `incidence_matters`, material a is bright (1000)
// below 40 degrees and dim (600) above, b the opposite, so over all incidences both have
// the same mixture and range alone cannot tell them apart; otherwise a is 1000 and b 900
// everywhere. Spread 60.
Data make(bool incidence_matters, std::size_t per_material, std::uint64_t seed) {
  Data d;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(0.5, 1.0), inc(0.0, 80.0 * std::numbers::pi / 180.0);
  std::normal_distribution<double> noise(0.0, 60.0);
  double theta = 0.0;
  for (std::uint16_t m = 0; m < 2; ++m) {
    for (std::size_t i = 0; i < per_material; ++i) {
      if (i % 10 == 0) theta = inc(rng);
      const bool steep = theta < 40.0 * std::numbers::pi / 180.0;
      double mean = m == 0 ? 1000.0 : 900.0;
      if (incidence_matters) mean = (steep == (m == 0)) ? 1000.0 : 600.0;
      d.range_m.push_back(static_cast<float>(range(rng)));
      d.intensity.push_back(static_cast<float>(mean + noise(rng)));
      d.incidence_rad.push_back(static_cast<float>(theta));
      d.material.push_back(m);
      d.segment.push_back(static_cast<std::uint32_t>(d.segment.size() / 10));
    }
  }
  return d;
}

TrainingOptions options() {
  TrainingOptions o;
  o.bin_m = 0.05;
  o.min_per_bin = 200;
  return o;
}

}  // namespace

TEST_CASE("quantile edges split the incidence into equal counts") {
  const std::vector<float> inc{0.1F, 0.2F, 0.3F, 0.4F, 0.5F, 0.6F, 0.7F, 0.8F};
  const auto e = quantile_edges(inc, 4);
  REQUIRE(e.size() == 3);
  CHECK(e[0] == Approx(0.3));
  CHECK(e[1] == Approx(0.5));
  CHECK(e[2] == Approx(0.7));
  CHECK(quantile_edges(inc, 1).empty());
  // Ties merge: all equal gives no interior edge above the first.
  const std::vector<float> same(10, 0.5F);
  CHECK(quantile_edges(same, 4).size() == 1);
}

TEST_CASE("with no incidence bins the harness scores as the library's classifiers") {
  const Data train = make(true, 20000, 1);
  const Data test = make(true, 2000, 2);
  const auto km = KeyedModel::train(train.input(), train.incidence_rad, {}, options());
  REQUIRE(km.has_value());
  REQUIRE(km->bins() == 1);
  std::vector<std::pair<std::int8_t, float>> labels;
  const Score s = evaluate(*km, test.test(), &labels);

  const auto model = footing::intensity::train(train.input(), options());
  REQUIRE(model.has_value());
  const Classifier c(*model);
  std::size_t right = 0;
  for (std::size_t i = 0; i < test.range_m.size(); ++i) {
    const PointLabel p = c.classify_point(test.range_m[i], test.intensity[i], Method::probability);
    right += p.material == static_cast<std::int8_t>(test.material[i]) ? 1U : 0U;
  }
  CHECK(s.points_correct == right);
  REQUIRE(labels.size() == test.range_m.size() / 10);
  std::size_t seg_right = 0;
  for (std::size_t g = 0; g < labels.size(); ++g) {
    const std::span<const float> r(test.range_m.data() + 10 * g, 10), x(test.intensity.data() + 10 * g, 10);
    const SegmentLabel l = c.classify_segment(r, x, Method::likelihood);
    CHECK(labels[g].first == l.best);
    CHECK(labels[g].second == Approx(l.margin).epsilon(1e-5));
    seg_right += l.best == static_cast<std::int8_t>(test.material[10 * g]) ? 1U : 0U;
  }
  CHECK(s.segments_correct == seg_right);
  CHECK(s.segments == labels.size());
}

TEST_CASE("incidence bins win where intensity depends on incidence") {
  const Data train = make(true, 20000, 3);
  const Data test = make(true, 4000, 4);
  const IncidenceEdges edges{40.0 * std::numbers::pi / 180.0};
  const auto range_only = KeyedModel::train(train.input(), train.incidence_rad, {}, options());
  const auto keyed = KeyedModel::train(train.input(), train.incidence_rad, edges, options());
  REQUIRE(range_only.has_value());
  REQUIRE(keyed.has_value());
  REQUIRE(keyed->bins() == 2);
  CHECK(keyed->bin_of(0.1F) == 0);
  CHECK(keyed->bin_of(1.0F) == 1);
  const Score a = evaluate(*range_only, test.test());
  const Score b = evaluate(*keyed, test.test());
  // Range only sees two equal mixtures: about chance. Keyed: 1000 against 600 with sd 60.
  CHECK(a.point_accuracy() < 0.6);
  CHECK(b.point_accuracy() > 0.99);
  CHECK(b.segment_accuracy() > 0.99);
  CHECK(b.points_fallback == 0);
}

TEST_CASE("incidence bins do not help where intensity does not depend on incidence") {
  const Data train = make(false, 20000, 5);
  const Data test = make(false, 4000, 6);
  const auto range_only = KeyedModel::train(train.input(), train.incidence_rad, {}, options());
  const auto keyed = KeyedModel::train(train.input(), train.incidence_rad,
                                       quantile_edges(train.incidence_rad, 4), options());
  REQUIRE(range_only.has_value());
  REQUIRE(keyed.has_value());
  REQUIRE(keyed->bins() == 4);
  const Score a = evaluate(*range_only, test.test());
  const Score b = evaluate(*keyed, test.test());
  CHECK(a.point_accuracy() > 0.75);  // 1000 vs 900 with sd 60: Bayes 0.80
  CHECK(std::abs(b.point_accuracy() - a.point_accuracy()) < 0.02);
}

TEST_CASE("a material unknown in an incidence cell backs off to its range-only density") {
  // Material b has no readings above 40 degrees: in that cell only a is known, so b must
  // take its range-only density instead of being ruled out.
  Data train = make(false, 20000, 7);
  Data kept;
  for (std::size_t i = 0; i < train.range_m.size(); ++i) {
    if (train.material[i] == 1 &&
        static_cast<double>(train.incidence_rad[i]) >= 40.0 * std::numbers::pi / 180.0)
      continue;
    kept.range_m.push_back(train.range_m[i]);
    kept.intensity.push_back(train.intensity[i]);
    kept.incidence_rad.push_back(train.incidence_rad[i]);
    kept.material.push_back(train.material[i]);
  }
  const auto keyed =
      KeyedModel::train(kept.input(), kept.incidence_rad, {40.0 * std::numbers::pi / 180.0}, options());
  REQUIRE(keyed.has_value());
  std::array<double, kMaxMaterials> lp{};
  bool backed_off = false;
  REQUIRE(keyed->log_densities(0.75F, 900.0F, 1.2F, lp, backed_off));
  CHECK(backed_off);
  CHECK(std::isfinite(lp[0]));
  CHECK(std::isfinite(lp[1]));
  CHECK(lp[1] > lp[0]);  // 900 is b's mean
  REQUIRE(keyed->log_densities(0.75F, 900.0F, 0.2F, lp, backed_off));
  CHECK_FALSE(backed_off);
}
