#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "footing/mapping/potts_crf.hpp"
#include "footing/mapping/terrain_map.hpp"
#include "map_fixture.hpp"

using namespace footing;
using namespace footing::mapping;

namespace {

// A noisy cell-wise classification of a grid of four quadrant-like regions: each cell's
// unary favours its true label, except a share `wrong` of cells that favour another.
std::vector<std::uint8_t> fill_noisy(PottsCrf& crf, float wrong, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0F, 1.0F);
  std::vector<std::uint8_t> truth(static_cast<std::size_t>(crf.width() * crf.height()));
  for (int y = 0; y < crf.height(); ++y) {
    for (int x = 0; x < crf.width(); ++x) {
      const int i = y * crf.width() + x;
      // Regions with a diagonal boundary so edges are not all axis-aligned.
      const auto t =
          static_cast<std::uint8_t>((x + y / 2 < crf.width() / 2 ? 0 : 1) + (y < crf.height() / 2 ? 0 : 2));
      truth[static_cast<std::size_t>(i)] = t;
      crf.set_active(i, true);
      const std::uint8_t favoured =
          u01(rng) < wrong ? static_cast<std::uint8_t>((t + 1 + (rng() % 3)) % 4) : t;
      float* un = crf.unary(i);
      for (int k = 0; k < kCrfLabels; ++k) {
        const float p = (k == favoured ? 0.6F : 0.4F / 3.0F) + 0.05F * u01(rng);
        un[k] = -std::log(p);
      }
    }
  }
  return truth;
}

double agreement(const PottsCrf& crf, const std::vector<std::uint8_t>& truth) {
  int ok = 0;
  for (int i = 0; i < crf.width() * crf.height(); ++i)
    ok += crf.label(i) == truth[static_cast<std::size_t>(i)];
  return double(ok) / double(crf.width() * crf.height());
}

}  // namespace

TEST_CASE("the CRF fixes an isolated wrong label and keeps a real boundary") {
  PottsCrf crf(20, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const int i = y * 20 + x;
      crf.set_active(i, true);
      // Left half grass (0), right half concrete (2), strong evidence.
      const int t = x < 10 ? 0 : 2;
      const int favoured = (x == 4 && y == 7) ? 1 : t;  // one sand cell in the grass
      float* u = crf.unary(i);
      for (int k = 0; k < kCrfLabels; ++k) u[k] = -std::log(k == favoured ? 0.85F : 0.05F);
    }
  CrfParams p;
  for (const CrfSolver solver : {CrfSolver::icm, CrfSolver::mean_field, CrfSolver::gibbs}) {
    p.solver = solver;
    crf.init_from_unary();
    REQUIRE(crf.label(7 * 20 + 4) == 1);
    const double e0 = crf.energy(p);
    crf.solve(p);
    CHECK(crf.label(7 * 20 + 4) == 0);
    for (int y = 0; y < 20; ++y) {
      CHECK(crf.label(y * 20 + 9) == 0);
      CHECK(crf.label(y * 20 + 10) == 2);
    }
    CHECK(crf.energy(p) < e0);
    float q[4];
    crf.conditional(7 * 20 + 4, p, q);
    CHECK(q[0] > 0.9F);
    CHECK(q[0] + q[1] + q[2] + q[3] == Approx(1.0F));
  }
}

TEST_CASE("inactive cells take no label and cut their edges") {
  PottsCrf crf(5, 1);
  for (int i = 0; i < 5; ++i) {
    crf.set_active(i, i != 2);
    float* u = crf.unary(i);
    for (int k = 0; k < kCrfLabels; ++k) u[k] = -std::log(k == (i < 2 ? 0 : 3) ? 0.7F : 0.1F);
  }
  crf.init_from_unary();
  crf.solve_icm(CrfParams{});
  CHECK(crf.label(2) == kCrfNoLabel);
  CHECK(crf.label(1) == 0);
  CHECK(crf.label(3) == 3);  // no edge through the gap pulls it to 0
}

