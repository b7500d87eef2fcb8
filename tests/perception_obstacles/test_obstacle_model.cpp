// The obstacle model file (obstacle_model.hpp; docs/file-formats.md, "Obstacle model
// file") and the in-memory decision (obstacle_classifier.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "alloc_counter.hpp"
#include "footing/obstacles/obstacle_classifier.hpp"
#include "footing/obstacles/obstacle_model.hpp"

using namespace footing;
using namespace footing::obstacles;

namespace {

// An rbf model by hand: two features (f10, f15), one soft support vector at (-1, -1) and
// one hard at (+1, +1) in scaled units, coefficients +1 / -1, rho 0: a point nearer the
// soft vector is soft.
ObstacleModel two_vector_model() {
  ObstacleModel m;
  m.kernel = KernelKind::rbf;
  m.gamma = 0.5;
  m.cost = 10.0;
  m.features = {Feature::eigen_max, Feature::connected_width};
  m.offset = {0.01, 0.5};
  m.scale = {0.005, 0.25};
  m.classes = {ObstacleKind::soft, ObstacleKind::hard};
  m.sv_per_class = {1, 1};
  m.support_vectors = {-1.0, -1.0, 1.0, 1.0};
  m.coefficients = {1.0, -1.0};
  m.rho = {0.0};
  m.training_rows = 2;
  m.seed = 7;
  m.cv_accuracy = 0.75;
  m.note = "by hand";
  return m;
}

}  // namespace

TEST_CASE("an obstacle model survives encode and decode unchanged") {
  const ObstacleModel m = two_vector_model();
  REQUIRE(check_obstacle_model(m));
  const auto bytes = encode_obstacle_model(m);
  REQUIRE(bytes.size() > 16);
  CHECK(std::memcmp(bytes.data(), "FTOB", 4) == 0);
  const auto back = decode_obstacle_model(bytes);
  REQUIRE(back);
  CHECK(back->kernel == m.kernel);
  CHECK(back->gamma == m.gamma);
  CHECK(back->cost == m.cost);
  CHECK(back->features == m.features);
  CHECK(back->offset == m.offset);
  CHECK(back->scale == m.scale);
  CHECK(back->classes == m.classes);
  CHECK(back->sv_per_class == m.sv_per_class);
  CHECK(back->support_vectors == m.support_vectors);
  CHECK(back->coefficients == m.coefficients);
  CHECK(back->rho == m.rho);
  CHECK(back->training_rows == 2);
  CHECK(back->seed == 7);
  CHECK(back->cv_accuracy == 0.75);
  CHECK(back->note == "by hand");
  CHECK(encode_obstacle_model(*back) == bytes);
}

TEST_CASE("a corrupted obstacle model file is refused, whichever byte changed") {
  const auto good = encode_obstacle_model(two_vector_model());
  // Every payload byte: a flipped bit is a CRC mismatch.
  for (std::size_t i = 16; i < good.size(); ++i) {
    auto bad = good;
    bad[i] ^= 0x10U;
    const auto r = decode_obstacle_model(bad);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Error::checksum_mismatch);
    CHECK(r.error().message.find("crc mismatch") != std::string::npos);
  }
  SECTION("the header") {
    auto bad = good;
    bad[0] = 'X';
    CHECK(decode_obstacle_model(bad).error().code == Error::parse_error);
    bad = good;
    bad[4] = 2;  // version 2
    const auto v = decode_obstacle_model(bad);
    REQUIRE_FALSE(v);
    CHECK(v.error().code == Error::version_mismatch);
    CHECK(v.error().message.find("version 2") != std::string::npos);
  }
  SECTION("truncated or with trailing bytes") {
    for (const std::size_t n : {std::size_t{0}, std::size_t{10}, good.size() - 1}) {
      const std::span<const std::uint8_t> cut(good.data(), n);
      CHECK(decode_obstacle_model(cut).error().code == Error::truncated);
    }
    auto longer = good;
    longer.push_back(0);
    CHECK(decode_obstacle_model(longer).error().code == Error::parse_error);
  }
}