TEST_CASE("ICM and mean field reach an energy as low as the Gibbs reference") {
  CrfParams p;
  PottsCrf crf(60, 60);
  const auto truth = fill_noisy(crf, 0.25F, 7);
  crf.init_from_unary();
  const double e_init = crf.energy(p);
  const double acc_init = agreement(crf, truth);

  crf.init_from_unary();
  crf.solve_icm(p);
  const double e_icm = crf.energy(p);
  const double acc_icm = agreement(crf, truth);

  crf.init_from_unary();
  crf.solve_mean_field(p);
  const double e_mf = crf.energy(p);

  crf.init_from_unary();
  crf.solve_gibbs(p);
  const double e_gibbs = crf.energy(p);
  const double acc_gibbs = agreement(crf, truth);

  INFO("energy init " << e_init << " icm " << e_icm << " mean field " << e_mf << " gibbs " << e_gibbs);
  INFO("agreement init " << acc_init << " icm " << acc_icm << " gibbs " << acc_gibbs);
  // The margin: 1 % of the energy's magnitude (ICM stops in a local minimum; annealed
  // Gibbs may find a slightly lower one, at ~20 times the cost, see bench/map).
  const double margin = 0.01 * std::abs(e_gibbs);
  CHECK(e_icm <= e_gibbs + margin);
  CHECK(e_mf <= e_gibbs + margin);
  CHECK(e_icm < e_init);
  CHECK(acc_icm > acc_init);
  CHECK(acc_icm > 0.95);
}

TEST_CASE("the map's spatial step: labels from faded evidence, unknown without evidence") {
  using namespace footing::mapping::test;
  TerrainMap map;
  map.move_to(Eigen::Vector3f::Zero());
  const std::array<float, 4> grass{1, 0, 0, 0}, sand{0, 1, 0, 0}, concrete{0, 0, 1, 0};
  for (int ix = 0; ix < 25; ++ix)  // cells 12..36: x 0.48..1.48 m, concrete from 1.0 m
    for (int iy = -12; iy < 12; ++iy)
      map.add_class_evidence(0.04F * float(12 + ix) + 0.02F, 0.04F * float(iy) + 0.02F,
                             ix < 13 ? grass : concrete, 0.9F, 0);
  map.add_class_evidence(0.70F + 0.02F, 0.02F, sand, 0.9F, 0);  // one wrong vote on top of grass
  map.add_class_evidence(0.70F + 0.02F, 0.02F, sand, 0.9F, 0);
  map.spatial_step(0);
  const CellView fixed = map.at(0.72F, 0.02F, 0);
  CHECK(fixed.terrain == TerrainClass::grass);
  CHECK(fixed.probability[0] > 0.5F);  // recomputed from the neighbours: grass, though sand was voted
  CHECK(fixed.probability[0] + fixed.probability[1] + fixed.probability[2] + fixed.probability[3] ==
        Approx(1.0F));
  CHECK(map.at(2.5F, 0.0F, 0).probability[0] == 0.0F);
  CHECK(map.at(0.98F, 0.02F, 0).terrain == TerrainClass::grass);
  CHECK(map.at(1.02F, 0.02F, 0).terrain == TerrainClass::concrete);
  CHECK(map.at(2.5F, 0.0F, 0).terrain == TerrainClass::unknown);
  // Evidence fades with a 10 s half-life: after 30 s, 0.9 * 2^-3 < min_evidence 0.5.
  map.spatial_step(30 * kNsPerS);
  CHECK(map.at(1.22F, 0.02F, 30 * kNsPerS).terrain == TerrainClass::unknown);
}

TEST_CASE("the map is deterministic: two runs give bit-identical layers") {
  using namespace footing::mapping::test;
  auto run = [](float kerb_m) {
    TerrainMap map;
    SurfaceScanner s(3);
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    for (int k = 0; k < 6; ++k) {
      pose.translation() = Eigen::Vector3f(0.05F * float(k), 0.0F, 0.0F);
      map.move_to(pose.translation());
      s.scan(
          map.config(), [&](float x, float) { return x >= 1.5F ? kerb_m : 0.0F; }, 0.6F, 2.4F, -0.5F, 0.5F,
          0.02F, k * 25 * kNsPerMs,
          [](float x, float) { return x < 1.5F ? TerrainClass::concrete : TerrainClass::grass; });
      map.add_scan(s.input());  // the cloud is in the odometry frame here: identity pose
      map.update_geometry();
      map.spatial_step(k * 25 * kNsPerMs);
    }
    return map.fingerprint();
  };
  CHECK(run(0.12F) == run(0.12F));
  CHECK(run(0.12F) != run(0.11F));  // the fingerprint does see a change
}