TEST_CASE("a well-checksummed obstacle model with bad content is refused, naming the field") {
  ObstacleModel m = two_vector_model();
  m.scale[1] = 0.0;
  const auto r = decode_obstacle_model(encode_obstacle_model(m));
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Error::invalid_argument);
  CHECK(r.error().message.find("f15") != std::string::npos);
  CHECK(r.error().message.find("scale") != std::string::npos);

  m = two_vector_model();
  m.features[1] = Feature::eigen_max;  // listed twice
  CHECK_FALSE(decode_obstacle_model(encode_obstacle_model(m)));
  m = two_vector_model();
  m.support_vectors[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(decode_obstacle_model(encode_obstacle_model(m)));
  m = two_vector_model();
  m.classes[1] = ObstacleKind::soft;  // twice
  CHECK_FALSE(decode_obstacle_model(encode_obstacle_model(m)));
  m = two_vector_model();
  m.gamma = 0.0;  // rbf needs a gamma
  CHECK_FALSE(check_obstacle_model(m));
  CHECK_FALSE(ObstacleClassifier::create(m));
}

TEST_CASE("the rbf decision follows LIBSVM's formula and the scaling") {
  auto c = ObstacleClassifier::create(two_vector_model());
  REQUIRE(c);
  // Raw (0.005, 0.25) is scaled (-1, -1): the soft vector itself.
  const float soft_point[] = {0.005F, 0.25F};
  const ObstacleDecision s = c->classify(soft_point);
  CHECK(s.kind == ObstacleKind::soft);
  // d = K(x, sv_soft) - K(x, sv_hard) = 1 - exp(-0.5 * 8).
  CHECK(s.margin == Approx(1.0 - std::exp(-4.0)).epsilon(1e-5));
  const float hard_point[] = {0.016F, 0.8F};  // scaled (1.2, 1.2)
  CHECK(c->classify(hard_point).kind == ObstacleKind::hard);
  // A missing value is the mean (scaled 0): with the other at the soft side, soft.
  const float missing[] = {std::numeric_limits<float>::quiet_NaN(), 0.3F};
  std::size_t n_missing = 0;
  CHECK(c->classify(missing, &n_missing).kind == ObstacleKind::soft);
  CHECK(n_missing == 1);
}

TEST_CASE("a linear model's decision is w . x - rho, for three classes by one-against-one votes") {
  // One feature (f18, scale 1): classes ground, soft, hard; pair decisions built so that
  // x < 0.1 is ground, 0.1..0.5 soft, above hard.
  ObstacleModel m;
  m.kernel = KernelKind::linear;
  m.gamma = 0.0;
  m.features = {Feature::projected_height};
  m.offset = {0.0};
  m.scale = {1.0};
  m.classes = {ObstacleKind::ground, ObstacleKind::soft, ObstacleKind::hard};
  m.sv_per_class = {1, 1, 1};
  m.support_vectors = {1.0, 1.0, 1.0};  // one vector x = 1 per class: w_ij = sum coef
  // Rows (k - 1 = 2) x 3 SVs. Pair (0,1): class 0's SV with row 0, class 1's with row 0.
  // Pair (0,2): class 0's with row 1, class 2's with row 0. Pair (1,2): class 1's with
  // row 1, class 2's with row 1.
  // Want d01 = -(x - 0.1) = -x + 0.1, d02 = -x + 0.3, d12 = -x + 0.5.
  // d01: coef[0][0] + coef[0][1] = -1; d02: coef[1][0] + coef[0][2] = -1; d12: coef[1][1] + coef[1][2] = -1.
  m.coefficients = {-0.5, -0.5, -0.5, -0.5, -0.5, -0.5};
  m.rho = {-0.1, -0.3, -0.5};
  REQUIRE(check_obstacle_model(m));
  auto c = ObstacleClassifier::create(m);
  REQUIRE(c);
  const float a[] = {0.05F}, b[] = {0.3F}, h[] = {0.9F};
  CHECK(c->classify(a).kind == ObstacleKind::ground);
  CHECK(c->classify(b).kind == ObstacleKind::soft);
  CHECK(c->classify(h).kind == ObstacleKind::hard);
  CHECK(c->classify(b).margin == Approx(0.2F).epsilon(1e-4));  // min(|d01|, |d12|) = 0.2
}

TEST_CASE("classifying allocates nothing after construction") {
  auto c = ObstacleClassifier::create(two_vector_model());
  REQUIRE(c);
  const float x[] = {0.01F, 0.4F};
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) (void)c->classify(x);
  CHECK(counter.allocations() == 0);
}
